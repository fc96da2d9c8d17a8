#include "simulation/render/render_bench.h"

#include <gtest/gtest.h>

namespace mqa::sim {
namespace {

// Only the plumbing: timings are not asserted (tests never depend on wall time).
TEST(RenderBenchTest, ReportsOrderedFigures) {
  ObjectGeometry box;
  box.id = 1;
  box.category = "box";
  Shape shape;
  shape.size = {0.05, 0.05, 0.02};
  box.shapes.push_back(shape);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation().z() = 0.02;
  const RenderBenchResult r = BenchRender({box}, {X}, 5, 2);
  EXPECT_EQ(r.frames, 5);
  EXPECT_GT(r.median_ms, 0.0);
  EXPECT_GE(r.p90_ms, r.median_ms);
  EXPECT_GT(r.silhouettes_median_ms, 0.0);
}

}  // namespace
}  // namespace mqa::sim
