#include "components/eval/answer_errors.h"

#include <gtest/gtest.h>

namespace mqa::eval {
namespace {

using questions::Program;
using questions::QuestionType;

// A scene: pen 1 under notebook 2, key 3 beside them, a can 4.
sim::FrameTruth Scene() {
  sim::FrameTruth t;
  const auto object = [](int id, const char* category) {
    sim::ObjectTruth o;
    o.id = id;
    o.category = category;
    return o;
  };
  t.objects = {object(1, "pen"), object(2, "notebook"), object(3, "key"), object(4, "can")};
  t.relations = {{2, 1, sim::Relation::kAbove}, {1, 2, sim::Relation::kBelow}};
  return t;
}

// Steps where every object shows `visible` of itself and the detections match as given.
std::vector<StepEvidence> Steps(int n, double visible,
                                const std::vector<StepEvidence::Match>& matches = {}) {
  std::vector<StepEvidence> steps(static_cast<size_t>(n));
  for (StepEvidence& s : steps) {
    for (int id = 1; id <= 4; ++id) s.visible[id] = visible;
    s.matches = matches;
  }
  return steps;
}

graph::SceneGraph Graph(const std::vector<std::pair<int, std::string>>& nodes) {
  graph::SceneGraph g;
  g.episode_id = "e";
  for (const auto& [id, category] : nodes) {
    graph::Node n;
    n.id = id;
    n.category = category;
    g.nodes.push_back(n);
  }
  return g;
}

AnsweredEpisode Episode(QuestionType type, const std::string& a, const std::string& b,
                        const std::string& truth, const std::string& answer,
                        const std::vector<int>& evidence = {}) {
  AnsweredEpisode e;
  e.program = Program{type, a, b};
  e.truth_answer = truth;
  e.answer = answer;
  e.evidence = evidence;
  return e;
}

TEST(AnswerErrorsTest, RightAnswersHaveNoCauseAndFailuresAreErrors) {
  const auto right = Episode(QuestionType::kExist, "pen", "", "yes", "yes", {5});
  EXPECT_EQ(ClassifyAnswerError(right, Scene(), Steps(2, 0.9, {{5, 1}}), Graph({{5, "pen"}})),
            AnswerError::kNone);
  auto failed = Episode(QuestionType::kExist, "pen", "", "yes", "");
  failed.error = "unknown object";
  EXPECT_EQ(ClassifyAnswerError(failed, Scene(), Steps(1, 0.9), Graph({})), AnswerError::kError);
  EXPECT_EQ(AnswerErrorName(AnswerError::kNone), "");
  EXPECT_EQ(AnswerErrorName(AnswerError::kNotUncovered), "not_uncovered");
}

TEST(AnswerErrorsTest, AMissedObjectIsChargedToTheStageThatLostIt) {
  const auto e = Episode(QuestionType::kExist, "pen", "", "yes", "no");
  // Never more than 0.3 visible, never detected: the planner did not uncover it.
  EXPECT_EQ(ClassifyAnswerError(e, Scene(), Steps(3, 0.3), Graph({})), AnswerError::kNotUncovered);
  // Seen at one step, never matched: the detector missed it.
  std::vector<StepEvidence> steps = Steps(3, 0.3);
  steps[2].visible[1] = 0.8;
  EXPECT_EQ(ClassifyAnswerError(e, Scene(), steps, Graph({})), AnswerError::kNotDetected);
  // Matched, but its node ended as scissors.
  steps[2].matches = {{6, 1}};
  EXPECT_EQ(ClassifyAnswerError(e, Scene(), steps, Graph({{6, "scissors"}})),
            AnswerError::kMisnamed);
  // Matched and named: something else lost it.
  EXPECT_EQ(ClassifyAnswerError(e, Scene(), steps, Graph({{6, "pen"}})), AnswerError::kOther);
}

TEST(AnswerErrorsTest, AnAnswerTooHighIsSpuriousOrDuplicate) {
  // "Is there a cup?" answered yes from node 7, which matched the can.
  const auto cup = Episode(QuestionType::kExist, "cup", "", "no", "yes", {7});
  EXPECT_EQ(ClassifyAnswerError(cup, Scene(), Steps(2, 0.9, {{7, 4}}), Graph({{7, "cup"}})),
            AnswerError::kSpurious);
  // Two pen nodes, both matched the one pen: a split.
  const auto count = Episode(QuestionType::kCount, "pen", "", "1", "2", {5, 6});
  EXPECT_EQ(ClassifyAnswerError(count, Scene(), Steps(2, 0.9, {{5, 1}, {6, 1}}),
                                Graph({{5, "pen"}, {6, "pen"}})),
            AnswerError::kDuplicate);
  // One of them matched nothing at all.
  EXPECT_EQ(ClassifyAnswerError(count, Scene(), Steps(2, 0.9, {{5, 1}, {6, 0}}),
                                Graph({{5, "pen"}, {6, "pen"}})),
            AnswerError::kSpurious);
}

TEST(AnswerErrorsTest, ACountTooLowIsChargedToTheLeastFarInstance) {
  // Two keys: object 3 and a hidden one, 5.
  sim::FrameTruth scene = Scene();
  sim::ObjectTruth key;
  key.id = 5;
  key.category = "key";
  scene.objects.push_back(key);
  std::vector<StepEvidence> steps = Steps(2, 0.9, {{8, 3}});
  for (StepEvidence& s : steps) s.visible[5] = 0.05;
  const auto e = Episode(QuestionType::kCount, "key", "", "2", "1", {8});
  EXPECT_EQ(ClassifyAnswerError(e, scene, steps, Graph({{8, "key"}})), AnswerError::kNotUncovered);
}

TEST(AnswerErrorsTest, SpatialWithEverythingNamedIsARelationError) {
  // "Is there a pen under the notebook?" yes, answered no, both detected and named.
  const auto no = Episode(QuestionType::kSpatialYesNo, "pen", "notebook", "yes", "no", {9});
  const std::vector<StepEvidence> steps = Steps(2, 0.9, {{8, 1}, {9, 2}});
  const graph::SceneGraph g = Graph({{8, "pen"}, {9, "notebook"}});
  EXPECT_EQ(ClassifyAnswerError(no, Scene(), steps, g), AnswerError::kRelation);
  // The pen never showed: the lower object was not uncovered.
  std::vector<StepEvidence> hidden = Steps(2, 0.9, {{9, 2}});
  for (StepEvidence& s : hidden) s.visible[1] = 0.0;
  EXPECT_EQ(ClassifyAnswerError(no, Scene(), hidden, g), AnswerError::kNotUncovered);
  // "What is under the key?" nothing, answered "can": every node real, so the relation.
  const auto what = Episode(QuestionType::kSpatialWhat, "key", "", "nothing", "can", {10, 11});
  EXPECT_EQ(ClassifyAnswerError(what, Scene(), Steps(1, 0.9, {{10, 3}, {11, 4}}),
                                Graph({{10, "key"}, {11, "can"}})),
            AnswerError::kRelation);
  // ... and when the can node matched nothing, it is spurious.
  EXPECT_EQ(ClassifyAnswerError(what, Scene(), Steps(1, 0.9, {{10, 3}, {11, 0}}),
                                Graph({{10, "key"}, {11, "can"}})),
            AnswerError::kSpurious);
}

TEST(AnswerErrorsTest, AWrongCategoryFromANodeThatIsNotThereIsSpurious) {
  // "What is under the notebook?" pen, answered "cup" from node 12, which matched the can.
  const auto what = Episode(QuestionType::kSpatialWhat, "notebook", "", "pen", "cup", {9, 12});
  const graph::SceneGraph g = Graph({{8, "pen"}, {9, "notebook"}, {12, "cup"}});
  EXPECT_EQ(ClassifyAnswerError(what, Scene(), Steps(1, 0.9, {{8, 1}, {9, 2}, {12, 4}}), g),
            AnswerError::kSpurious);
  // Node 12 was a real cup (another scene's object 5): then the relation is to blame.
  sim::FrameTruth scene = Scene();
  sim::ObjectTruth cup;
  cup.id = 5;
  cup.category = "cup";
  scene.objects.push_back(cup);
  EXPECT_EQ(ClassifyAnswerError(what, scene, Steps(1, 0.9, {{8, 1}, {9, 2}, {12, 5}}), g),
            AnswerError::kRelation);
}

}  // namespace
}  // namespace mqa::eval
