#include "simulation/render/render_bench.h"

#include <algorithm>
#include <chrono>

#include "components/common/stats/percentile.h"

namespace mqa::sim {

RenderBenchResult BenchRender(const std::vector<ObjectGeometry>& objects,
                              const std::vector<Eigen::Isometry3d>& X_WO, int frames,
                              int silhouette_frames, const RendererOptions& options) {
  using Clock = std::chrono::steady_clock;
  Renderer renderer(CameraModel::DefaultTopDown(), options);
  renderer.SetObjects(objects);
  RenderedFrame frame;
  Silhouettes silhouettes;
  std::vector<Eigen::Isometry3d> poses = X_WO;
  std::vector<double> times, silhouette_times;
  times.reserve(frames);
  for (int f = -3; f < frames; ++f) {
    // A sub-millimetre shift per frame: the same work, nothing reused.
    for (std::size_t k = 0; k < poses.size(); ++k) {
      poses[k].translation() = X_WO[k].translation() + Eigen::Vector3d(1e-4 * (f % 5), 0, 0);
    }
    const auto t0 = Clock::now();
    renderer.Render(poses, &frame);
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    if (f >= 0) times.push_back(ms);
  }
  for (int f = 0; f < silhouette_frames; ++f) {
    const auto t0 = Clock::now();
    renderer.RenderSilhouettes(poses, &silhouettes);
    silhouette_times.push_back(
        std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  RenderBenchResult result;
  result.frames = frames;
  result.median_ms = stats::Percentile(times, 0.5);
  result.p90_ms = stats::Percentile(times, 0.9);
  result.silhouettes_median_ms = stats::Percentile(silhouette_times, 0.5);
  result.object_pixels.assign(objects.size(), 0);
  for (const auto id : frame.ids.data) {
    for (std::size_t k = 0; k < objects.size(); ++k) {
      if (id != 0 && static_cast<int>(id) == objects[k].id) ++result.object_pixels[k];
    }
  }
  result.silhouette_frames = static_cast<int>(silhouette_times.size());
  result.silhouette_count = silhouette_frames > 0 ? silhouettes.count : 0;
  return result;
}

}  // namespace mqa::sim
