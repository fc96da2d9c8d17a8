#include "components/sim/core/sim_core.h"

#include <gtest/gtest.h>

#include <cmath>

#include "components/ur_driver/core/ur_driver_core.h"
#include "simulation/render/camera_model.h"
#include "simulation/robot/arm_model.h"
#include "simulation/robot/push_planner.h"

namespace mqa::sim_node {
namespace {

class SimCoreTest : public ::testing::Test {
 protected:
  static SimCore& Core() {
    static SimCore* core = new SimCore(SimCoreOptions{});
    return *core;
  }
};

TEST_F(SimCoreTest, ResetRendersASettledSceneWithTruth) {
  SimCore& core = Core();
  const SimFrame f = core.Reset("ep", 3, sim::Difficulty::kEasy);
  EXPECT_EQ(f.episode_id, "ep");
  EXPECT_EQ(f.step, 0u);
  EXPECT_EQ(f.frame.rgb.width, 224);
  EXPECT_EQ(f.frame.depth_m.height, 224);
  ASSERT_FALSE(f.truth.objects.empty());
  EXPECT_EQ(f.truth.objects.size(), core.world().objects().size());
  // Every visible object's pixels are in the id image.
  int visible = 0;
  for (const auto& o : f.truth.objects) visible += o.visible_pixels > 0;
  EXPECT_GT(visible, 0);
  // The same seed gives the same truth.
  const SimFrame again = core.Reset("ep", 3, sim::Difficulty::kEasy);
  ASSERT_EQ(again.truth.objects.size(), f.truth.objects.size());
  for (size_t i = 0; i < f.truth.objects.size(); ++i) {
    EXPECT_EQ(again.truth.objects[i].visible_pixels, f.truth.objects[i].visible_pixels);
    EXPECT_TRUE(again.truth.objects[i].X_WO.isApprox(f.truth.objects[i].X_WO, 0.0));
  }
}

TEST_F(SimCoreTest, DriverTrajectoryPushesTheObjectInFrontOfTheTool) {
  SimCore& core = Core();
  const SimFrame f = core.Reset("ep-push", 5, sim::Difficulty::kEasy);
  // The most visible object in the left half; the tool comes down just left of
  // it (on whatever lies there) and pushes it right, the way the oracle pushes.
  const sim::ObjectTruth* target = nullptr;
  for (const auto& o : f.truth.objects) {
    if (o.bbox_x < 24 || o.bbox_x + o.bbox_w / 2 > 112) continue;
    if (target == nullptr || o.visible_pixels > target->visible_pixels) target = &o;
  }
  ASSERT_NE(target, nullptr);
  const int u = target->bbox_x - 6, v = target->bbox_y + target->bbox_h / 2;
  ur_driver::UrDriverOptions options;
  ur_driver::UrDriverCore driver(robot::MakeDefaultPushPlanner(), options);
  ur_driver::PushActionCore action;
  action.episode_id = "ep-push";
  action.step = 1;
  action.action_id = 42;
  action.grid_x = std::clamp(u / 8, 0, 27);
  action.grid_y = std::clamp(v / 8, 0, 27);
  action.direction = 0;  // +u
  const ur_driver::DriverResponse r = driver.Handle(action, f.frame.depth_m);
  ASSERT_TRUE(r.result.accepted || !r.final) << r.result.reason;
  ASSERT_TRUE(r.trajectory.has_value());
  robot::JointTrajectory t = *r.trajectory;
  t.action_id = 42;
  t.step = 1;
  const MotionResult m = core.ExecuteTrajectory(t);
  EXPECT_EQ(m.action_id, 42u);
  EXPECT_EQ(m.after.step, 1u);
  EXPECT_GT(m.contact_waypoints, 2);
  EXPECT_NE(std::find(m.moved_ids.begin(), m.moved_ids.end(), target->id), m.moved_ids.end())
      << "object " << target->id << " in front of the tool did not move";
  // It moved along the push: +u is +x_W.
  const sim::ObjectTruth* after = m.after.truth.FindObject(target->id);
  ASSERT_NE(after, nullptr);
  EXPECT_GT(after->X_WO.translation().x() - target->X_WO.translation().x(), 0.02);
  // The arm ends at home: out of the picture, the frame is of the objects only.
  for (const auto& o : m.after.truth.objects) EXPECT_GE(o.id, 1);
  const Eigen::VectorXd q_home = robot::MakeDefaultPushPlanner().q_home();
  ASSERT_EQ(core.q().size(), q_home.size());
  EXPECT_LT((core.q() - q_home).cwiseAbs().maxCoeff(), 1e-3) << core.q().transpose();
  // No point of the arm's chain (base, every link origin, the tool tip, and the segments
  // between them) projects into the camera image.
  const robot::ArmModel arm = robot::ArmModel::FromUrdfFile(robot::DefaultUr5UrdfPath());
  std::vector<Eigen::Isometry3d> X_BL;
  arm.CalcBodyPoses(core.q(), &X_BL);
  const Eigen::Isometry3d X_WB = robot::DefaultX_WB();
  std::vector<Eigen::Vector3d> chain{X_WB.translation()};
  for (const Eigen::Isometry3d& X : X_BL) chain.push_back(X_WB * X.translation());
  chain.push_back(X_WB * arm.CalcToolPose(core.q()).translation());
  const sim::CameraModel camera = sim::CameraModel::DefaultTopDown();
  for (size_t i = 0; i + 1 < chain.size(); ++i) {
    for (int k = 0; k <= 10; ++k) {
      const Eigen::Vector3d p_W = chain[i] + (chain[i + 1] - chain[i]) * (k / 10.0);
      EXPECT_FALSE(camera.WorldToPixel(p_W).has_value())
          << "arm point " << p_W.transpose() << " (segment " << i << ") is in view";
    }
  }
}

TEST_F(SimCoreTest, BadTrajectoriesAreRejectedWithReasons) {
  SimCore& core = Core();
  core.Reset("ep-bad", 1, sim::Difficulty::kEasy);
  robot::JointTrajectory t;
  t.joint_names = core.joint_names();
  robot::JointTrajectoryPoint p;
  p.positions = core.q();
  p.time_from_start_s = 0.0;
  t.points = {p, p};
  t.points[1].time_from_start_s = 1.0;
  // Unknown joint.
  robot::JointTrajectory wrong = t;
  wrong.joint_names[0] = "elbow_of_doom";
  EXPECT_THROW(core.ExecuteTrajectory(wrong), std::invalid_argument);
  // Non-finite.
  robot::JointTrajectory nan = t;
  nan.points[1].positions[2] = std::nan("");
  EXPECT_THROW(core.ExecuteTrajectory(nan), std::invalid_argument);
  // Beyond the joint limits.
  robot::JointTrajectory far = t;
  far.points[1].positions[1] = 100.0;
  try {
    core.ExecuteTrajectory(far);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("limits"), std::string::npos) << e.what();
  }
  // A trajectory that stays at home touches nothing.
  const MotionResult still = core.ExecuteTrajectory(t);
  EXPECT_TRUE(still.moved_ids.empty());
}

TEST(SimCoreNoSceneTest, TrajectoryBeforeResetIsAnError) {
  SimCore core(SimCoreOptions{});
  robot::JointTrajectory t;
  EXPECT_THROW(core.ExecuteTrajectory(t), std::invalid_argument);
}

}  // namespace
}  // namespace mqa::sim_node
