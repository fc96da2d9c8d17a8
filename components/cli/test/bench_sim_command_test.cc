#include "components/cli/bench_sim_command.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

namespace mqa::cli {
namespace {

// Issue 8: --quick used to set the default (8 seeds). Only counts are asserted, never times.
TEST(BenchSimCommandTest, QuickRunsTwoSeedsAndFewerRenderFrames) {
  ::testing::internal::CaptureStdout();
  const int rc = RunBenchSimCommand({"--quick", "--json"});
  const std::string out = ::testing::internal::GetCapturedStdout();
  ASSERT_EQ(rc, 0) << out;
  const nlohmann::json j = nlohmann::json::parse(out);
  EXPECT_EQ(j["seeds"], 2);
  EXPECT_EQ(j["quick"], true);
  EXPECT_EQ(j["render_frames"], 10);
  EXPECT_EQ(j["settle_easy"]["runs"], 2);
  EXPECT_EQ(j["settle_hard"]["runs"], 2);
  EXPECT_EQ(j["resettle_hard_displaced"]["runs"], 2);
  EXPECT_EQ(j["render"]["scenes"], 2);
}

TEST(BenchSimCommandTest, BadArgumentsAreUsageErrors) {
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(RunBenchSimCommand({"--seeds", "0"}), 2);
  EXPECT_EQ(RunBenchSimCommand({"--seeds", "two"}), 2);
  EXPECT_EQ(RunBenchSimCommand({"--seeds", "3x"}), 2);
  EXPECT_EQ(RunBenchSimCommand({"--seeds"}), 2);
  EXPECT_EQ(RunBenchSimCommand({"--bogus"}), 2);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("--seeds: Value 0 not in range"), std::string::npos) << err;
  EXPECT_NE(err.find("--bogus"), std::string::npos) << err;
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(RunBenchSimCommand({"--help"}), 0);
  const std::string help = ::testing::internal::GetCapturedStdout();
  EXPECT_NE(help.find("--quick"), std::string::npos) << help;
}

}  // namespace
}  // namespace mqa::cli
