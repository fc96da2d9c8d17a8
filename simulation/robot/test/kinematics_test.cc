#include "simulation/robot/kinematics.h"

#include <gtest/gtest.h>

#include "components/common/random/random.h"
#include "simulation/robot/test/ur5_dh.h"

namespace mqa::robot {
namespace {

TEST(KinematicsTest, FkMatchesDhWithBasePose) {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(0, -0.52, 0);
  const Kinematics kin(ArmModel::FromUrdfFile(DefaultUr5UrdfPath()), X_WB);
  Rng rng(11);
  for (int k = 0; k < 200; ++k) {
    Eigen::VectorXd q(6);
    for (int i = 0; i < 6; ++i) q[i] = rng.Uniform(-2 * M_PI, 2 * M_PI);
    const Eigen::Isometry3d want =
        X_WB * testing::Ur5DhFlangePose(q) * Eigen::Translation3d(0, 0, testing::kToolLength_m);
    const Eigen::Isometry3d got = kin.CalcToolPose(q);
    EXPECT_LT((got.translation() - want.translation()).norm(), 1e-9);
    EXPECT_LT((got.linear() - want.linear()).norm(), 1e-9);
  }
}

}  // namespace
}  // namespace mqa::robot
