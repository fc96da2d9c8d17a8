#include "simulation/robot/simbody_arm.h"

#include <gtest/gtest.h>

#include "components/common/random/random.h"

namespace mqa::robot {
namespace {

TEST(SimbodyArmTest, FkEqualsArmModelFk) {
  const ArmModel model = ArmModel::FromUrdfFile(DefaultUr5UrdfPath());
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(0, -0.52, 0);
  SimbodyArm arm(model, X_WB);
  ASSERT_EQ(arm.num_joints(), 6);
  Rng rng(3);
  std::vector<Eigen::Isometry3d> X_BL;
  for (int k = 0; k < 50; ++k) {
    Eigen::VectorXd q(6);
    for (int i = 0; i < 6; ++i) q[i] = rng.Uniform(-2 * M_PI, 2 * M_PI);
    arm.SetJointPositions(q);
    EXPECT_TRUE(arm.GetJointPositions().isApprox(q));
    EXPECT_EQ(arm.num_bodies(), 7);
    const Eigen::Isometry3d want = X_WB * model.CalcToolPose(q);
    const Eigen::Isometry3d got = arm.CalcToolPose();
    EXPECT_LT((got.translation() - want.translation()).norm(), 1e-9);
    EXPECT_LT((got.linear() - want.linear()).norm(), 1e-9);
    model.CalcBodyPoses(q, &X_BL);
    for (int i = 0; i < 6; ++i) {
      EXPECT_LT((arm.CalcBodyPose(i).translation() - (X_WB * X_BL[i]).translation()).norm(), 1e-9);
    }
  }
}

TEST(SimbodyArmTest, ToolVelocityMatchesFiniteDifference) {
  const ArmModel model = ArmModel::FromUrdfFile(DefaultUr5UrdfPath());
  SimbodyArm arm(model, Eigen::Isometry3d::Identity());
  Eigen::VectorXd q(6), v(6);
  q << 0.1, -1.2, 1.3, -1.6, -1.5, 0.2;
  v << 0.3, -0.2, 0.5, 0.1, -0.4, 0.6;
  const double h = 1e-6;
  const Eigen::Vector3d p0 = model.CalcToolPose(q).translation();
  const Eigen::Vector3d p1 = model.CalcToolPose(q + h * v).translation();
  arm.SetJointPositions(q);
  arm.SetJointVelocities(v);
  EXPECT_LT((arm.CalcToolVelocity().tail<3>() - (p1 - p0) / h).norm(), 1e-5);
}

TEST(SimbodyArmTest, RejectsBadInput) {
  SimbodyArm arm(ArmModel::FromUrdfFile(DefaultUr5UrdfPath()), Eigen::Isometry3d::Identity());
  EXPECT_THROW(arm.SetJointPositions(Eigen::VectorXd::Zero(5)), std::invalid_argument);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  q[2] = std::nan("");
  EXPECT_THROW(arm.SetJointPositions(q), std::invalid_argument);
}

}  // namespace
}  // namespace mqa::robot
