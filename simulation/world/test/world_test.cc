#include "simulation/world/world.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include "simulation/scene/test/hand_built.h"

namespace mqa::sim {
namespace {

using testing::PoseAt;

ObjectGeometry Box(int id, double hx, double hy, double hz, double mass) {
  return testing::BoxObject(id, {hx, hy, hz}, mass);
}

std::string RunCommand(const std::string& command) {
  std::string out;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) return out;
  std::array<char, 4096> buf;
  while (fgets(buf.data(), buf.size(), pipe.get())) out += buf.data();
  return out;
}

TEST(WorldTest, EasySceneSettlesInsideTheBinWithoutDeepOverlap) {
  World world;
  const ResetStats stats = world.Reset(3, Difficulty::kEasy);
  EXPECT_TRUE(stats.settled);
  EXPECT_GE(stats.num_objects, 8);
  EXPECT_GT(stats.steps, 0);
  EXPECT_TRUE(world.IsSettled());
  const auto poses = world.CalcPoses();
  ASSERT_EQ(poses.size(), world.objects().size());
  for (size_t i = 0; i < poses.size(); ++i) {
    const Eigen::Vector3d p = poses[i].translation();
    EXPECT_LT(std::abs(p.x()), 0.25) << world.objects()[i].category;
    EXPECT_LT(std::abs(p.y()), 0.25);
    EXPECT_GT(p.z(), 0.0);
    EXPECT_LT(p.z(), 0.3);
  }
  EXPECT_LT(world.CalcMaxPenetration(), 0.005);
}

TEST(WorldTest, HardSceneSettlesIntoAPileInsideTheBin) {
  World world;
  const ResetStats stats = world.Reset(1, Difficulty::kHard);
  EXPECT_TRUE(stats.settled);
  EXPECT_GE(stats.num_objects, 20);
  double top = 0;
  for (const Eigen::Isometry3d& X : world.CalcPoses()) {
    EXPECT_LT(X.translation().head<2>().cwiseAbs().maxCoeff(), 0.25);
    EXPECT_GT(X.translation().z(), 0.0);
    top = std::max(top, X.translation().z());
  }
  EXPECT_GT(top, 0.05);  // stacked
  EXPECT_LT(world.CalcMaxPenetration(), 0.006);
}

TEST(WorldTest, SameSeedGivesIdenticalPosesTwiceAndInTwoProcesses) {
  World a, b;
  a.Reset(5, Difficulty::kEasy);
  b.Reset(5, Difficulty::kEasy);
  const auto pa = a.CalcPoses(), pb = b.CalcPoses();
  ASSERT_EQ(pa.size(), pb.size());
  for (size_t i = 0; i < pa.size(); ++i) EXPECT_EQ(pa[i].matrix(), pb[i].matrix());
  World c;
  c.Reset(6, Difficulty::kEasy);
  EXPECT_NE(c.CalcPoses()[0].matrix(), pa[0].matrix());

  const char* bin = std::getenv("MQA_BIN_DIR");
  ASSERT_NE(bin, nullptr);
  const std::string cmd = std::string(bin) + "/mqa-sim-determinism-helper 5 easy";
  const std::string first = RunCommand(cmd), second = RunCommand(cmd);
  EXPECT_GT(first.size(), 100u);
  EXPECT_EQ(first, second);
  // And the same as this process.
  char line[64];
  std::snprintf(line, sizeof line, " %a", pa[0].matrix()(0, 3));
  EXPECT_NE(first.find(line), std::string::npos);
}

TEST(WorldTest, ToolPushMovesTheObjectInThePushDirectionAndNotAFarOne) {
  World world;
  world.ResetWith({Box(1, 0.04, 0.03, 0.02, 0.2), Box(7, 0.03, 0.03, 0.015, 0.1)},
                  {PoseAt(0, 0, 0.021), PoseAt(0.17, 0.17, 0.016)}, true);
  const auto before = world.CalcPoses();
  const WorldState saved = world.SaveState();
  const ToolPathResult r = world.ExecuteToolPath({{0.0, Eigen::Vector3d(-0.12, 0, 0.15)},
                                                  {0.3, Eigen::Vector3d(-0.12, 0, 0.01)},
                                                  {1.3, Eigen::Vector3d(0.06, 0, 0.01)},
                                                  {1.6, Eigen::Vector3d(0.06, 0, 0.15)}});
  const auto after = world.CalcPoses();
  EXPECT_GT(after[0].translation().x() - before[0].translation().x(), 0.05);
  EXPECT_LT(std::abs(after[0].translation().y() - before[0].translation().y()), 0.02);
  EXPECT_LT((after[1].translation() - before[1].translation()).norm(), 1e-4);
  EXPECT_EQ(r.moved_ids, std::vector<int>{1});
  EXPECT_TRUE(r.settle.settled);
  // Restoring the saved state puts everything back.
  world.RestoreState(saved);
  const auto restored = world.CalcPoses();
  EXPECT_LT((restored[0].translation() - before[0].translation()).norm(), 1e-12);
}

void ExpectSameScene(const World& world, const std::vector<ObjectGeometry>& objects,
                     const std::vector<Eigen::Isometry3d>& X_WO) {
  ASSERT_EQ(world.objects().size(), objects.size());
  const auto poses = world.CalcPoses();
  ASSERT_EQ(poses.size(), X_WO.size());
  for (size_t i = 0; i < objects.size(); ++i) {
    EXPECT_EQ(world.objects()[i].id, objects[i].id);
    EXPECT_EQ(world.objects()[i].category, objects[i].category);
    EXPECT_EQ(world.objects()[i].mass_kg, objects[i].mass_kg);
    EXPECT_LT((poses[i].matrix() - X_WO[i].matrix()).norm(), 1e-12) << "object " << i;
  }
}

// Issue 8: Reset(1), save A; Reset(2), save B; Restore(A); Reset(3); Restore(B) used to put
// B's poses on scene 3's objects (the scene was matched by a counter that Restore(A) wound
// back), and aborted when the object counts differed.
TEST(WorldTest, RestoringAStateBringsBackItsOwnSceneAfterOtherResets) {
  World world;
  world.Reset(1, Difficulty::kEasy);
  const WorldState a = world.SaveState();
  const std::vector<ObjectGeometry> objects_a = world.objects();
  const auto poses_a = world.CalcPoses();
  world.Reset(2, Difficulty::kEasy);
  const WorldState b = world.SaveState();
  const std::vector<ObjectGeometry> objects_b = world.objects();
  const auto poses_b = world.CalcPoses();
  world.RestoreState(a);
  ExpectSameScene(world, objects_a, poses_a);
  world.Reset(3, Difficulty::kEasy);
  const std::vector<ObjectGeometry> objects_3 = world.objects();
  world.RestoreState(b);
  ExpectSameScene(world, objects_b, poses_b);
  EXPECT_EQ(b.objects().size(), objects_b.size());
  // The scenes really differ, so the old code could not have passed by luck.
  bool differ = objects_3.size() != objects_b.size();
  for (size_t i = 0; !differ && i < objects_3.size(); ++i) {
    differ = objects_3[i].category != objects_b[i].category ||
             objects_3[i].mass_kg != objects_b[i].mass_kg;
  }
  EXPECT_TRUE(differ);
  // B was saved settled, so the restored scene is settled too.
  EXPECT_TRUE(world.IsSettled());
}

TEST(WorldTest, RestoringAStateOfADifferentObjectCountDoesNotAbort) {
  World world;
  world.ResetWith({Box(1, 0.04, 0.03, 0.02, 0.2)}, {PoseAt(0, 0, 0.021)}, false);
  const WorldState one = world.SaveState();
  world.ResetWith({Box(1, 0.04, 0.03, 0.02, 0.2), Box(2, 0.03, 0.03, 0.015, 0.1)},
                  {PoseAt(-0.1, 0, 0.021), PoseAt(0.1, 0.1, 0.016)}, false);
  const WorldState two = world.SaveState();
  world.RestoreState(one);
  ASSERT_EQ(world.objects().size(), 1u);
  EXPECT_LT((world.CalcPoses()[0].translation() - Eigen::Vector3d(0, 0, 0.021)).norm(), 1e-12);
  world.ResetWith({Box(1, 0.04, 0.03, 0.02, 0.2), Box(2, 0.03, 0.03, 0.015, 0.1),
                   Box(3, 0.03, 0.03, 0.015, 0.1)},
                  {PoseAt(0, 0, 0.021), PoseAt(0.1, 0.1, 0.016), PoseAt(-0.1, -0.1, 0.016)}, false);
  world.RestoreState(two);
  ASSERT_EQ(world.objects().size(), 2u);
  EXPECT_LT((world.CalcPoses()[0].translation() - Eigen::Vector3d(-0.1, 0, 0.021)).norm(), 1e-12);
  EXPECT_LT((world.CalcPoses()[1].translation() - Eigen::Vector3d(0.1, 0.1, 0.016)).norm(), 1e-12);
}

TEST(WorldTest, MisusedStatesThrowWithAMessage) {
  World world;
  try {
    world.SaveState();
    FAIL() << "saved a state before any reset";
  } catch (const std::logic_error& e) {
    EXPECT_STREQ(e.what(), "world: SaveState: no scene (call Reset first)");
  }
  world.ResetWith({Box(1, 0.04, 0.03, 0.02, 0.2)}, {PoseAt(0, 0, 0.021)}, false);
  const WorldState empty;
  EXPECT_TRUE(empty.empty());
  EXPECT_TRUE(empty.objects().empty());
  try {
    world.RestoreState(empty);
    FAIL() << "restored an empty state";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("world: RestoreState: the state holds no scene"),
              std::string::npos)
        << e.what();
  }
  ASSERT_EQ(world.objects().size(), 1u);
}

TEST(WorldTest, JsonRoundTripKeepsShapesAndPoses) {
  World world;
  world.Reset(2, Difficulty::kEasy);
  const std::string json = world.ExportSceneJson();
  World other;
  other.LoadSceneJson(json);
  ASSERT_EQ(other.objects().size(), world.objects().size());
  const auto pa = world.CalcPoses(), pb = other.CalcPoses();
  for (size_t i = 0; i < pa.size(); ++i) {
    EXPECT_EQ(other.objects()[i].category, world.objects()[i].category);
    EXPECT_EQ(other.objects()[i].shapes.size(), world.objects()[i].shapes.size());
    EXPECT_LT((pa[i].matrix() - pb[i].matrix()).norm(), 1e-9);
  }
  EXPECT_NE(json.find("\"format\": \"mqa.scene/1\""), std::string::npos);
  try {
    other.LoadSceneJson(R"({"format": "mqa.scene/1", "objects": [{"id": 1}]})");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "scene json: objects[0]: category: missing");
  }
}

TEST(WorldTest, DisplaceObjectResettles) {
  World world;
  world.Reset(4, Difficulty::kEasy);
  Eigen::Isometry3d X = world.CalcPoses()[0];
  X.translation().z() += 0.05;
  const ResetStats r = world.DisplaceObject(world.objects()[0].id, X);
  EXPECT_TRUE(r.settled);
  EXPECT_LT(world.CalcPoses()[0].translation().z(), X.translation().z() - 0.01);
  EXPECT_THROW(world.DisplaceObject(999, X), std::invalid_argument);
}

TEST(WorldTest, RemovingTheSupportOfAStackWakesWhatLayOnIt) {
  World world;
  world.ResetWith({Box(1, 0.05, 0.05, 0.02, 0.2), Box(2, 0.04, 0.04, 0.015, 0.1),
                   Box(3, 0.03, 0.03, 0.02, 0.1)},
                  {PoseAt(0, 0, 0.021), PoseAt(0, 0, 0.056), PoseAt(-0.17, 0.17, 0.021)}, true);
  ASSERT_GT(world.CalcPoses()[1].translation().z(), 0.045);  // 2 on 1
  const Eigen::Isometry3d far = world.CalcPoses()[2];
  const ResetStats r = world.DisplaceObject(1, PoseAt(0.17, 0.17, 0.021));
  EXPECT_TRUE(r.settled);
  EXPECT_NEAR(world.CalcPoses()[1].translation().z(), 0.015, 0.003);  // fell to the floor
  EXPECT_EQ(world.CalcPoses()[2].matrix(), far.matrix());             // never woken
}

TEST(WorldTest, BadInputThrowsWithAClearMessage) {
  World world;
  Eigen::Isometry3d bad = PoseAt(0, 0, 0.1);
  bad.translation().z() = INFINITY;
  try {
    world.ResetWith({Box(1, 0.03, 0.03, 0.02, 0.2)}, {bad}, false);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "world: object 1: X_WO: not finite");
  }
  EXPECT_THROW(world.ResetWith({Box(1, 0.03, 0.03, 0.02, 0.2)}, {}, false), std::invalid_argument);
  EXPECT_THROW(world.ResetWith({Box(0, 0.03, 0.03, 0.02, 0.2)}, {PoseAt(0, 0, 0.1)}, false),
               std::invalid_argument);
  EXPECT_THROW(world.ResetWith({Box(1, -0.03, 0.03, 0.02, 0.2)}, {PoseAt(0, 0, 0.1)}, false),
               std::invalid_argument);
  EXPECT_THROW(world.Reset(1, ParseDifficulty("impossible")), std::invalid_argument);
  EXPECT_THROW(world.ExecuteToolPath({}), std::invalid_argument);
  WorldOptions options;
  options.catalogue_path = "/nonexistent.yaml";
  EXPECT_THROW(World{options}, std::runtime_error);
}

}  // namespace
}  // namespace mqa::sim
