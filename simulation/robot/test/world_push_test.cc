#include "simulation/robot/world_push.h"

#include <gtest/gtest.h>

#include <cmath>
#include "simulation/scene/test/hand_built.h"

namespace mqa::robot {
namespace {

using sim::testing::PoseAt;

sim::ObjectGeometry Box(int id, double hx, double hy, double hz) {
  return sim::testing::BoxObject(id, {hx, hy, hz});
}

TEST(WorldPushTest, PushMovesTheObjectAheadAndLeavesFarObjectsStill) {
  sim::World world;
  world.ResetWith({Box(1, 0.03, 0.03, 0.02), Box(2, 0.03, 0.03, 0.02)},
                  {PoseAt(0.0, 0.0, 0.02), PoseAt(0.15, 0.15, 0.02)}, /*settle=*/true);
  sim::Renderer renderer(sim::CameraModel::DefaultTopDown());
  WorldPusher pusher(world, renderer, MakeDefaultPushPlanner());
  pusher.SyncScene();
  const std::vector<Eigen::Isometry3d> before = world.CalcPoses();
  // Cell (10, 13) sees the floor at x = -0.074, y = 0.009: behind box 1; push along +x.
  const PushOutcome out = pusher.Push({10, 13, 0, false});
  ASSERT_TRUE(out.accepted) << out.reason;
  EXPECT_NEAR(out.plan.p_WT_start.z(), 0.005, 1e-3);  // on the floor beside the box
  EXPECT_EQ(out.moved_ids, std::vector<int>{1});
  const std::vector<Eigen::Isometry3d> after = world.CalcPoses();
  const Eigen::Vector3d d1 = after[0].translation() - before[0].translation();
  EXPECT_GT(d1.x(), 0.06);
  EXPECT_LT(std::abs(d1.y()), 0.03);
  EXPECT_LT((after[1].translation() - before[1].translation()).norm(), 1e-3);
  EXPECT_GE(world.CalcPoses()[0].translation().x(), 0.06);

  // A push from beyond it in the other direction brings it back towards -x.
  const double x1 = after[0].translation().x();
  const double y1 = after[0].translation().y();
  const int gx = static_cast<int>(std::lround((111.5 + (x1 + 0.075) * 373.33 - 4) / 8));
  const int gy = static_cast<int>(std::lround((111.5 - y1 * 373.33 - 4) / 8));
  const PushOutcome back = pusher.Push({gx, gy, 4, false});
  ASSERT_TRUE(back.accepted) << back.reason;
  EXPECT_NEAR(back.plan.p_WT_start.z(), 0.005, 1e-3);
  EXPECT_LT(world.CalcPoses()[0].translation().x(), x1 - 0.03);
  EXPECT_LT((world.CalcPoses()[1].translation() - before[1].translation()).norm(), 1e-3);
}

TEST(WorldPushTest, RejectedPushLeavesTheWorldAlone) {
  sim::World world;
  world.ResetWith({Box(1, 0.03, 0.03, 0.02)}, {PoseAt(0.0, 0.0, 0.02)}, true);
  sim::Renderer renderer(sim::CameraModel::DefaultTopDown());
  WorldPusher pusher(world, renderer, MakeDefaultPushPlanner());
  pusher.SyncScene();
  const Eigen::Vector3d p0 = world.CalcPoses()[0].translation();
  EXPECT_EQ(pusher.Push({0, 0, 0, false}).code, RejectCode::kOutOfBin);
  EXPECT_EQ(pusher.Push({3, 3, 9, false}).code, RejectCode::kInvalid);
  EXPECT_TRUE(pusher.Push({3, 3, 0, true}).accepted);
  EXPECT_EQ(world.CalcPoses()[0].translation(), p0);
}

}  // namespace
}  // namespace mqa::robot
