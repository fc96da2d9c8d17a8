#include "components/cli/bench_timeline.h"

#include <gtest/gtest.h>

namespace mqa::cli {
namespace {

TEST(BenchTimelineTest, EachGapGoesToTheStageThatEndsIt) {
  const int64_t s = 1'000'000'000;  // the question, at 1 s
  // Out of order on purpose: the callbacks of different topics arrive in any order.
  const auto gaps = AttributeGaps(
      s, {{s + 300'000'000, StageOfTopic("rt/mqa/joint_trajectory")},
          {s + 100'000'000, StageOfTopic("rt/mqa/exploration/request")},
          {s + 200'000'000, StageOfTopic("rt/mqa/push_action")},
          {s + 900'000'000, StageOfTopic("rt/mqa/action_result")},
          {s + 1'400'000'000, StageOfTopic("rt/mqa/observation")},
          {s + 1'450'000'000, StageOfTopic("rt/mqa/detections")},
          {s + 1'460'000'000, StageOfTopic("rt/mqa/scene_graph")},
          {s + 1'480'000'000, StageOfTopic("rt/mqa/exploration/status")},
          {s + 1'500'000'000, StageOfTopic("rt/mqa/answer")},
          {s - 5'000'000'000, StageOfTopic("rt/mqa/scene_graph")}});  // before the question
  EXPECT_NEAR(gaps.at("qa"), 0.1 + 0.02, 1e-9);
  EXPECT_NEAR(gaps.at("planner"), 0.1 + 0.02, 1e-9);
  EXPECT_NEAR(gaps.at("driver"), 0.1 + 0.6, 1e-9);  // the trajectory, then the result
  EXPECT_NEAR(gaps.at("sim (push, settle, render)"), 0.5, 1e-9);
  EXPECT_NEAR(gaps.at("perception"), 0.05, 1e-9);
  EXPECT_NEAR(gaps.at("graph store"), 0.01, 1e-9);
  double total = 0;
  for (const auto& [stage, seconds] : gaps) total += seconds;
  EXPECT_NEAR(total, 1.5, 1e-9);  // the stages add up to question -> answer
}

TEST(BenchTimelineTest, TopicsOffTheCriticalPathHaveNoStage) {
  EXPECT_EQ(StageOfTopic("rt/camera/color/image_raw"), "");
  EXPECT_EQ(StageOfTopic("rt/mqa/health"), "");
  EXPECT_EQ(StageOfTopic("rt/mqa/detections"), "perception");
  EXPECT_TRUE(AttributeGaps(0, {}).empty());
}

}  // namespace
}  // namespace mqa::cli
