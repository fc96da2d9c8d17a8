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

#include "simulation/catalogue/catalogue.h"
#include "simulation/scene/object_geometry.h"

namespace mqa::sim {

enum class Difficulty { kEasy, kHard };

// "easy" | "hard"; throws std::invalid_argument("difficulty: unknown 'x' (easy, hard)").
Difficulty ParseDifficulty(std::string_view name);
std::string DifficultyName(Difficulty difficulty);

struct SceneOptions {
  int easy_min = 8, easy_max = 14;
  int hard_min = 20, hard_max = 30;
  double bin_half_m = 0.25;
};

struct Scene {
  std::vector<ObjectGeometry> objects;  // ids 1..n
  std::vector<Eigen::Isometry3d> X_WO;  // initial (unsettled) poses
};

Scene GenerateScene(const Catalogue& catalogue, uint64_t seed, Difficulty difficulty,
                    const SceneOptions& options = {});

}  // namespace mqa::sim
