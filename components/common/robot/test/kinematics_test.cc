#include "components/common/robot/kinematics.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "components/common/random/random.h"
#include "components/common/robot/test/ur5_dh.h"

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

namespace mqa::robot {
namespace {

Eigen::Isometry3d BaseX_WB() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0, -0.52, 0);
  return X;
}

Eigen::VectorXd ReadySeed() {
  return (Eigen::VectorXd(6) << -M_PI / 2, -M_PI / 2, M_PI / 2, -M_PI / 2, -M_PI / 2, 0).finished();
}

void ExpectToolDownAt(const Kinematics& kin, const Eigen::VectorXd& q, const Eigen::Vector3d& p) {
  const Eigen::Isometry3d X = kin.CalcToolPose(q);
  EXPECT_LT((X.translation() - p).norm(), 2e-5);
  EXPECT_GT(-X.linear().col(2).z(), std::cos(2e-4));
}

TEST(KinematicsTest, JacobianMatchesFiniteDifferences) {
  const Kinematics kin(ArmModel::FromUrdfFile(DefaultUr5UrdfPath()), BaseX_WB());
  Eigen::VectorXd q(6);
  q << 0.3, -1.1, 1.4, -1.9, -1.2, 0.5;
  const Eigen::MatrixXd J = kin.CalcToolJacobian(q);
  const double h = 1e-7;
  for (int i = 0; i < 6; ++i) {
    Eigen::VectorXd qh = q;
    qh[i] += h;
    const Eigen::Vector3d dp =
        (kin.CalcToolPose(qh).translation() - kin.CalcToolPose(q).translation()) / h;
    EXPECT_LT((J.block<3, 1>(0, i) - dp).norm(), 1e-5) << i;
  }
}

TEST(KinematicsTest, IkRoundTripOverTheBin) {
  const Kinematics kin(ArmModel::FromUrdfFile(DefaultUr5UrdfPath()), BaseX_WB());
  Rng rng(5);
  int solved = 0;
  for (int k = 0; k < 100; ++k) {
    const Eigen::Vector3d p(rng.Uniform(-0.2, 0.2), rng.Uniform(-0.22, 0.15),
                            rng.Uniform(0.005, 0.3));
    const IkResult r = kin.SolveToolDown(p, ReadySeed());
    ASSERT_TRUE(r.ok()) << r.reason;
    ExpectToolDownAt(kin, r.q, p);
    EXPECT_TRUE(kin.model().WithinLimits(r.q));
    EXPECT_TRUE(kin.IsElbowUp(r.q));
    EXPECT_EQ(r.reason, "");
    ++solved;
  }
  EXPECT_EQ(solved, 100);
}

TEST(KinematicsTest, RandomReachableConfigurationsRoundTrip) {
  // Targets made by FK from random elbow-up tool-down configurations near the seed.
  const Kinematics kin(ArmModel::FromUrdfFile(DefaultUr5UrdfPath()), BaseX_WB());
  Rng rng(9);
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector3d p(rng.Uniform(-0.25, 0.25), rng.Uniform(-0.25, 0.0),
                            rng.Uniform(0.0, 0.4));
    const IkResult a = kin.SolveToolDown(p, ReadySeed());
    ASSERT_TRUE(a.ok()) << a.reason;
    // Solving again from the answer returns it (warm start is a fixed point).
    const IkResult b = kin.SolveToolDown(p, a.q);
    ASSERT_TRUE(b.ok());
    EXPECT_LT((a.q - b.q).norm(), 1e-6);
    EXPECT_LE(b.iterations, 1);
  }
}

TEST(KinematicsTest, UnreachableIsReportedNotApproximated) {
  const Kinematics kin(ArmModel::FromUrdfFile(DefaultUr5UrdfPath()), BaseX_WB());
  const IkResult r = kin.SolveToolDown(Eigen::Vector3d(0, 0.6, 0.0), ReadySeed());
  EXPECT_EQ(r.status, IkStatus::kUnreachable);
  EXPECT_NE(r.reason.find("not reached"), std::string::npos) << r.reason;
  EXPECT_GT(r.position_error_m, 1e-3);
  const IkResult bad = kin.SolveToolDown(Eigen::Vector3d(0, std::nan(""), 0), ReadySeed());
  EXPECT_EQ(bad.status, IkStatus::kInvalidInput);
  EXPECT_EQ(kin.SolveToolDown(Eigen::Vector3d(0, 0, 0.1), Eigen::VectorXd::Zero(5)).status,
            IkStatus::kInvalidInput);
}

TEST(KinematicsTest, JointLimitsAreRespected) {
  // The same arm with the elbow limited to [0, 0.8] rad: the bin centre needs ~1.96 rad.
  std::ifstream in(DefaultUr5UrdfPath());
  std::stringstream ss;
  ss << in.rdbuf();
  std::string xml = ss.str();
  const std::string joint = "<joint name=\"elbow_joint\"";
  const size_t at = xml.find("lower=", xml.find(joint));
  const size_t end = xml.find("effort=", at);
  xml.replace(at, end - at, "lower=\"0.0\" upper=\"0.8\" ");
  const Kinematics kin(ArmModel::FromUrdfString(xml, "limited"), BaseX_WB());
  EXPECT_NEAR(kin.model().joint(2).upper_rad, 0.8, 1e-12);
  const IkResult r = kin.SolveToolDown(Eigen::Vector3d(0, 0, 0.05), ReadySeed());
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(r.status == IkStatus::kJointLimit || r.status == IkStatus::kWrongBranch ||
              r.status == IkStatus::kUnreachable)
      << ToString(r.status);
  EXPECT_TRUE(kin.model().WithinLimits(r.q)) << r.q.transpose();
  EXPECT_FALSE(r.reason.empty());
}

TEST(KinematicsTest, WarmStartedPathIsContinuous) {
  const Kinematics kin(ArmModel::FromUrdfFile(DefaultUr5UrdfPath()), BaseX_WB());
  std::vector<Eigen::Vector3d> line;
  for (int k = 0; k <= 80; ++k) line.emplace_back(-0.15 + 0.3 * k / 80.0, 0.05, 0.01);
  const IkPathResult r = kin.SolveToolDownPath(line, ReadySeed());
  ASSERT_TRUE(r.ok()) << r.reason;
  ASSERT_EQ(r.q.size(), line.size());
  for (size_t k = 0; k < line.size(); ++k) {
    ExpectToolDownAt(kin, r.q[k], line[k]);
    if (k > 0) {
      EXPECT_LT((r.q[k] - r.q[k - 1]).cwiseAbs().maxCoeff(), 0.05);
    }
  }
  // The tool-axis joint is free and stays where the seed had it.
  EXPECT_NEAR(r.q.back()[5], ReadySeed()[5], 1e-9);
  line.emplace_back(0, 0.7, 0.0);
  const IkPathResult bad = kin.SolveToolDownPath(line, ReadySeed());
  EXPECT_FALSE(bad.ok());
  EXPECT_EQ(bad.failed_index, 81);
  EXPECT_NE(bad.reason.find("path point 81"), std::string::npos);
}

}  // namespace
}  // namespace mqa::robot
