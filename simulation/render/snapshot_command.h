#pragma once
// `mqa sim snapshot --seed N --difficulty easy|hard --out DIR [--catalogue PATH]`
// writes, into DIR:
//   rgb.png           the colour image (sRGB8, as published)
//   depth.png         depth colour-mapped for people (turbo, near = red, far = blue;
//                     black = no return), from the nearest surface to 1.02 m
//   depth_mm.png      depth as 16-bit millimetres (0 = no return), for tools
//   instances.png     a colour per instance id (bin/background black)
//   ground_truth.json seed, difficulty, camera info, objects and relations
//
// Scene source: until simulation/world lands, the scene is a seeded "preview"
// stack built here from the catalogue (objects dropped on a height map, not
// physically settled); see MakePreviewScene.

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "simulation/render/renderer.h"
#include "simulation/scene/object_geometry.h"

namespace mqa::sim {

class Catalogue;

struct SnapshotScene {
  std::vector<ObjectGeometry> objects;
  std::vector<Eigen::Isometry3d> X_WO;
};

// Seeded stand-in for World::Reset: easy 8..14 objects spread over the bin,
// hard 20..30 objects dropped over the central part so that they stack.
// Throws std::invalid_argument for a difficulty other than "easy"/"hard".
SnapshotScene MakePreviewScene(const Catalogue& catalogue, uint64_t seed,
                               const std::string& difficulty);

// Renders the scene and writes the files listed above into out_dir (created
// if missing). Throws std::runtime_error when a file cannot be written.
void WriteSnapshot(const SnapshotScene& scene, uint64_t seed, const std::string& difficulty,
                   const std::string& out_dir, const RendererOptions& options = {});

}  // namespace mqa::sim

namespace mqa::cli {

// Args are what follows `mqa sim snapshot`. Prints errors to stderr; returns 0 on
// success, 2 for bad usage, 1 for a failure while running. Throws nothing.
int RunSnapshotCommand(const std::vector<std::string>& args);

}  // namespace mqa::cli
