#include "components/eval/qa_eval.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "components/planner/learned/planner_trainer.h"
#include "simulation/dataset/test/write_split.h"

namespace mqa::eval {
namespace {
using ::testing::HasSubstr;

// A toy-test split (the 2.5-D stand-in of the dataset tests), written once per process.
const std::string& ToySplit() {
  static const std::string dir = [] {
    const std::string d = ::testing::TempDir() + "/qa_eval_test/toy";
    std::filesystem::remove_all(d);
    dataset::testing::WriteSplit(d, dataset::Split::kTest, dataset::Difficulty::kEasy, 4, 2, 5);
    return d;
  }();
  return dir;
}

// A tiny model of `encoder` trained on the toy split in a second or two.
std::string TinyPlanner(const std::string& encoder) {
  planner::learned::TrainPlannerOptions t;
  t.data_dirs = {ToySplit()};
  t.encoder = encoder;
  t.seed = 1;
  t.epochs = 2;
  t.resume = false;
  t.out = ::testing::TempDir() + "/qa_eval_test/tiny_" + encoder + ".pt";
  planner::learned::TrainPlanner(t);
  return t.out;
}

// Over DDS the launched components apply their own configuration: the report names none of
// this command's in-process settings, which did not apply.
TEST(QaEvalTest, AReportOverDdsNamesNoInProcessSetting) {
  QaEvalOptions o;
  o.planner = "graph";
  QaEvalReport a = RunQaEval(ToySplit(), o);
  ASSERT_THAT(ToJson(a), HasSubstr("\"relations\""));
  a.over_dds = "deploy/launch/local.yaml";
  const std::string json = ToJson(a);
  EXPECT_THAT(json, HasSubstr("\"over_dds\": \"deploy/launch/local.yaml\""));
  for (const char* key : {"\"perception\"", "\"planner\"", "\"relations\"", "\"alignment\"",
                          "\"learned_stop\"", "\"learned_push\"", "\"drop_refuted\""}) {
    EXPECT_THAT(json, ::testing::Not(HasSubstr(key))) << key;
  }
  EXPECT_THAT(ToMarkdown(a), ::testing::Not(HasSubstr("relations")));
}

TEST(QaEvalTest, SameSplitSameOptionsSameJson) {
  QaEvalOptions o;
  o.planner = "graph";
  const QaEvalReport a = RunQaEval(ToySplit(), o);
  ASSERT_EQ(a.episodes.size(), 8u);
  EXPECT_EQ(ToJson(a), ToJson(RunQaEval(ToySplit(), o)));
  // Every episode got an answer or names why not; the scores count every episode.
  for (const EpisodeResult& e : a.episodes) EXPECT_TRUE(!e.answer.empty() || !e.error.empty());
  EXPECT_EQ(a.by_type.at("ALL").episodes, 8);
}

// Every wrong answer gets one cause, and only wrong answers do; the JSON counts them per type.
// Here the relation rule never stacks two objects (the paper's rule with thresholds no pair
// meets), and the ground-truth backend detects and names every visible object: so the wrong
// answers are SPATIAL ones, and each is charged to the relation.
TEST(QaEvalTest, EveryWrongAnswerHasACauseAndHereItIsTheRelation) {
  QaEvalOptions o;
  o.planner = "none";
  o.max_steps = 0;
  o.graph.relations.mode = graph::RelationMode::kPaper;
  o.graph.relations.stacked_iou = 2;
  o.graph.relations.stacked_l = 0;
  const QaEvalReport r = RunQaEval(ToySplit(), o);
  int wrong = 0;
  for (const EpisodeResult& e : r.episodes) {
    EXPECT_EQ(e.error_cause.empty(), e.correct) << e.id;
    if (e.correct) continue;
    ++wrong;
    EXPECT_THAT(e.type, HasSubstr("SPATIAL")) << e.id;
    EXPECT_EQ(e.error_cause, "relation") << e.id << " " << e.text;
  }
  ASSERT_GT(wrong, 0) << "without stacks some SPATIAL answer of the toy split should be wrong";
  const nlohmann::json j = nlohmann::json::parse(ToJson(r));
  int counted = 0;
  for (const auto& [cause, n] : j.at("error_causes").at("ALL").items()) counted += n.get<int>();
  EXPECT_EQ(counted, wrong);
  EXPECT_EQ(j.at("error_causes").at("ALL").at("relation").get<int>(), wrong);
  EXPECT_THAT(ToMarkdown(r), HasSubstr("Wrong answers by cause"));
  // Over DDS there is no truth to judge by: no cause is written.
  QaEvalReport dds = r;
  dds.over_dds = "deploy/launch/local.yaml";
  EXPECT_THAT(ToJson(dds), ::testing::Not(HasSubstr("error_cause")));
  EXPECT_THAT(ToMarkdown(dds), ::testing::Not(HasSubstr("Wrong answers by cause")));
}

// The trace: per episode, its steps (each push, the detections with their nodes, the truth's
// objects) and the final graph as JSON, and the graph over each frame as a picture; the answers
// are those without it.
TEST(QaEvalTest, TheTraceHasEveryStepOfEveryEpisode) {
  QaEvalOptions o;
  o.planner = "graph";
  o.limit = 3;
  const QaEvalReport plain = RunQaEval(ToySplit(), o);
  o.trace_dir = ::testing::TempDir() + "/qa_eval_test/trace";
  std::filesystem::remove_all(o.trace_dir);
  const QaEvalReport traced = RunQaEval(ToySplit(), o);
  EXPECT_EQ(ToJson(plain), ToJson(traced));
  for (const EpisodeResult& e : traced.episodes) {
    std::ifstream in(o.trace_dir + "/" + e.id + ".json");
    ASSERT_TRUE(in) << e.id;
    const nlohmann::json t = nlohmann::json::parse(in);
    EXPECT_EQ(t.at("answer").get<std::string>(), e.answer);
    const nlohmann::json& steps = t.at("steps");
    ASSERT_EQ(steps.size(), static_cast<size_t>(e.pushes + 1)) << e.id;
    for (size_t k = 0; k < steps.size(); ++k) {
      EXPECT_EQ(steps[k].at("step").get<int>(), static_cast<int>(k));
      EXPECT_EQ(steps[k].contains("push"), k > 0);
      for (const nlohmann::json& d : steps[k].at("detections"))
        EXPECT_GE(d.at("node").get<int>(), 1);
      EXPECT_TRUE(std::filesystem::is_regular_file(o.trace_dir + "/" + e.id + "_step" +
                                                   std::to_string(k) + ".png"));
    }
    EXPECT_FALSE(steps[0].at("truth_visible").empty());
    EXPECT_EQ(t.at("graph").at("nodes").size(), steps.back().at("nodes").get<size_t>());
  }
}

// The closed-loop figure of a planner: answerable by the strict rule at the end. With no
// push it is what frame 0 shows, the dataset's own frames[0] flag (the eval's world draws the
// generator's scenes); the oracle replays the dataset oracle's pushes, so it ends with the
// dataset's own last flag and pushes as often; the median of the pushes is a median.
TEST(QaEvalTest, AnswerableAtTheEndIsThePlannersClosedLoopFigure) {
  QaEvalOptions o;
  o.planner = "none";
  const QaEvalReport none = RunQaEval(ToySplit(), o);
  int answerable = 0;
  for (const EpisodeResult& e : none.episodes) {
    ASSERT_TRUE(e.answerable.has_value()) << e.id;
    EXPECT_EQ(*e.answerable, !e.needs_manipulation) << e.id;
    answerable += *e.answerable;
    EXPECT_EQ(e.pushes, 0);
  }
  EXPECT_DOUBLE_EQ(none.by_type.at("ALL").answerable_rate, answerable / 8.0);
  EXPECT_LT(answerable, 8);  // the split has a question frame 0 cannot answer
  EXPECT_EQ(none.by_type.at("ALL").median_pushes, 0);
  o.planner = "oracle";
  const QaEvalReport oracle = RunQaEval(ToySplit(), o);
  EXPECT_GE(oracle.by_type.at("ALL").answerable_rate, none.by_type.at("ALL").answerable_rate);
  int oracle_pushes = 0;
  for (const EpisodeResult& e : oracle.episodes) {
    const auto ep = dataset::ReadJsonFile(ToySplit() + "/episodes/" + e.id + "/episode.json");
    ASSERT_TRUE(e.answerable.has_value()) << e.id;
    EXPECT_EQ(*e.answerable, ep.at("frames").back().at("answerable").get<bool>()) << e.id;
    EXPECT_EQ(e.pushes, static_cast<int>(ep.at("actions").size()) - 1) << e.id;
    EXPECT_EQ(e.rejected, 0) << e.id;
    oracle_pushes += e.pushes;
  }
  EXPECT_GT(oracle_pushes, 0);
  std::vector<int> pushes;
  for (const EpisodeResult& e : oracle.episodes) pushes.push_back(e.pushes);
  std::sort(pushes.begin(), pushes.end());
  EXPECT_DOUBLE_EQ(oracle.by_type.at("ALL").median_pushes, 0.5 * (pushes[3] + pushes[4]));
  EXPECT_THAT(ToMarkdown(oracle), HasSubstr("| median pushes | answerable at the end |"));
}

TEST(QaEvalTest, TheLearnedPlannerRunsClosedLoopFromItsModelFile) {
  QaEvalOptions o;
  o.planner = "gru";
  o.planner_model = TinyPlanner("gru");
  const QaEvalReport a = RunQaEval(ToySplit(), o);
  ASSERT_EQ(a.episodes.size(), 8u);
  for (const EpisodeResult& e : a.episodes) EXPECT_LE(e.pushes, o.max_steps);
  EXPECT_EQ(ToJson(a), ToJson(RunQaEval(ToySplit(), o)));  // deterministic
  EXPECT_THAT(ToJson(a), HasSubstr("\"planner\": \"gru\""));
  // max steps 0 answers from the first frame: no push at all.
  o.max_steps = 0;
  for (const EpisodeResult& e : RunQaEval(ToySplit(), o).episodes) EXPECT_EQ(e.pushes, 0);
}

TEST(QaEvalTest, UnderTheGraphStopRuleTheLearnerStopsWhereTheGraphPlannerDoes) {
  // The evidence rule decides the stop, on the estimated graph: at frame 0 both planners see the
  // same graph, so they stop at once on exactly the same episodes; elsewhere the learner pushes.
  QaEvalOptions graph;
  graph.planner = "graph";
  QaEvalOptions o;
  o.planner = "gru";
  o.planner_model = TinyPlanner("gru");
  o.learned_stop = planner::learned::StopRule::kGraph;
  const QaEvalReport g = RunQaEval(ToySplit(), graph);
  const QaEvalReport a = RunQaEval(ToySplit(), o);
  ASSERT_EQ(a.episodes.size(), g.episodes.size());
  int pushed = 0;
  for (size_t i = 0; i < a.episodes.size(); ++i) {
    EXPECT_EQ(a.episodes[i].pushes == 0, g.episodes[i].pushes == 0) << a.episodes[i].id;
    EXPECT_LE(a.episodes[i].pushes, o.max_steps);
    pushed += a.episodes[i].pushes > 0;
  }
  EXPECT_GT(pushed, 0);
  EXPECT_THAT(ToMarkdown(a), HasSubstr("stopped by the graph's evidence rule"));
  EXPECT_THAT(ToJson(a), HasSubstr("\"learned_stop\": \"graph\""));
}

TEST(QaEvalTest, BadOptionsGiveClearErrors) {
  QaEvalOptions o;
  o.planner = "telepathy";
  try {
    RunQaEval(ToySplit(), o);
    FAIL() << "unknown planner accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("'telepathy'"));
    EXPECT_THAT(e.what(), HasSubstr("gru"));
  }
  // A model of another encoder than the one asked for.
  o.planner = "gru";
  o.planner_model = TinyPlanner("lstm");
  try {
    RunQaEval(ToySplit(), o);
    FAIL() << "an lstm model ran as gru";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("lstm"));
  }
  o.planner_model = "/nonexistent/planner.pt";
  EXPECT_THROW(RunQaEval(ToySplit(), o), std::runtime_error);
  o.planner = "graph";
  o.max_steps = -1;
  EXPECT_THROW(RunQaEval(ToySplit(), o), std::invalid_argument);
}

}  // namespace
}  // namespace mqa::eval
