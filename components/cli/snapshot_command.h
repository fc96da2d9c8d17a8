#pragma once
// `mqa sim snapshot --seed N --difficulty easy|hard --out DIR [--catalogue PATH]`
// writes, into DIR:
//   rgb.png           the colour image (sRGB8, as published)
//   depth.png         depth colour-mapped for people (turbo, near = red, far = blue;
//                     black = no return), from the nearest surface to 1.02 m
//   depth_mm.png      depth as 16-bit millimetres (0 = no return), for tools
//   instances.png     a colour per instance id (bin/background black)
//   ground_truth.json seed, difficulty, settle stats, camera info, objects and relations
//   scene.json        the settled scene (World::ExportSceneJson, "mqa.scene/1")
//
// Scene source: the simulated World (World::Reset: seeded scene generated and
// settled by physics), rendered by Renderer, ground truth by GroundTruthCalculator.

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "components/common/catalogue/object_geometry.h"
#include "simulation/render/renderer.h"

namespace mqa::sim {

class Catalogue;

struct SnapshotScene {
  std::vector<ObjectGeometry> objects;
  std::vector<Eigen::Isometry3d> X_WO;
};

// Extra facts written into ground_truth.json and the scene.json text.
struct SnapshotInfo {
  std::string scene_source = "world";  // "world" or "preview"
  bool settled = false;
  double sim_time_s = 0.0;
  std::string scene_json;  // written to scene.json when not empty
};

// Renders the scene and writes the files listed above into out_dir (created
// if missing). Throws std::runtime_error when a file cannot be written.
void WriteSnapshot(const SnapshotScene& scene, uint64_t seed, const std::string& difficulty,
                   const std::string& out_dir, const SnapshotInfo& info = {},
                   const RendererOptions& options = {});

}  // namespace mqa::sim

namespace mqa::cli {

// Args are what follows `mqa sim snapshot`. Prints errors to stderr; returns 0 on
// success, 2 for bad usage, 1 for a failure while running. Throws nothing.
int RunSnapshotCommand(const std::vector<std::string>& args);

}  // namespace mqa::cli
