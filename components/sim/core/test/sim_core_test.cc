#include "components/sim/core/sim_core.h"

#include <gtest/gtest.h>

#include <cmath>

#include "components/common/camera/camera_model.h"
#include "components/common/robot/arm_model.h"
#include "components/common/robot/push_planner.h"
#include "simulation/render/renderer.h"
#include "simulation/robot/world_push.h"
#include "simulation/world/world.h"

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
  // The push the driver plans for that cell (components/ur_driver plays this plan).
  const robot::PushPlan plan = robot::MakeDefaultPushPlanner().Plan(
      {std::clamp(u / 8, 0, 27), std::clamp(v / 8, 0, 27), /*direction +u*/ 0, false},
      f.frame.depth_m);
  ASSERT_TRUE(plan.accepted) << plan.reason;
  robot::JointTrajectory t = plan.joint_trajectory;
  t.episode_id = "ep-push";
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

// One push-execution path: a push the dataset tool makes (robot::WorldPusher on its own world)
// and the same push played by the live sim (the driver's trajectory through ExecuteTrajectory)
// leave every object at the same pose. The path is the same code, so the tolerance is
// round-off (1e-9 m, 1e-9 rad), not a physics tolerance.
TEST_F(SimCoreTest, DatasetPushAndLivePushLeaveTheSamePoses) {
  SimCore& core = Core();
  const SimFrame f = core.Reset("ep-same", 7, sim::Difficulty::kHard);
  sim::World world;
  world.Reset(7, sim::Difficulty::kHard);
  sim::Renderer renderer(sim::CameraModel::DefaultTopDown());
  robot::WorldPusher pusher(world, renderer, robot::MakeDefaultPushPlanner());
  pusher.SyncScene();
  // A push into the pile's middle, towards +u.
  const robot::PushCommand command{12, 14, 0, false};
  const robot::PushOutcome dataset = pusher.Push(command);
  ASSERT_TRUE(dataset.accepted) << dataset.reason;
  ASSERT_FALSE(dataset.moved_ids.empty()) << "the push touched nothing: pick another cell";
  const robot::PushPlan plan = robot::MakeDefaultPushPlanner().Plan(command, f.frame.depth_m);
  ASSERT_TRUE(plan.accepted) << plan.reason;
  robot::JointTrajectory t = plan.joint_trajectory;
  t.episode_id = "ep-same";
  t.step = 1;
  const MotionResult live = core.ExecuteTrajectory(t);
  EXPECT_EQ(live.moved_ids, dataset.moved_ids);
  const std::vector<Eigen::Isometry3d> X_WO = world.CalcPoses();
  ASSERT_EQ(X_WO.size(), live.after.truth.objects.size());
  for (size_t i = 0; i < X_WO.size(); ++i) {
    const sim::ObjectTruth* o = live.after.truth.FindObject(world.objects()[i].id);
    ASSERT_NE(o, nullptr);
    EXPECT_LT((o->X_WO.translation() - X_WO[i].translation()).norm(), 1e-9) << "object " << o->id;
    EXPECT_LT(Eigen::AngleAxisd(o->X_WO.linear().transpose() * X_WO[i].linear()).angle(), 1e-9)
        << "object " << o->id;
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
