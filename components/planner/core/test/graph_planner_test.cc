#include "components/planner/core/graph_planner.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mqa::planner {
namespace {

using graph::Edge;
using graph::EdgeSource;
using graph::Node;
using graph::Relation;
using graph::SceneGraph;
using questions::Program;
using questions::QuestionType;

Node MakeNode(int id, const std::string& category, graph::BoxPx box, double vf) {
  Node n;
  n.id = id;
  n.category = category;
  n.bbox = box;
  n.visible_fraction = vf;
  n.max_visible_fraction = vf;
  n.seen = vf >= 0.5;
  n.visible_now = true;
  return n;
}

void Stack(SceneGraph& g, int upper, int lower) {
  g.edges.push_back({upper, lower, Relation::kAbove, g.step, EdgeSource::kObservedNow});
  g.edges.push_back({lower, upper, Relation::kBelow, g.step, EdgeSource::kObservedNow});
}

// A key mostly under a book near the bin centre, a cup far away.
SceneGraph KeyUnderBook() {
  SceneGraph g;
  g.episode_id = "ep";
  g.nodes = {MakeNode(1, "key", {100, 100, 20, 10}, 0.2),
             MakeNode(2, "book", {90, 90, 50, 40}, 1.0),
             MakeNode(3, "cup", {40, 160, 20, 20}, 1.0)};
  Stack(g, 2, 1);
  return g;
}

TEST(PushGeometryTest, StartsBesideTheBoxAndInsideTheBin) {
  const graph::BoxPx box{100, 100, 24, 24};
  const auto candidates = CandidatePushes(box, box, {});
  ASSERT_EQ(candidates.size(), 8u);
  for (const auto& c : candidates) {
    const double cx = CellCentrePx(c.push.grid_x), cy = CellCentrePx(c.push.grid_y);
    // The start cell is outside the box (the rod comes down beside it) and behind it.
    const bool inside = cx >= box.x && cx < box.x + box.w && cy >= box.y && cy < box.y + box.h;
    EXPECT_FALSE(inside) << c.push.direction;
    const double ux = std::cos(c.push.direction * M_PI / 4);
    const double uy = std::sin(c.push.direction * M_PI / 4);
    EXPECT_LT((cx - box.CentreX()) * ux + (cy - box.CentreY()) * uy, 0) << c.push.direction;
  }
  // A box at the left wall cannot be pushed leftwards from its right... but never from outside.
  const graph::BoxPx left{20, 100, 20, 20};
  for (const auto& c : CandidatePushes(left, left, {})) {
    EXPECT_GE(CellCentrePx(c.push.grid_x), kBinLoPx);
  }
}

TEST(PushGeometryTest, PrefersFreeSpaceInsideTheBin) {
  // An object near the right wall with neighbours above and below is pushed left
  // (directions 3, 4 or 5: free space), not into the wall, not onto the neighbours.
  const graph::BoxPx box{150, 100, 20, 20};
  const auto candidates = CandidatePushes(box, box, {{140, 145, 50, 40}, {140, 35, 50, 40}});
  ASSERT_FALSE(candidates.empty());
  const int best = candidates.front().push.direction;
  EXPECT_TRUE(best >= 3 && best <= 5) << best;
  EXPECT_DOUBLE_EQ(candidates.front().score, 0.0);
  EXPECT_GT(candidates.back().score, 1.0);  // into the wall or a neighbour
}

TEST(GraphPlannerTest, PushesTheOccluderOfAHiddenTarget) {
  const SceneGraph g = KeyUnderBook();
  const PlanStep s = PlanGraphStep({QuestionType::kExist, "key", ""}, g, {});
  ASSERT_FALSE(s.stop) << s.reason;
  EXPECT_EQ(s.pushed_node, 2);
  EXPECT_EQ(s.target_node, 1);
}

TEST(GraphPlannerTest, StopsWhenTheEvidenceIsSeen) {
  SceneGraph g = KeyUnderBook();
  g.nodes[0].max_visible_fraction = 0.9;
  g.nodes[0].seen = true;
  const PlanStep s = PlanGraphStep({QuestionType::kExist, "key", ""}, g, {});
  EXPECT_TRUE(s.stop);
}

TEST(GraphPlannerTest, AbsentObjectExploresPilesThenStops) {
  const SceneGraph g = KeyUnderBook();
  PlannerMemory memory;
  const PlanStep s = PlanGraphStep({QuestionType::kExist, "pen", ""}, g, memory);
  ASSERT_FALSE(s.stop);
  EXPECT_EQ(s.pushed_node, 2);  // the pile top first
  memory.pushed = {1, 2, 3};
  EXPECT_TRUE(PlanGraphStep({QuestionType::kExist, "pen", ""}, g, memory).stop);
}

TEST(GraphPlannerTest, SpatialPushesTheReferenceOnceThenStops) {
  SceneGraph g;
  g.nodes = {MakeNode(1, "clock", {80, 80, 40, 40}, 1.0), MakeNode(2, "cup", {30, 30, 20, 20}, 1)};
  PlannerMemory memory;
  const Program what{QuestionType::kSpatialWhat, "clock", ""};
  const PlanStep s = PlanGraphStep(what, g, memory);
  ASSERT_FALSE(s.stop);
  EXPECT_EQ(s.pushed_node, 1);
  memory.pushed.insert(1);
  EXPECT_TRUE(PlanGraphStep(what, g, memory).stop);
  // Seeing something under the clock answers at once.
  g.nodes.push_back(MakeNode(3, "key", {90, 90, 10, 10}, 0.3));
  Stack(g, 1, 3);
  EXPECT_TRUE(PlanGraphStep(what, g, {}).stop);
  EXPECT_TRUE(PlanGraphStep({QuestionType::kSpatialYesNo, "key", "clock"}, g, {}).stop);
  // Another category under the clock does not answer "is there a pen under the clock".
  EXPECT_FALSE(PlanGraphStep({QuestionType::kSpatialYesNo, "pen", "clock"}, g, {}).stop);
}

TEST(GraphPlannerTest, FailedDirectionsAreNotProposedAgain) {
  const SceneGraph g = KeyUnderBook();
  PlannerMemory memory;
  const PlanStep first = PlanGraphStep({QuestionType::kCount, "key", ""}, g, memory);
  ASSERT_FALSE(first.stop);
  memory.failed.insert({first.pushed_node, first.push.direction});
  const PlanStep second = PlanGraphStep({QuestionType::kCount, "key", ""}, g, memory);
  ASSERT_FALSE(second.stop);
  EXPECT_FALSE(second.pushed_node == first.pushed_node &&
               second.push.direction == first.push.direction);
}

TEST(GraphPlannerTest, MovedAtNamesTheNodesRelocatedAtAStep) {
  SceneGraph g = KeyUnderBook();
  // Node 1 first placed at step 0 and relocated at step 2; node 2 placed once at step 2 (new
  // there, not moved); node 3 relocated at step 1 only.
  g.nodes[0].placements = {{0, {100, 100, 20, 10}, {}}, {2, {140, 100, 20, 10}, {}}};
  g.nodes[1].placements = {{2, {90, 90, 50, 40}, {}}};
  g.nodes[2].placements = {{0, {40, 160, 20, 20}, {}}, {1, {60, 160, 20, 20}, {}}};
  EXPECT_EQ(MovedAt(g, 2), (std::vector<int>{1}));
  EXPECT_EQ(MovedAt(g, 1), (std::vector<int>{3}));
  EXPECT_TRUE(MovedAt(g, 3).empty());
}

TEST(GraphPlannerTest, RejectsAProgramWithoutCategory) {
  EXPECT_THROW(PlanGraphStep({QuestionType::kCount, "", ""}, KeyUnderBook(), {}),
               std::invalid_argument);
}

}  // namespace
}  // namespace mqa::planner
