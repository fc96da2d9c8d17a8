#include "simulation/robot/sim_push.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace mqa::robot {
namespace {

// A 2-D fake world: discs on the floor; the tool pushes a disc it overlaps along the tool's
// motion (kinematic, no settling). Records what it was sent.
class DiscWorld : public ToolPathExecutor {
 public:
  struct Disc {
    int id;
    Eigen::Vector2d c;
    double radius_m, height_m;
  };
  std::vector<Disc> discs;
  std::vector<ToolWaypoint> last_path;
  int calls = 0;
  bool fail = false;

  std::vector<int> ExecuteToolPath(const std::vector<ToolWaypoint>& path) override {
    ++calls;
    last_path = path;
    if (fail) throw std::runtime_error("physics diverged");
    std::vector<int> moved;
    for (size_t k = 1; k < path.size(); ++k) {
      const Eigen::Vector3d& p = path[k].p_WT;
      const Eigen::Vector2d step = (p - path[k - 1].p_WT).head<2>();
      for (Disc& d : discs) {
        if (p.z() > d.height_m) continue;
        const double reach = d.radius_m + 0.01;
        const Eigen::Vector2d rel = d.c - p.head<2>();
        if (rel.norm() < reach - 1e-6 && step.norm() > 1e-5 && rel.dot(step) > 0) {
          // Push the disc out along the step direction until it clears the tool.
          const Eigen::Vector2d u = step.normalized();
          d.c = p.head<2>() + u * reach + (rel - rel.dot(u) * u);
          if (std::find(moved.begin(), moved.end(), d.id) == moved.end()) moved.push_back(d.id);
        }
      }
    }
    return moved;
  }
};

sim::DepthImage Floor() { return sim::DepthImage(224, 224, 1.0f); }

TEST(SimPushTest, PushesTheDiscAheadOfTheToolAndLeavesOthers) {
  const PushPlanner planner = MakeDefaultPushPlanner();
  DiscWorld world;
  // Cell (12, 14) is x = -0.0308 m, y = -0.0121 m on the floor; a disc 4 cm ahead in +x.
  world.discs = {{1, {0.01, -0.012}, 0.02, 0.03}, {2, {0.15, 0.15}, 0.02, 0.03}};
  const PushOutcome out = SimPush(planner, {12, 14, 0, false}, Floor(), world);
  ASSERT_TRUE(out.accepted) << out.reason;
  EXPECT_EQ(out.code, RejectCode::kNone);
  EXPECT_EQ(world.calls, 1);
  EXPECT_EQ(out.moved_ids, std::vector<int>{1});
  EXPECT_GT(world.discs[0].c.x(), 0.01 + 0.09);  // pushed along +x
  EXPECT_NEAR(world.discs[0].c.y(), -0.012, 1e-3);
  EXPECT_EQ(world.discs[1].c, Eigen::Vector2d(0.15, 0.15));  // untouched

  // The executed path: times from 0, increasing; starts and ends just above the objects
  // (flat floor: 1 cm), over the start / end; reaches the start and end tips.
  const std::vector<ToolWaypoint>& path = world.last_path;
  ASSERT_GE(path.size(), 10u);
  EXPECT_EQ(path.front().t_s, 0.0);
  for (size_t k = 1; k < path.size(); ++k) EXPECT_GT(path[k].t_s, path[k - 1].t_s);
  EXPECT_GT(path.front().p_WT.z(), 0.01);
  EXPECT_LT(path.front().p_WT.z(), 0.01 + 0.4 * 0.02 + 1e-3);
  EXPECT_GT(path.back().p_WT.z(), 0.01);
  EXPECT_LT(path[1].p_WT.z(), 0.01);
  EXPECT_LT(path.back().t_s, 1.0);
  double min_z = 1e9;
  for (const ToolWaypoint& w : path) min_z = std::min(min_z, w.p_WT.z());
  EXPECT_NEAR(min_z, 0.005, 1e-4);
  EXPECT_LT((path.back().p_WT.head<2>() - out.plan.p_WT_end.head<2>()).norm(), 1e-4);
}

TEST(SimPushTest, RejectionsAndStopsDoNotTouchTheWorld) {
  const PushPlanner planner = MakeDefaultPushPlanner();
  DiscWorld world;
  PushOutcome out = SimPush(planner, {30, 3, 0, false}, Floor(), world);
  EXPECT_FALSE(out.accepted);
  EXPECT_EQ(out.code, RejectCode::kOutOfGrid);
  out = SimPush(planner, {0, 3, 0, false}, Floor(), world);
  EXPECT_EQ(out.code, RejectCode::kOutOfBin);
  out = SimPush(planner, {0, 0, 0, true}, Floor(), world);
  EXPECT_TRUE(out.accepted);
  EXPECT_TRUE(out.plan.stop);
  EXPECT_EQ(world.calls, 0);
}

TEST(SimPushTest, WorldFailureIsReported) {
  const PushPlanner planner = MakeDefaultPushPlanner();
  DiscWorld world;
  world.fail = true;
  const PushOutcome out = SimPush(planner, {14, 14, 3, false}, Floor(), world);
  EXPECT_FALSE(out.accepted);
  EXPECT_EQ(out.code, RejectCode::kExecutionFailed);
  EXPECT_NE(out.reason.find("physics diverged"), std::string::npos);
}

}  // namespace
}  // namespace mqa::robot
