#include "simulation/physics/sphere_contact.h"

#include <gtest/gtest.h>

namespace mqa::sim {
namespace {

SphereContactModel::Body Ball(double r, double m) {
  SphereContactModel::Body b;
  b.proxy = {ProxySphere{Eigen::Vector3d::Zero(), r}};
  b.mass_kg = m;
  b.inertia_diag_kgm2 = Eigen::Vector3d::Constant(0.4 * m * r * r);
  return b;
}

BodyMotion At(double x, double y, double z) {
  BodyMotion m;
  m.p_WO = Eigen::Vector3d(x, y, z);
  return m;
}

TEST(SphereContactTest, FloorPushesUpAndWallsPushInwards) {
  SphereContactModel model({Ball(0.02, 0.1), Ball(0.02, 0.1)}, BinGeometry{}, ContactParams{});
  std::vector<BodyWrench> wrench;
  std::vector<uint8_t> wake;
  model.Compute({At(0, 0, 0.019), At(0.251 - 0.02, 0, 0.1)}, {1, 1}, ToolState{}, 1e-3, &wrench,
                &wake);
  EXPECT_GT(wrench[0].force_W.z(), 0.0);
  EXPECT_NEAR(wrench[0].force_W.x(), 0.0, 1e-12);
  EXPECT_LT(wrench[1].force_W.x(), 0.0);
  EXPECT_NEAR(wrench[1].force_W.z(), 0.0, 1e-12);
}

TEST(SphereContactTest, OverlappingSpheresRepelEqualAndOpposite) {
  SphereContactModel model({Ball(0.02, 0.1), Ball(0.02, 0.3)}, BinGeometry{}, ContactParams{});
  std::vector<BodyWrench> wrench;
  std::vector<uint8_t> wake;
  model.Compute({At(0, 0, 0.1), At(0.039, 0, 0.1)}, {1, 1}, ToolState{}, 1e-3, &wrench, &wake);
  EXPECT_LT(wrench[0].force_W.x(), 0.0);
  EXPECT_NEAR((wrench[0].force_W + wrench[1].force_W).norm(), 0.0, 1e-12);
  EXPECT_NEAR(model.CalcMaxPenetration({At(0, 0, 0.1), At(0.039, 0, 0.1)}), 0.001, 1e-12);
}

TEST(SphereContactTest, SleepersAreStaticObstaclesAndTheToolWakesThem) {
  SphereContactModel model({Ball(0.02, 0.1), Ball(0.02, 0.1)}, BinGeometry{}, ContactParams{});
  std::vector<BodyWrench> wrench;
  std::vector<uint8_t> wake;
  const std::vector<BodyMotion> motion = {At(0, 0, 0.1), At(0.039, 0, 0.1)};
  model.Compute(motion, {0, 0}, ToolState{}, 1e-3, &wrench, &wake);
  EXPECT_EQ(wrench[0].force_W.norm(), 0.0);
  EXPECT_EQ(wake[0] + wake[1], 0);
  model.Compute(motion, {1, 0}, ToolState{}, 1e-3, &wrench, &wake);
  EXPECT_LT(wrench[0].force_W.x(), 0.0);
  EXPECT_EQ(wrench[1].force_W.norm(), 0.0);
  ToolState tool;
  tool.active = true;
  tool.p_WT = Eigen::Vector3d(0.039 + 0.025, 0, 0.05);
  model.Compute(motion, {0, 0}, tool, 1e-3, &wrench, &wake);
  EXPECT_EQ(wake[0], 0);
  EXPECT_EQ(wake[1], 1);
}

}  // namespace
}  // namespace mqa::sim
