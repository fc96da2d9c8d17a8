#include "components/common/robot/arm_model.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "components/common/random/random.h"
#include "components/common/robot/test/ur5_dh.h"

namespace mqa::robot {
namespace {

std::string ReadUr5() {
  std::ifstream in(DefaultUr5UrdfPath());
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string ErrorOf(const std::string& xml) {
  try {
    ArmModel::FromUrdfString(xml, "test.urdf");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(ArmModelTest, LoadsUr5Chain) {
  const ArmModel m = ArmModel::FromUrdfFile(DefaultUr5UrdfPath());
  EXPECT_EQ(m.name(), "ur5_push");
  EXPECT_EQ(m.base_link(), "base_link");
  EXPECT_EQ(m.tool_link(), "tool_tip");
  ASSERT_EQ(m.num_joints(), 6);
  EXPECT_EQ(m.joint_names(),
            (std::vector<std::string>{"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                                      "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"}));
  const double masses[6] = {3.7, 8.393, 2.275, 1.219, 1.219, 0.1879 + 0.12};  // + tool rod
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(m.joint(i).child_inertia.mass_kg, masses[i], 1e-9) << i;
    EXPECT_NEAR(m.joint(i).lower_rad, -2 * M_PI, 1e-9);
    EXPECT_NEAR(m.joint(i).upper_rad, 2 * M_PI, 1e-9);
    EXPECT_NEAR(m.joint(i).max_velocity_rad_s, 3.15, 1e-9);
    EXPECT_TRUE(m.joint(i).axis_J.isApprox(Eigen::Vector3d::UnitZ()));
  }
  // Tool tip 0.15 m out of the flange, along the flange z.
  EXPECT_TRUE(m.X_LT().translation().isApprox(Eigen::Vector3d(0, 0, 0.15)));
  // The rod's mass is lumped into wrist 3 with a com between the two.
  EXPECT_GT(m.joint(5).child_inertia.p_com_m.z(), 0.0);
}

TEST(ArmModelTest, FkMatchesDh) {
  const ArmModel m = ArmModel::FromUrdfFile(DefaultUr5UrdfPath());
  Rng rng(7);
  for (int k = 0; k < 200; ++k) {
    Eigen::VectorXd q(6);
    for (int i = 0; i < 6; ++i) q[i] = rng.Uniform(-M_PI, M_PI);
    const Eigen::Isometry3d want =
        testing::Ur5DhFlangePose(q) * Eigen::Translation3d(0, 0, testing::kToolLength_m);
    const Eigen::Isometry3d got = m.CalcToolPose(q);
    EXPECT_LT((got.translation() - want.translation()).norm(), 1e-9);
    EXPECT_LT((got.linear() - want.linear()).norm(), 1e-9);
  }
}

TEST(ArmModelTest, MissingFileIsClear) {
  try {
    ArmModel::FromUrdfFile("/nonexistent/ur5.urdf");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/ur5.urdf"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos);
  }
}

TEST(ArmModelTest, TruncatedUrdfIsClear) {
  const std::string xml = ReadUr5();
  for (double frac : {0.0, 0.1, 0.5, 0.9, 0.99}) {
    const std::string err = ErrorOf(xml.substr(0, static_cast<size_t>(frac * xml.size())));
    EXPECT_NE(err, "") << frac;
    EXPECT_NE(err.find("test.urdf"), std::string::npos) << err;
  }
  EXPECT_NE(ErrorOf("<robot name='x'><link name='a'/><joint").find("malformed"), std::string::npos);
  EXPECT_NE(ErrorOf("not xml at all").find("malformed"), std::string::npos);
}

TEST(ArmModelTest, BranchingTreeIsRejected) {
  const std::string xml = R"(<robot name="y">
    <link name="base"/><link name="a"/><link name="b"/>
    <joint name="ja" type="revolute"><parent link="base"/><child link="a"/>
      <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    <joint name="jb" type="revolute"><parent link="base"/><child link="b"/>
      <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  </robot>)";
  const std::string err = ErrorOf(xml);
  EXPECT_NE(err.find("not a serial chain"), std::string::npos) << err;
  EXPECT_NE(err.find("'base'"), std::string::npos) << err;
  EXPECT_NE(err.find("ja"), std::string::npos) << err;
}

TEST(ArmModelTest, UnsupportedAndEmptyChainsAreRejected) {
  EXPECT_NE(ErrorOf(R"(<robot name="p"><link name="a"/><link name="b"/>
    <joint name="s" type="prismatic"><parent link="a"/><child link="b"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="1" effort="1" velocity="1"/></joint></robot>)")
                .find("unsupported"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"(<robot name="f"><link name="a"/></robot>)").find("no moving joint"),
            std::string::npos);
}

TEST(ArmModelTest, LoadsAnotherSerialArm) {
  // A planar 2R arm with an axis along y and a continuous joint.
  const ArmModel m = ArmModel::FromUrdfString(R"(<robot name="two">
    <link name="base"/><link name="l1"><inertial><mass value="1"/><origin xyz="0.5 0 0"/>
    <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
    <link name="l2"/><link name="tip"/>
    <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 1 0"/>
      <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
    <joint name="j2" type="continuous"><parent link="l1"/><child link="l2"/>
      <origin xyz="1 0 0"/><axis xyz="0 1 0"/></joint>
    <joint name="jt" type="fixed"><parent link="l2"/><child link="tip"/><origin xyz="1 0 0"/></joint>
  </robot>)");
  ASSERT_EQ(m.num_joints(), 2);
  EXPECT_EQ(m.joint(1).type, JointType::kContinuous);
  EXPECT_EQ(m.tool_link(), "tip");
  const Eigen::Isometry3d X = m.CalcToolPose(Eigen::Vector2d(0.0, M_PI / 2));
  // Rotating about +y by +90 deg takes +x to -z.
  EXPECT_TRUE(X.translation().isApprox(Eigen::Vector3d(1, 0, -1), 1e-12));
  EXPECT_TRUE(m.WithinLimits(Eigen::Vector2d(1.5, 100.0)));
  EXPECT_FALSE(m.WithinLimits(Eigen::Vector2d(2.5, 0.0)));
}

}  // namespace
}  // namespace mqa::robot
