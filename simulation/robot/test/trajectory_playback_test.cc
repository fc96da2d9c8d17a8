#include "simulation/robot/trajectory_playback.h"

#include <gtest/gtest.h>

#include "components/common/robot/push_planner.h"

namespace mqa::robot {
namespace {

TEST(TrajectoryPlaybackTest, SimbodyPlaybackFollowsThePlannedToolPath) {
  const PushPlanner planner = MakeDefaultPushPlanner();
  const PushPlan plan = planner.Plan({14, 12, 1, false}, sim::DepthImage(224, 224, 1.0f));
  ASSERT_TRUE(plan.accepted) << plan.reason;
  const ArmModel& model = planner.kinematics().model();
  EXPECT_EQ(CheckTrajectoryFor(model, plan.joint_trajectory), "");
  SimbodyArm arm(model, DefaultX_WB());
  const std::vector<PlaybackSample> s = PlayTrajectory(plan.joint_trajectory, &arm, 0.01);
  ASSERT_GT(s.size(), 10u);
  EXPECT_DOUBLE_EQ(s.back().t_s, plan.joint_trajectory.duration_s());
  for (const PlaybackSample& x : s) {
    EXPECT_LT((x.X_WT.translation() - planner.kinematics().CalcToolPose(x.q).translation()).norm(),
              1e-9);
    EXPECT_GT(-x.X_WT.linear()(2, 2), 0.999);  // tool down all along
  }
  // Waypoint times hit exactly: the tool is where the plan said.
  const std::vector<ToolWaypoint> below = ToolPathBelow(s, 0.01);
  ASSERT_GT(below.size(), 5u);
  EXPECT_EQ(below.front().t_s, 0.0);
  double min_z = 1;
  for (const ToolWaypoint& w : below) min_z = std::min(min_z, w.p_WT.z());
  EXPECT_NEAR(min_z, 0.005, 1e-4);
  EXPECT_TRUE(ToolPathBelow(s, 0.0).empty());
}

TEST(TrajectoryPlaybackTest, ChecksNamesSizesAndLimits) {
  const ArmModel model = ArmModel::FromUrdfFile(DefaultUr5UrdfPath());
  JointTrajectory t;
  t.joint_names = model.joint_names();
  t.points.push_back({Eigen::VectorXd::Zero(6), {}, 0.0});
  EXPECT_EQ(CheckTrajectoryFor(model, t), "");
  t.points.push_back({Eigen::VectorXd::Constant(6, 7.0), {}, 1.0});
  EXPECT_NE(CheckTrajectoryFor(model, t).find("joint limits"), std::string::npos);
  t.points.back().positions.setZero();
  t.points.back().time_from_start_s = 0.0;
  EXPECT_NE(CheckTrajectoryFor(model, t).find("increase"), std::string::npos);
  t.joint_names[0] = "elbow";
  EXPECT_NE(CheckTrajectoryFor(model, t).find("joint_names"), std::string::npos);
  t.joint_names = model.joint_names();
  t.points[1].positions = Eigen::VectorXd::Zero(5);
  t.points[1].time_from_start_s = 1.0;
  EXPECT_NE(CheckTrajectoryFor(model, t).find("size"), std::string::npos);
  t.points[1].positions = Eigen::VectorXd::Zero(6);
  t.points[1].positions[3] = std::nan("");
  EXPECT_NE(CheckTrajectoryFor(model, t).find("non-finite"), std::string::npos);
}

}  // namespace
}  // namespace mqa::robot
