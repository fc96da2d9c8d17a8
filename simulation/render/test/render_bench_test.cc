#include "simulation/render/render_bench.h"

#include <gtest/gtest.h>

namespace mqa::sim {
namespace {

// Timings are not asserted beyond their order (tests never depend on wall time); what was
// rendered is.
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
  // The known outcome of the work timed (timings themselves are never asserted beyond order):
  // the 0.10 x 0.10 m top face at 0.96 m from the camera covers about
  // (0.10 * 373.33 / 0.96)^2 = 1512 px; both silhouette passes ran, one mask each.
  ASSERT_EQ(r.object_pixels.size(), 1u);
  EXPECT_NEAR(r.object_pixels[0], 1512, 90);
  EXPECT_EQ(r.silhouette_frames, 2);
  EXPECT_EQ(r.silhouette_count, 1);
  // No silhouette pass asked for: none ran.
  const RenderBenchResult none = BenchRender({box}, {X}, 1, 0);
  EXPECT_EQ(none.frames, 1);
  EXPECT_EQ(none.silhouette_frames, 0);
  EXPECT_EQ(none.silhouettes_median_ms, 0.0);
  EXPECT_NEAR(none.object_pixels[0], 1512, 90);
}

}  // namespace
}  // namespace mqa::sim
