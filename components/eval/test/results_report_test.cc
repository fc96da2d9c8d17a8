#include "components/eval/results_report.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "simulation/dataset/test/write_split.h"

namespace mqa::eval {
namespace {

EpisodeResult Result(const std::string& type, const std::string& truth, const std::string& answer) {
  EpisodeResult r;
  r.type = type;
  r.truth = truth;
  r.answer = answer;
  r.correct = truth == answer;
  return r;
}

TEST(ResultsReportTest, BlindTypeMajorityPerTypeAndUnions) {
  const std::vector<EpisodeResult> rs = {Result("EXIST", "yes", "no"),
                                         Result("EXIST", "yes", "yes"),
                                         Result("EXIST", "no", "no"),
                                         Result("COUNT", "2", "2"),
                                         Result("SPATIAL_YESNO", "no", "yes"),
                                         Result("SPATIAL_WHAT", "pen", "pen"),
                                         Result("SPATIAL_WHAT", "nothing", "x"),
                                         Result("SPATIAL_WHAT", "nothing", "nothing")};
  const auto blind = BlindTypeMajority(rs);
  EXPECT_DOUBLE_EQ(blind.at("EXIST"), 2.0 / 3);
  EXPECT_DOUBLE_EQ(blind.at("COUNT"), 1.0);
  EXPECT_DOUBLE_EQ(blind.at("SPATIAL_YESNO"), 1.0);
  EXPECT_DOUBLE_EQ(blind.at("SPATIAL_WHAT"), 2.0 / 3);
  EXPECT_DOUBLE_EQ(blind.at("SPATIAL"), 3.0 / 4);
  EXPECT_DOUBLE_EQ(blind.at("ALL"), 6.0 / 8);
}

TEST(ResultsReportTest, ScoresFollowTheDocumentedDefinitions) {
  // EXIST: positive class yes. 1 true positive, 1 predicted yes, 2 actual yes.
  const std::vector<EpisodeResult> rs = {
      Result("EXIST", "yes", "no"), Result("EXIST", "yes", "yes"), Result("EXIST", "no", "no"),
      // COUNT: classes 1 and 2 in the truth; class 1: p 1/2 r 1/1, class 2: p 0/0 r 0/1.
      Result("COUNT", "1", "1"), Result("COUNT", "2", "1")};
  const auto s = ScoreByType(rs);
  EXPECT_DOUBLE_EQ(s.at("EXIST").accuracy, 2.0 / 3);
  EXPECT_DOUBLE_EQ(s.at("EXIST").precision, 1.0);
  EXPECT_DOUBLE_EQ(s.at("EXIST").recall, 0.5);
  EXPECT_DOUBLE_EQ(s.at("COUNT").accuracy, 0.5);
  EXPECT_DOUBLE_EQ(s.at("COUNT").precision, (0.5 + 0.0) / 2);
  EXPECT_DOUBLE_EQ(s.at("COUNT").recall, (1.0 + 0.0) / 2);
  EXPECT_EQ(s.at("ALL").episodes, 5);
  EXPECT_DOUBLE_EQ(s.at("ALL").accuracy, 3.0 / 5);
}

TEST(ResultsReportTest, RefusesMissingInputs) {
  ResultsOptions o;
  EXPECT_THROW(RunAllEvaluations(o), std::invalid_argument);  // no --out
  o.out_dir = ::testing::TempDir() + "/mqa_results_test";
  EXPECT_THROW(RunAllEvaluations(o), std::invalid_argument);  // no split
  o.easy_dir = "/nonexistent/dataset";
  EXPECT_ANY_THROW(RunAllEvaluations(o));
}

// The whole document from a toy split (ground truth only): every table, and the causes of the
// wrong answers per ablation row, which add up to the row's wrong answers.
TEST(ResultsReportTest, WritesEveryTableAndTheCausesOfTheWrongAnswers) {
  const std::string root = ::testing::TempDir() + "/mqa_results_toy";
  std::filesystem::remove_all(root);
  dataset::testing::WriteSplit(root + "/easy", dataset::Split::kTest, dataset::Difficulty::kEasy, 4,
                               2, 5);
  ResultsOptions o;
  o.easy_dir = root + "/easy";
  o.out_dir = root + "/results";
  o.learned = false;
  o.progress = false;
  const std::string md = RunAllEvaluations(o);
  for (const char* title :
       {"## Table I, easy", "## Table II", "## Ablation", "### Why the wrong answers are wrong"}) {
    EXPECT_NE(md.find(title), std::string::npos) << title;
  }
  std::ifstream in(o.out_dir + "/results.json");
  ASSERT_TRUE(in);
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const auto& [row, figures] : j.at("easy").at("ablation").items()) {
    ASSERT_TRUE(figures.contains("error_causes")) << row;
    int wrong = 0;
    for (const auto& [cause, n] : figures.at("error_causes").items()) wrong += n.get<int>();
    // accuracy = right / episodes (8 episodes in the toy split).
    EXPECT_NEAR(figures.at("accuracy").get<double>(), (8 - wrong) / 8.0, 1e-9) << row;
  }
}

}  // namespace
}  // namespace mqa::eval
