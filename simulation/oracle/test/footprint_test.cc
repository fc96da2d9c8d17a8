#include "simulation/oracle/footprint.h"

#include <gtest/gtest.h>

namespace mqa::oracle {
namespace {

TEST(FootprintTest, ProjectsWithTheCameraConvention) {
  const Eigen::Vector2d c = ProjectPx({0, 0, 0});
  EXPECT_DOUBLE_EQ(c.x(), 111.5);
  EXPECT_DOUBLE_EQ(c.y(), 111.5);
  const Eigen::Vector2d p = ProjectPx({0.1, 0.1, 0});
  EXPECT_GT(p.x(), 111.5);                      // +x_W is +u
  EXPECT_LT(p.y(), 111.5);                      // +y_W is -v
  EXPECT_NEAR(DirectionPx(2).y(), 1.0, 1e-12);  // 2 = +v
}

TEST(FootprintTest, BoxFootprintAndOverlap) {
  sim::ObjectGeometry g;
  g.id = 3;
  g.half_extents_m = {0.05, 0.02, 0.01};
  const Footprint f = FootprintOf(g, Eigen::Isometry3d::Identity());
  EXPECT_EQ(f.id, 3);
  EXPECT_EQ(f.polygon.size(), 4u);
  EXPECT_TRUE(f.Contains(f.Centroid()));
  EXPECT_NEAR(f.Support({1, 0}), 373.33 * 0.05 / 0.99, 1e-6);
  const double area = OverlapAreaPx(f, f);
  EXPECT_NEAR(area, (2 * 373.33 * 0.05 / 0.99) * (2 * 373.33 * 0.02 / 0.99), 60.0);
  EXPECT_EQ(OverlapAreaPx(f, f.Translated({100, 0})), 0.0);
  EXPECT_EQ(OutsideBinAreaPx(f), 0.0);
  EXPECT_GT(OutsideBinAreaPx(f.Translated({100, 0})), 0.0);
}

}  // namespace
}  // namespace mqa::oracle
