// SceneGraph: queries, JSON round trip and its errors, DOT export.

#include "components/common/scene_graph/scene_graph.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace mqa::graph {
namespace {

// Three nodes: 2 lies on 1 (both spellings), 3 is near 1 and hidden now.
SceneGraph MakeGraph() {
  SceneGraph g;
  g.episode_id = "ep-7";
  g.step = 3;
  for (int id = 1; id <= 3; ++id) {
    Node n;
    n.id = id;
    n.category = id == 3 ? "cup" : "book";
    n.score = 0.5 + 0.1 * id;
    n.bbox = BoxPx{1.5 * id, 2.0, 10.25, 20.0};
    n.mask_area_px = 100 * id;
    n.visible_fraction = 0.25 * id;
    n.max_visible_fraction = 0.8;
    n.p_W = Vec3{0.01 * id, -0.02, 0.03};
    n.first_step = 0;
    n.last_step = id;
    n.seen = id != 2;
    n.visible_now = id != 3;
    // Node 2 was pushed at step 2; node 1 never moved; node 3 has no history (as in v1).
    if (id == 1) n.placements = {Placement{0, n.bbox, n.p_W}};
    if (id == 2) {
      n.placements = {Placement{0, BoxPx{1, 2, 10, 20}, Vec3{0.01, 0.02, 0.03}},
                      Placement{2, n.bbox, n.p_W}};
    }
    g.nodes.push_back(n);
  }
  g.edges.push_back(Edge{2, 1, Relation::kAbove, 3, EdgeSource::kObservedNow});
  g.edges.push_back(Edge{1, 2, Relation::kBelow, 3, EdgeSource::kObservedNow});
  g.edges.push_back(Edge{1, 3, Relation::kNearby, 1, EdgeSource::kObservedEarlier});
  g.edges.push_back(Edge{3, 2, Relation::kBelow, 2, EdgeSource::kInferred});
  return g;
}

TEST(SceneGraphTest, Queries) {
  const SceneGraph g = MakeGraph();
  ASSERT_NE(g.FindNode(2), nullptr);
  EXPECT_EQ(g.FindNode(2)->category, "book");
  EXPECT_EQ(g.FindNode(9), nullptr);
  EXPECT_EQ(g.NodesOf("book"), (std::vector<int>{1, 2}));
  EXPECT_TRUE(g.IsUnder(1, 2));
  EXPECT_TRUE(g.IsUnder(3, 2));
  EXPECT_FALSE(g.IsUnder(2, 1));
  EXPECT_EQ(g.NodesUnder(2), (std::vector<int>{1, 3}));
  EXPECT_EQ(g.Degree(1), 3);
}

TEST(SceneGraphTest, JsonRoundTrip) {
  const SceneGraph g = MakeGraph();
  EXPECT_EQ(SceneGraphFromJson(ToJson(g)), g);
  EXPECT_EQ(SceneGraphFromJson(ToJson(g, 2)), g);
  const SceneGraph empty;
  EXPECT_EQ(SceneGraphFromJson(ToJson(empty)), empty);
}

TEST(SceneGraphTest, PlacementsRoundTripAndCountRelocations) {
  const SceneGraph g = MakeGraph();
  EXPECT_EQ(g.FindNode(1)->Relocations(), 0);
  EXPECT_EQ(g.FindNode(2)->Relocations(), 1);
  EXPECT_EQ(g.FindNode(3)->Relocations(), 0);
  const SceneGraph back = SceneGraphFromJson(ToJson(g));
  ASSERT_EQ(back.FindNode(2)->placements.size(), 2u);
  EXPECT_EQ(back.FindNode(2)->placements[0].bbox, (BoxPx{1, 2, 10, 20}));
  EXPECT_EQ(back.FindNode(2)->placements[1].step, 2);
  EXPECT_NE(ToJson(g).find("\"version\":2"), std::string::npos);
}

// A graph written before placements existed (JSON version 1) still reads, with no history.
TEST(SceneGraphTest, ReadsVersion1) {
  const std::string v1 =
      R"({"version":1,"episode_id":"e","step":2,"nodes":[{"id":1,"category":"cup","score":1,)"
      R"("bbox":[1,2,3,4],"mask_area_px":12,"visible_fraction":0.5,"max_visible_fraction":0.5,)"
      R"("p_W":[0.1,0.2,0.3],"first_step":0,"last_step":2,"seen":true,"visible_now":true}],)"
      R"("edges":[]})";
  const SceneGraph g = SceneGraphFromJson(v1);
  ASSERT_EQ(g.nodes.size(), 1u);
  EXPECT_EQ(g.nodes[0].bbox, (BoxPx{1, 2, 3, 4}));
  EXPECT_TRUE(g.nodes[0].placements.empty());
  EXPECT_EQ(g.nodes[0].Relocations(), 0);
}

TEST(SceneGraphTest, JsonErrorsNameTheField) {
  std::string json = ToJson(MakeGraph());
  auto expect_error = [](const std::string& text, const std::string& needle) {
    try {
      SceneGraphFromJson(text);
      ADD_FAILURE() << "no error for " << text;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error("{", "scene graph json");
  expect_error(R"({"version":3,"episode_id":"e","step":0,"nodes":[],"edges":[]})", "version 3");
  // Version 2 nodes must carry their placements, each with step, bbox and p_W.
  const std::string node =
      R"({"id":1,"category":"cup","score":1,"bbox":[0,0,1,1],"mask_area_px":1,)"
      R"("visible_fraction":1,"max_visible_fraction":1,"p_W":[0,0,0],"first_step":0,)"
      R"("last_step":0,"seen":true,"visible_now":true)";
  expect_error(R"({"version":2,"episode_id":"e","step":0,"nodes":[)" + node + R"(}],"edges":[]})",
               "nodes[0].placements");
  expect_error(R"({"version":2,"episode_id":"e","step":0,"nodes":[)" + node +
                   R"(,"placements":[{"step":0,"bbox":[0,0,1]}]}],"edges":[]})",
               "nodes[0].placements[0].bbox");
  expect_error(R"({"version":1,"step":0,"nodes":[],"edges":[]})", "episode_id");
  expect_error(R"({"version":1,"episode_id":"e","step":0,"nodes":[{"id":1}],"edges":[]})",
               "nodes[0].category");
  expect_error(R"({"version":1,"episode_id":"e","step":0,"nodes":[],"edges":[{"src":1,"dst":2,)"
               R"("relation":"on","step":0,"source":"now"}]})",
               "relation");
}

TEST(SceneGraphTest, DotHasNodesAndEdges) {
  const std::string dot = ToDot(MakeGraph());
  EXPECT_NE(dot.find("n1 [label=\"1: book\""), std::string::npos) << dot;
  EXPECT_NE(dot.find("n3 [label=\"3: cup\", color=grey"), std::string::npos) << dot;
  EXPECT_NE(dot.find("n2 -> n1 [label=\"above\"]"), std::string::npos) << dot;
  EXPECT_NE(dot.find("n1 -> n3 [label=\"nearby\", style=dashed"), std::string::npos) << dot;
  EXPECT_NE(dot.find("n3 -> n2 [label=\"below\", style=dotted"), std::string::npos) << dot;
}

TEST(SceneGraphTest, Names) {
  for (Relation r : {Relation::kAbove, Relation::kBelow, Relation::kNearby}) {
    EXPECT_EQ(ParseRelation(RelationName(r)), r);
  }
  for (EdgeSource s :
       {EdgeSource::kObservedNow, EdgeSource::kObservedEarlier, EdgeSource::kInferred}) {
    EXPECT_EQ(ParseEdgeSource(EdgeSourceName(s)), s);
  }
  EXPECT_THROW(ParseRelation("on"), std::invalid_argument);
  EXPECT_THROW(ParseEdgeSource("later"), std::invalid_argument);
}

}  // namespace
}  // namespace mqa::graph
