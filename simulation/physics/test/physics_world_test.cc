#include "simulation/physics/physics_world.h"

#include <gtest/gtest.h>

#include <cmath>

#include "components/common/catalogue/contact_proxy.h"
#include "simulation/scene/test/hand_built.h"

namespace mqa::sim {
namespace {

using testing::PoseAt;

ObjectGeometry Box(int id, double hx, double hy, double hz, double mass) {
  ObjectGeometry g = testing::BoxObject(id, {hx, hy, hz}, mass);
  CompleteGeometry(g);
  return g;
}

TEST(PhysicsWorldTest, DroppedBoxRestsAtItsHalfHeight) {
  PhysicsWorld world({Box(1, 0.05, 0.04, 0.02, 0.3)}, PhysicsParams{});
  world.SetPoses({PoseAt(0.01, -0.02, 0.08, 0.3)});
  const SettleStats stats = world.Settle(3.0);
  EXPECT_TRUE(stats.settled);
  EXPECT_GT(stats.steps, 10);
  const Eigen::Isometry3d X = world.CalcPoses()[0];
  EXPECT_NEAR(X.translation().z(), 0.02, 1e-3);
  EXPECT_NEAR(X.translation().x(), 0.01, 2e-3);
  EXPECT_NEAR(X.translation().y(), -0.02, 2e-3);
  EXPECT_GT(X.linear()(2, 2), std::cos(1.0 * M_PI / 180));  // still flat
}

TEST(PhysicsWorldTest, HeavyBoxOnLightBoxStaysStackedWithoutDeepPenetration) {
  PhysicsWorld world({Box(1, 0.05, 0.05, 0.01, 0.01), Box(2, 0.08, 0.06, 0.015, 0.6)},
                     PhysicsParams{});
  world.SetPoses({PoseAt(0, 0, 0.011), PoseAt(0, 0, 0.037, 0.4)});
  const SettleStats stats = world.Settle(4.0);
  EXPECT_TRUE(stats.settled);
  const auto X = world.CalcPoses();
  // Coarse proxies nest a little into each other (sphere bumps): up to ~5 mm low.
  EXPECT_NEAR(X[1].translation().z(), 0.02 + 0.015, 8e-3);
  EXPECT_LT(world.CalcMaxPenetration(), 5e-3);  // 15:1 mass ratio, the worst case
}

TEST(PhysicsWorldTest, ToolPushesAnObjectAlongThePathAndLeavesAFarOneStill) {
  PhysicsWorld world({Box(1, 0.03, 0.03, 0.02, 0.2), Box(2, 0.03, 0.03, 0.02, 0.2)},
                     PhysicsParams{});
  world.SetPoses({PoseAt(0, 0, 0.02), PoseAt(0.15, 0.15, 0.02)});
  ASSERT_TRUE(world.Settle(3.0).settled);
  const auto before = world.CalcPoses();
  world.FollowToolPath(
      {{0.0, Eigen::Vector3d(-0.1, 0, 0.01)}, {1.0, Eigen::Vector3d(0.05, 0, 0.01)}});
  world.WakeAll();
  world.Settle(3.0);
  const auto after = world.CalcPoses();
  const Eigen::Vector3d moved = after[0].translation() - before[0].translation();
  EXPECT_GT(moved.x(), 0.05);
  EXPECT_LT(std::abs(moved.y()), 0.02);
  EXPECT_LT((after[1].translation() - before[1].translation()).norm(), 1e-4);
}

TEST(PhysicsWorldTest, SaveRestoreReproducesTheFuture) {
  PhysicsWorld world({Box(1, 0.03, 0.03, 0.02, 0.2), Box(2, 0.04, 0.02, 0.01, 0.1)},
                     PhysicsParams{});
  world.SetPoses({PoseAt(0, 0, 0.05), PoseAt(0.01, 0.0, 0.1)});
  for (int i = 0; i < 50; ++i) world.Step(true);
  const PhysicsState saved = world.Save();
  for (int i = 0; i < 100; ++i) world.Step(true);
  const auto first = world.CalcPoses();
  world.Restore(saved);
  for (int i = 0; i < 100; ++i) world.Step(true);
  const auto second = world.CalcPoses();
  for (size_t b = 0; b < first.size(); ++b) {
    EXPECT_LT((first[b].matrix() - second[b].matrix()).norm(), 1e-9);
  }
}

TEST(PhysicsWorldTest, RestoringAStateOfAnotherBodyCountThrowsInsteadOfAborting) {
  PhysicsWorld two({Box(1, 0.03, 0.03, 0.02, 0.2), Box(2, 0.04, 0.02, 0.01, 0.1)}, PhysicsParams{});
  two.SetPoses({PoseAt(0, 0, 0.05), PoseAt(0.1, 0.0, 0.05)});
  PhysicsWorld one({Box(1, 0.03, 0.03, 0.02, 0.2)}, PhysicsParams{});
  one.SetPoses({PoseAt(0, 0, 0.05)});
  const auto before = one.CalcPoses();
  try {
    one.Restore(two.Save());
    FAIL() << "restored a 2-body state into a 1-body world";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("state of 2 bodies for a world of 1"), std::string::npos)
        << e.what();
  }
  // Nothing changed.
  EXPECT_LT((one.CalcPoses()[0].matrix() - before[0].matrix()).norm(), 1e-15);
}

TEST(PhysicsWorldTest, BadInputThrows) {
  PhysicsWorld world({Box(1, 0.03, 0.03, 0.02, 0.2)}, PhysicsParams{});
  Eigen::Isometry3d bad = PoseAt(0, 0, 0.1);
  bad.translation().x() = std::nan("");
  EXPECT_THROW(world.SetPoses({bad}), std::invalid_argument);
  EXPECT_THROW(world.SetPoses({}), std::invalid_argument);
  EXPECT_THROW(world.FollowToolPath({}), std::invalid_argument);
  EXPECT_THROW(
      world.FollowToolPath({{1.0, Eigen::Vector3d::Zero()}, {0.5, Eigen::Vector3d::Zero()}}),
      std::invalid_argument);
  ObjectGeometry incomplete;
  EXPECT_THROW(PhysicsWorld({incomplete}, PhysicsParams{}), std::invalid_argument);
}

}  // namespace
}  // namespace mqa::sim
