#include "simulation/scene/scene_generator.h"

#include <algorithm>
#include <stdexcept>

namespace mqa::sim {

Scene GenerateScene(const Catalogue& catalogue, uint64_t seed, Difficulty difficulty,
                    const SceneOptions& options) {
  if (catalogue.categories().empty()) throw std::invalid_argument("catalogue: empty");
  const Rng root = Rng(seed).Fork("scene");
  Rng rng = root.Fork("layout");
  const bool easy = difficulty == Difficulty::kEasy;
  const int n = static_cast<int>(easy ? rng.UniformInt(options.easy_min, options.easy_max)
                                      : rng.UniformInt(options.hard_min, options.hard_max));
  struct Box {
    Eigen::Vector2d lo, hi;
    double top;
  };
  std::vector<Box> placed;
  Scene scene;
  const int num_categories = static_cast<int>(catalogue.categories().size());
  for (int i = 0; i < n; ++i) {
    Rng object_rng = root.Fork(static_cast<uint64_t>(i));
    const std::string& category =
        catalogue.categories()[rng.UniformInt(0, num_categories - 1)].name;
    ObjectGeometry g = catalogue.Instantiate(category, object_rng, i + 1);
    const Eigen::Matrix3d R = catalogue.SampleRestRotation(category, object_rng);
    // World-aligned bounds of the rotated proxy, relative to O.
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = Eigen::Vector3d::Constant(-1e9);
    for (const ProxySphere& s : g.proxy) {
      const Eigen::Vector3d p = R * s.p_OS;
      lo = lo.cwiseMin(p - Eigen::Vector3d::Constant(s.radius_m));
      hi = hi.cwiseMax(p + Eigen::Vector3d::Constant(s.radius_m));
    }
    const int candidates = easy ? 12 : 2;
    const double spread = easy ? 1.0 : 0.7;
    double best_z = 0;
    Eigen::Vector2d best_xy = Eigen::Vector2d::Zero();
    for (int c = 0; c < candidates; ++c) {
      Eigen::Vector2d xy;
      for (int k = 0; k < 2; ++k) {
        const double lo_k = -options.bin_half_m + 0.003 - lo[k];
        const double hi_k = options.bin_half_m - 0.003 - hi[k];
        xy[k] = lo_k >= hi_k
                    ? 0.5 * (lo_k + hi_k)
                    : 0.5 * (lo_k + hi_k) + 0.5 * (hi_k - lo_k) * spread * rng.Uniform(-1.0, 1.0);
      }
      double base = 0;
      for (const Box& b : placed) {
        if (xy.x() + lo.x() < b.hi.x() && xy.x() + hi.x() > b.lo.x() &&
            xy.y() + lo.y() < b.hi.y() && xy.y() + hi.y() > b.lo.y()) {
          base = std::max(base, b.top);
        }
      }
      const bool better = c == 0 || (easy ? base < best_z : base > best_z);
      if (better) {
        best_z = base;
        best_xy = xy;
      }
    }
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = R;
    X.translation() = Eigen::Vector3d(best_xy.x(), best_xy.y(), best_z + 0.003 - lo.z());
    placed.push_back(
        Box{best_xy + lo.head<2>(), best_xy + hi.head<2>(), X.translation().z() + hi.z()});
    scene.objects.push_back(std::move(g));
    scene.X_WO.push_back(X);
  }
  return scene;
}

}  // namespace mqa::sim
