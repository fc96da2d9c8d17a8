#include "components/common/dds/scene_graph_wire.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace mqa::dds {
namespace {

using ::testing::HasSubstr;

// A graph with every field set: two nodes (one relocated twice), edges of each source. Values
// are exact in float so the float wire fields give them back unchanged.
graph::SceneGraph FullGraph() {
  graph::SceneGraph g;
  g.episode_id = "ep-3";
  g.step = 4;
  graph::Node a;
  a.id = 7;
  a.category = "book";
  a.score = 0.75;
  a.bbox = {10, 20, 30.5, 40};
  a.mask_area_px = 900;
  a.visible_fraction = 0.5;
  a.max_visible_fraction = 1.0;
  a.p_W = {0.125, -0.25, 0.03};
  a.first_step = 0;
  a.last_step = 4;
  a.seen = true;
  a.visible_now = true;
  a.placements = {{0, {12, 20, 30.5, 40}, {0.1, -0.25, 0.03}},
                  {2, {11, 20, 30.5, 40}, {0.11, -0.25, 0.03}},
                  {4, a.bbox, a.p_W}};
  graph::Node b;
  b.id = 9;
  b.category = "pen";
  b.score = 0.5;
  b.first_step = 1;
  b.last_step = 1;
  g.nodes = {a, b};
  g.edges = {{7, 9, graph::Relation::kAbove, 4, graph::EdgeSource::kObservedNow},
             {9, 7, graph::Relation::kBelow, 1, graph::EdgeSource::kObservedEarlier},
             {7, 9, graph::Relation::kNearby, 2, graph::EdgeSource::kInferred}};
  return g;
}

TEST(SceneGraphWireTest, RoundTripKeepsEveryFieldAndThePlacements) {
  const graph::SceneGraph g = FullGraph();
  const mqa::msg::SceneGraph w = ToWire(g);
  ASSERT_EQ(w.nodes().size(), 2u);
  ASSERT_EQ(w.nodes()[0].placements().size(), 3u);
  EXPECT_EQ(w.nodes()[0].placements()[1].step(), 2u);
  EXPECT_EQ(w.nodes()[1].placements().size(), 0u);
  const graph::SceneGraph back = FromWire(w);
  EXPECT_EQ(back, g);
  EXPECT_EQ(back.nodes[0].Relocations(), 2);
}

TEST(SceneGraphWireTest, UnknownRelationOrEdgeSourceIsRefused) {
  mqa::msg::SceneGraph w = ToWire(FullGraph());
  w.edges()[0].relation(9);
  EXPECT_THROW(
      {
        try {
          FromWire(w);
        } catch (const std::invalid_argument& e) {
          EXPECT_THAT(e.what(), HasSubstr("unknown relation 9"));
          throw;
        }
      },
      std::invalid_argument);
  w = ToWire(FullGraph());
  w.edges()[1].source(7);
  EXPECT_THROW(FromWire(w), std::invalid_argument);
}

}  // namespace
}  // namespace mqa::dds
