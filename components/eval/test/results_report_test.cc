#include "components/eval/results_report.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace mqa::eval
