#include "components/eval/graph_eval.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "simulation/dataset/test/write_split.h"

namespace mqa::eval {
namespace {

using graph::EdgeSource;
using graph::Relation;

graph::Edge E(int src, int dst, Relation r, int step, EdgeSource s = EdgeSource::kObservedNow) {
  return {src, dst, r, step, s};
}

// Persistent ids 10, 20, 30, 40 stand for truth objects 1, 2, 3, 4.
graph::SceneGraph Graph() {
  graph::SceneGraph g;
  g.episode_id = "e";
  g.step = 2;
  g.edges = {
      E(10, 20, Relation::kAbove, 2),
      E(20, 10, Relation::kBelow, 2),  // right: 1 above 2
      E(30, 40, Relation::kAbove, 2),
      E(40, 30, Relation::kBelow, 2),                                // wrong way round
      E(10, 30, Relation::kNearby, 2),                               // right
      E(20, 40, Relation::kNearby, 2),                               // not in the truth
      E(30, 20, Relation::kAbove, 1, EdgeSource::kObservedEarlier),  // not of this frame
      E(40, 10, Relation::kAbove, 2, EdgeSource::kInferred),         // not observed
  };
  return g;
}

const std::map<int, int> kNodeToTruth = {{10, 1}, {20, 2}, {30, 3}, {40, 4}};

TEST(ScoreFrameRelations, CountsOrderedStackedAndUnorderedNearbyPairs) {
  const std::vector<TruthRelation> truth = {
      {1, 2, Relation::kAbove},  {2, 1, Relation::kBelow},   // found
      {4, 3, Relation::kAbove},  {3, 4, Relation::kBelow},   // the graph has it reversed
      {5, 1, Relation::kAbove},  {1, 5, Relation::kBelow},   // 5 not detected
      {3, 1, Relation::kNearby}, {1, 3, Relation::kNearby},  // both spellings: one pair
      {2, 3, Relation::kNearby},                             // missed
  };
  const FrameRelationScore s = ScoreFrameRelations(Graph(), kNodeToTruth, truth, {1, 2, 3, 4});
  EXPECT_EQ(s.above_below.predicted, 2);
  EXPECT_EQ(s.above_below.tp, 1);
  EXPECT_EQ(s.above_below.truth, 2);
  EXPECT_EQ(s.above_below.truth_all, 3);
  EXPECT_DOUBLE_EQ(s.above_below.Precision(), 0.5);
  EXPECT_DOUBLE_EQ(s.above_below.Recall(), 0.5);
  EXPECT_DOUBLE_EQ(s.above_below.RecallAll(), 1.0 / 3);
  EXPECT_EQ(s.nearby.predicted, 2);
  EXPECT_EQ(s.nearby.tp, 1);
  EXPECT_EQ(s.nearby.truth, 2);
  EXPECT_DOUBLE_EQ(s.nearby.Precision(), 0.5);
  EXPECT_DOUBLE_EQ(s.nearby.Recall(), 0.5);
}

// The errors of Graph() against its truth: the reversed pair is one false positive (3 above 4)
// and one false negative (4 above 3), each naming what the other side said; 1 above 2 is right.
// Only 1-2 touch: the touching recall counts that pair alone.
TEST(ScoreFrameRelations, ListsMistakesAndTheTouchingRecall) {
  const std::vector<TruthRelation> truth = {
      {1, 2, Relation::kAbove}, {2, 1, Relation::kBelow}, {4, 3, Relation::kAbove},
      {3, 4, Relation::kBelow}, {2, 4, Relation::kAbove}, {4, 2, Relation::kBelow},
  };
  FrameRelationMistakes m;
  const std::set<std::pair<int, int>> touching = {{1, 2}, {2, 4}};
  const FrameRelationScore s =
      ScoreFrameRelations(Graph(), kNodeToTruth, truth, {1, 2, 3, 4}, &m, &touching);
  EXPECT_EQ(m.false_positives, (std::vector<RelationMistake>{{3, 4, "reversed"}}));
  // 2 above 4 was predicted nearby; 4 above 3 the other way round.
  EXPECT_EQ(m.false_negatives,
            (std::vector<RelationMistake>{{2, 4, "nearby"}, {4, 3, "reversed"}}));
  EXPECT_EQ(s.above_below.truth_touching, 2);
  EXPECT_EQ(s.above_below.tp_touching, 1);
  EXPECT_DOUBLE_EQ(s.above_below.RecallTouching(), 0.5);
  EXPECT_DOUBLE_EQ(s.above_below.Recall(), 1.0 / 3);
}

TEST(TouchingPairs, MasksWithinTwoPixels) {
  graph::FrameDetections f;
  f.width = 20;
  f.height = 10;
  const auto det = [&](int id, int u0, int u1) {
    graph::Detection d;
    d.id = id;
    d.mask.width = f.width;
    d.mask.height = f.height;
    d.mask.data.assign(200, 0);
    for (int v = 2; v < 8; ++v) {
      for (int u = u0; u < u1; ++u) d.mask.data[v * 20 + u] = 1;
    }
    return d;
  };
  // 7 spans columns 0-3, 5 columns 5-8 (one empty column between: touching), 9 columns 12-15
  // (three empty columns after 5: not touching).
  f.detections = {det(7, 0, 4), det(5, 5, 9), det(9, 12, 16)};
  EXPECT_EQ(TouchingPairs(f), (std::set<std::pair<int, int>>{{5, 7}}));
  EXPECT_EQ(TouchingPairs(f, 3), (std::set<std::pair<int, int>>{{5, 7}}));
  EXPECT_EQ(TouchingPairs(f, 4), (std::set<std::pair<int, int>>{{5, 7}, {5, 9}}));
}

TEST(ScoreFrameRelations, UnmappedNodesAreWrongAndEmptyIsZero) {
  graph::SceneGraph g;
  g.step = 0;
  g.edges = {E(7, 8, Relation::kAbove, 0), E(8, 7, Relation::kBelow, 0)};
  const FrameRelationScore s = ScoreFrameRelations(g, {}, {{1, 2, Relation::kAbove}}, {1, 2});
  EXPECT_EQ(s.above_below.predicted, 1);
  EXPECT_EQ(s.above_below.tp, 0);
  EXPECT_EQ(s.above_below.truth, 1);
  EXPECT_DOUBLE_EQ(s.nearby.Precision(), 0.0);
  EXPECT_DOUBLE_EQ(s.nearby.Recall(), 0.0);
}

TEST(NodeToTruth, InvertsTheAssignment) {
  const std::map<int, int> m = NodeToTruth({{3, 1}, {5, 2}});
  EXPECT_EQ(m, (std::map<int, int>{{1, 3}, {2, 5}}));
  EXPECT_EQ(NodeToTruth({{3, 1}, {5, 2}}, {{3, 30}}), (std::map<int, int>{{1, 30}}));
  EXPECT_THROW(NodeToTruth({{3, 1}, {5, 1}}), std::invalid_argument);
}

TEST(ScoreAlignment, ANodeIsRightOnlyWhenItKeepsOneTruthObject) {
  // Node 1 always object 7; node 2 swaps from 8 to 9 at step 1 (misaligned); node 3 takes 8
  // at step 1 (object 8 now has two ids); node 4 appears at step 2 only.
  const std::vector<std::map<int, int>> steps = {
      {{1, 7}, {2, 8}},
      {{1, 7}, {2, 9}, {3, 8}},
      {{1, 7}, {4, 10}},
  };
  const AlignmentCounts a = ScoreAlignment(steps);
  EXPECT_EQ(a.nodes, 4);
  EXPECT_EQ(a.consistent, 3);
  EXPECT_DOUBLE_EQ(a.Accuracy(), 0.75);
  EXPECT_EQ(a.truth_objects, 4);
  EXPECT_EQ(a.truth_unique, 3);  // 8 carried ids 2 and 3
  EXPECT_EQ(a.inconsistent_episodes, 1);

  AlignmentCounts pooled = a;
  pooled += ScoreAlignment({{{1, 1}}, {{1, 1}}});
  EXPECT_EQ(pooled.nodes, 5);
  EXPECT_EQ(pooled.consistent, 4);
  EXPECT_EQ(pooled.inconsistent_episodes, 1);
  EXPECT_DOUBLE_EQ(AlignmentCounts{}.Accuracy(), 1.0);
}

TEST(ScoreAlignment, HiddenStepsAreNeitherRightNorWrong) {
  // Node 1 is object 7, unmatched at step 1 (hidden), object 7 again at step 2.
  const AlignmentCounts a = ScoreAlignment({{{1, 7}}, {}, {{1, 7}}});
  EXPECT_EQ(a.nodes, 1);
  EXPECT_EQ(a.consistent, 1);
}

TEST(RunGraphEval, RejectsUnknownBackendMissingModelAndMissingData) {
  GraphEvalOptions o;
  o.perception = "mask-rcnn";
  try {
    RunGraphEval("/nonexistent", o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mask-rcnn"), std::string::npos) << e.what();
  }
  o.perception = "learned";
  o.model = "/nonexistent/model.pt";
  try {
    RunGraphEval("/nonexistent", o);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/model.pt"), std::string::npos) << e.what();
  }
  o.perception = "ground-truth";
  EXPECT_ANY_THROW(RunGraphEval("/nonexistent/mqa-graph-eval", o));
}

// The learned detector on a dataset's recorded frames: its detections are scored against the
// truth through the mask match, never handed the truth.
TEST(RunGraphEval, TheLearnedDetectorOnRecordedFrames) {
  const std::string dir = ::testing::TempDir() + "/graph_eval_learned";
  std::filesystem::remove_all(dir);
  ASSERT_EQ(
      dataset::testing::WriteSplit(dir, dataset::Split::kTest, dataset::Difficulty::kEasy, 2, 1, 5),
      2);
  GraphEvalOptions o;
  const GraphEvalReport truth = RunGraphEval(dir, o);
  o.perception = "learned";  // the shipped weights
  const GraphEvalReport learned = RunGraphEval(dir, o);
  EXPECT_EQ(learned.frames, truth.frames);
  EXPECT_GT(learned.frames, 0);
  const RelationCounts& t = truth.relations.above_below;
  const RelationCounts& l = learned.relations.above_below;
  EXPECT_EQ(l.truth_all, t.truth_all);  // the same truth pairs, whatever was detected
  EXPECT_LE(l.truth, l.truth_all);
  EXPECT_LE(l.tp, std::min(l.predicted, l.truth));
}

}  // namespace
}  // namespace mqa::eval
