// The answerer on hand-built dynamic scene graphs: counts with objects hidden
// then seen, EXIST by BFS vs lookup, and yes/no of every type with evidence.

#include "components/qa/core/answerer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace mqa::qa {
namespace {

using graph::Edge;
using graph::EdgeSource;
using graph::Node;
using graph::Relation;
using graph::SceneGraph;
using questions::Program;
using questions::QuestionType;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

Node N(int id, const std::string& category, bool visible_now = true) {
  Node n;
  n.id = id;
  n.category = category;
  n.seen = true;
  n.visible_now = visible_now;
  return n;
}

// `upper` lies on `lower`, stored both ways as the graph store does.
void Stack(SceneGraph& g, int upper, int lower, EdgeSource source = EdgeSource::kObservedNow) {
  g.edges.push_back({upper, lower, Relation::kAbove, g.step, source});
  g.edges.push_back({lower, upper, Relation::kBelow, g.step, source});
}

void Near(SceneGraph& g, int x, int y) {
  g.edges.push_back(
      {std::min(x, y), std::max(x, y), Relation::kNearby, g.step, EdgeSource::kObservedNow});
}

// Step 3 of an episode: pen 1 was hidden under the book 2 at step 0 and seen
// after a push (now visible); pen 5 is hidden now (seen earlier); key 7 lies
// alone, unconnected; cup 4 sits near the book.
SceneGraph Episode() {
  SceneGraph g;
  g.episode_id = "ep-1";
  g.step = 3;
  g.nodes = {N(1, "pen"), N(2, "book"), N(4, "cup"), N(5, "pen", false), N(7, "key")};
  Stack(g, 2, 1, EdgeSource::kObservedEarlier);
  Stack(g, 2, 5, EdgeSource::kInferred);
  Near(g, 2, 4);
  return g;
}

Program P(QuestionType type, const std::string& a, const std::string& b = "") {
  return {type, a, b};
}

TEST(AnswererTest, CountUsesEveryNodeHiddenOrSeen) {
  const AnswerResult r = AnswerQuestion(P(QuestionType::kCount, "pen"), Episode());
  EXPECT_EQ(r.answer, "2");
  EXPECT_THAT(r.evidence_ids, ElementsAre(1, 5));
  EXPECT_EQ(r.graph_step, 3);
  EXPECT_EQ(r.episode_id, "ep-1");
  const AnswerResult none = AnswerQuestion(P(QuestionType::kCount, "wallet"), Episode());
  EXPECT_EQ(none.answer, "0");
  EXPECT_THAT(none.evidence_ids, IsEmpty());
}

TEST(AnswererTest, KeyNodeAndBreadthFirstSearch) {
  const SceneGraph g = Episode();
  EXPECT_EQ(KeyNode(g), 2);  // the book touches 5 edges
  EXPECT_THAT(BreadthFirstFrom(g, 2), ElementsAre(1, 2, 4, 5));
  EXPECT_THAT(BreadthFirstFrom(g, 7), ElementsAre(7));
  EXPECT_THAT(BreadthFirstFrom(g, 99), IsEmpty());
  EXPECT_EQ(KeyNode(SceneGraph{}), -1);
  SceneGraph tie;
  tie.nodes = {N(3, "pen"), N(8, "cup")};
  EXPECT_EQ(KeyNode(tie), 3);
}

TEST(AnswererTest, ExistAgreesWhenConnected) {
  const AnswerResult r = AnswerQuestion(P(QuestionType::kExist, "cup"), Episode());
  EXPECT_EQ(r.answer, "yes");
  EXPECT_EQ(r.exist_by_bfs, true);
  EXPECT_EQ(r.exist_by_lookup, true);
  EXPECT_FALSE(r.bfs_differs);
  EXPECT_EQ(r.key_node_id, 2);
  EXPECT_THAT(r.evidence_ids, ElementsAre(4));
  EXPECT_EQ(r.note, "");
  const AnswerResult no = AnswerQuestion(P(QuestionType::kExist, "wallet"), Episode());
  EXPECT_EQ(no.answer, "no");
  EXPECT_EQ(no.exist_by_bfs, false);
  EXPECT_FALSE(no.bfs_differs);
}

TEST(AnswererTest, ExistLookupFindsWhatBfsCannotReach) {
  const AnswerResult r = AnswerQuestion(P(QuestionType::kExist, "key"), Episode());
  EXPECT_EQ(r.answer, "yes");  // the lookup answers
  EXPECT_EQ(r.exist_by_bfs, false);
  EXPECT_EQ(r.exist_by_lookup, true);
  EXPECT_TRUE(r.bfs_differs);
  EXPECT_THAT(r.evidence_ids, ElementsAre(7));
  EXPECT_THAT(r.note, HasSubstr("key node 2"));
  const AnswerResult empty = AnswerQuestion(P(QuestionType::kExist, "key"), SceneGraph{});
  EXPECT_EQ(empty.answer, "no");
  EXPECT_EQ(empty.key_node_id, -1);
}

TEST(AnswererTest, SpatialYesNoByAnyEdgeSource) {
  const AnswerResult yes = AnswerQuestion(P(QuestionType::kSpatialYesNo, "pen", "book"), Episode());
  EXPECT_EQ(yes.answer, "yes");
  EXPECT_THAT(yes.evidence_ids, ElementsAre(1, 2, 5));
  // The other way round: the book is not under a pen.
  const AnswerResult no = AnswerQuestion(P(QuestionType::kSpatialYesNo, "book", "pen"), Episode());
  EXPECT_EQ(no.answer, "no");
  EXPECT_THAT(no.evidence_ids, ElementsAre(1, 5));
  EXPECT_EQ(no.note, "");
  // Nearby is not under.
  EXPECT_EQ(AnswerQuestion(P(QuestionType::kSpatialYesNo, "cup", "book"), Episode()).answer, "no");
  // Only a below edge (the other spelling) is enough.
  SceneGraph g;
  g.nodes = {N(1, "key"), N(2, "wallet")};
  g.edges = {{1, 2, Relation::kBelow, 0, EdgeSource::kObservedNow}};
  EXPECT_EQ(AnswerQuestion(P(QuestionType::kSpatialYesNo, "key", "wallet"), g).answer, "yes");
}

TEST(AnswererTest, SpatialYesNoWithoutTheReferenceSaysSo) {
  const AnswerResult r = AnswerQuestion(P(QuestionType::kSpatialYesNo, "pen", "clock"), Episode());
  EXPECT_EQ(r.answer, "no");
  EXPECT_THAT(r.note, HasSubstr("no clock in the scene graph"));
  EXPECT_THAT(r.evidence_ids, IsEmpty());
}

TEST(AnswererTest, SpatialWhat) {
  const AnswerResult r = AnswerQuestion(P(QuestionType::kSpatialWhat, "book"), Episode());
  EXPECT_EQ(r.answer, "pen");
  EXPECT_THAT(r.evidence_ids, ElementsAre(1, 2, 5));
  const AnswerResult nothing = AnswerQuestion(P(QuestionType::kSpatialWhat, "cup"), Episode());
  EXPECT_EQ(nothing.answer, "nothing");
  EXPECT_THAT(nothing.evidence_ids, ElementsAre(4));
  EXPECT_EQ(nothing.note, "");
  const AnswerResult absent = AnswerQuestion(P(QuestionType::kSpatialWhat, "clock"), Episode());
  EXPECT_EQ(absent.answer, "nothing");
  EXPECT_THAT(absent.note, HasSubstr("no clock in the scene graph"));
}

TEST(AnswererTest, SpatialWhatSeveralCategoriesMostNodesThenLowestId) {
  SceneGraph g;
  g.nodes = {N(1, "book"), N(2, "pen"), N(3, "key"), N(4, "key"), N(5, "eraser")};
  Stack(g, 1, 2);
  Stack(g, 1, 3);
  Stack(g, 1, 4);
  AnswerResult r = AnswerQuestion(P(QuestionType::kSpatialWhat, "book"), g);
  EXPECT_EQ(r.answer, "key");  // two keys beat one pen
  EXPECT_THAT(r.evidence_ids, ElementsAre(1, 3, 4));
  EXPECT_THAT(r.note, HasSubstr("several categories"));
  // One pen (id 2) and one eraser (id 5): the lowest id wins.
  g.edges.clear();
  Stack(g, 1, 5);
  Stack(g, 1, 2);
  r = AnswerQuestion(P(QuestionType::kSpatialWhat, "book"), g);
  EXPECT_EQ(r.answer, "pen");
}

TEST(AnswererTest, ProgramWithoutArgumentsIsAnError) {
  EXPECT_THROW(AnswerQuestion(P(QuestionType::kCount, ""), Episode()), std::invalid_argument);
  EXPECT_THROW(AnswerQuestion(P(QuestionType::kSpatialYesNo, "pen", ""), Episode()),
               std::invalid_argument);
}

}  // namespace
}  // namespace mqa::qa
