#pragma once
// Seeded scene generation: which objects, and where they start before settling.
//
// Objects are drawn uniformly from the catalogue (several instances of a category are
// common), given a random resting orientation, and placed in layers: each object's
// footprint is put at a random spot in the bin and lifted just above the objects already
// placed under it (3 mm gap), so physics only has a short drop to settle into clutter.
//   easy: 8-14 objects; for each, the lowest of 12 candidate spots (little stacking).
//   hard: 20-30 objects; the highest of 2 spots near the centre (heavy stacking, many
//         objects partly or wholly hidden).
// Same seed => same scene on any machine (mqa::Rng only).

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "components/common/catalogue/catalogue.h"
#include "components/common/catalogue/object_geometry.h"
#include "components/common/setup/difficulty.h"
#include "components/common/setup/setup.h"

namespace mqa::sim {

using mqa::Difficulty;  // components/common/setup/difficulty.h
using mqa::DifficultyName;
using mqa::ParseDifficulty;

struct SceneOptions {
  int easy_min = 8, easy_max = 14;
  int hard_min = 20, hard_max = 30;
  double bin_half_m = setup::kBinInnerHalfM;
};

struct Scene {
  std::vector<ObjectGeometry> objects;  // ids 1..n
  std::vector<Eigen::Isometry3d> X_WO;  // initial (unsettled) poses
};

Scene GenerateScene(const Catalogue& catalogue, uint64_t seed, Difficulty difficulty,
                    const SceneOptions& options = {});

}  // namespace mqa::sim
