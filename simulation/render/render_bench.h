#pragma once
// Render timing for `mqa bench sim` (not a test): RGB + depth + ids of one
// scene over many frames, the poses jittered a little each frame so that
// nothing is cached. Wall-clock, so run it on an otherwise idle machine.

#include <Eigen/Geometry>
#include <vector>

#include "components/common/catalogue/object_geometry.h"
#include "simulation/render/renderer.h"

namespace mqa::sim {

struct RenderBenchResult {
  int frames = 0;
  double median_ms = 0.0;  // Render(): draw + read back RGB, depth, ids
  double p90_ms = 0.0;
  double silhouettes_median_ms = 0.0;  // RenderSilhouettes() of every object
  // What was drawn (not timed): pixels of the last frame per object (same order as the
  // objects), the silhouette passes run and the masks per pass.
  std::vector<int> object_pixels;
  int silhouette_frames = 0;
  int silhouette_count = 0;
};

// Renders `frames` frames (plus 3 warm-up frames) and times each; also times
// `silhouette_frames` silhouette passes (0 to skip).
RenderBenchResult BenchRender(const std::vector<ObjectGeometry>& objects,
                              const std::vector<Eigen::Isometry3d>& X_WO, int frames = 100,
                              int silhouette_frames = 10, const RendererOptions& options = {});

}  // namespace mqa::sim
