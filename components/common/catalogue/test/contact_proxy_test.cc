#include "components/common/catalogue/contact_proxy.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace mqa::sim {
namespace {

Shape Box(double x, double y, double z) {
  Shape s;
  s.kind = ShapeKind::kBox;
  s.size = Eigen::Vector3d(x, y, z);
  return s;
}

TEST(ContactProxyTest, FlatBoxIsOneLayerInsideTheBoxFootprint) {
  const auto proxy = BuildContactProxy({Box(0.10, 0.075, 0.015)});
  ASSERT_GE(proxy.size(), 4u);
  EXPECT_LE(proxy.size(), 40u);
  for (const ProxySphere& p : proxy) {
    EXPECT_NEAR(p.radius_m, 0.015, 1e-12);
    EXPECT_NEAR(p.p_OS.z(), 0.0, 1e-12);
    EXPECT_LE(std::abs(p.p_OS.x()) + p.radius_m, 0.10 + 1e-9);
    EXPECT_LE(std::abs(p.p_OS.y()) + p.radius_m, 0.075 + 1e-9);
  }
}

TEST(ContactProxyTest, SpheresAreAtMostOneDiameterApart) {
  const auto proxy = BuildContactProxy({Box(0.10, 0.075, 0.015)});
  // Every point of the mid-plane inside the inset footprint is within one radius*sqrt2 of a centre.
  for (double x = -0.085; x <= 0.085; x += 0.01) {
    for (double y = -0.06; y <= 0.06; y += 0.01) {
      double best = 1e9;
      for (const ProxySphere& p : proxy) {
        best = std::min(best, (p.p_OS - Eigen::Vector3d(x, y, 0)).norm());
      }
      EXPECT_LE(best, 0.015 * std::sqrt(2.0) + 1e-9);
    }
  }
}

TEST(ContactProxyTest, ThinShapesAreCapped) {
  ProxyOptions options;
  const auto proxy = BuildContactProxy({Box(0.075, 0.037, 0.004)}, options);
  EXPECT_LE(static_cast<int>(proxy.size()), options.max_spheres_per_shape);
  Shape pen;
  pen.kind = ShapeKind::kCylinder;
  pen.size = Eigen::Vector3d(0.005, 0, 0.07);
  const auto line = BuildContactProxy({pen}, options);
  EXPECT_LE(static_cast<int>(line.size()), options.max_spheres_per_line + 1);
  EXPECT_GE(line.size(), 5u);
}

TEST(ContactProxyTest, VisualOnlyShapesAreIgnored) {
  Shape detail = Box(0.05, 0.05, 0.001);
  detail.visual_only = true;
  EXPECT_TRUE(BuildContactProxy({detail}).empty());
}

TEST(ContactProxyTest, CompleteGeometryFloorsMassAndRejectsBadShapes) {
  ObjectGeometry g;
  g.id = 3;
  g.category = "thing";
  g.shapes = {Box(0.02, 0.01, 0.002)};
  g.mass_kg = 0.001;
  CompleteGeometry(g);
  EXPECT_GE(g.mass_kg, MassFloor{}.min_mass_kg);
  EXPECT_GT(g.inertia_diag_kgm2.minCoeff(), 0.0);
  EXPECT_FALSE(g.proxy.empty());
  EXPECT_NEAR(g.half_extents_m.x(), 0.02, 1e-12);

  ObjectGeometry bad = g;
  bad.proxy.clear();
  bad.shapes[0].size.x() = -0.01;
  try {
    CompleteGeometry(bad);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("size"), std::string::npos) << e.what();
  }
  bad.shapes[0].size.x() = 0.01;
  bad.shapes[0].X_OS.translation().x() = std::nan("");
  EXPECT_THROW(CompleteGeometry(bad), std::invalid_argument);
}

}  // namespace
}  // namespace mqa::sim
