#include "components/cli/push_command.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

namespace mqa::cli {
namespace {

std::string TempDir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "/mqa_push_command_" + name;
  std::filesystem::remove_all(d);
  return d;
}

TEST(PushCommandTest, WritesPicturesAndSummary) {
  const std::string out = TempDir("ok");
  const int rc = RunPushCommand({"--seed", "3", "--difficulty", "easy", "--x", "14", "--y", "14",
                                 "--dir", "0", "--out", out});
  // Seed 3, cell (14, 14), direction 0 is a known reachable push through the pile.
  ASSERT_EQ(rc, 0);
  EXPECT_GT(std::filesystem::file_size(out + "/before.png"), 1000u);
  EXPECT_GT(std::filesystem::file_size(out + "/after.png"), 1000u);
  nlohmann::json j;
  std::ifstream(out + "/push.json") >> j;
  EXPECT_EQ(j["seed"], 3);
  EXPECT_EQ(j["accepted"], rc == 0);
  EXPECT_EQ(j["accepted"], true);
  EXPECT_EQ(j["reason"], "");
  EXPECT_FALSE(j["moved_ids"].empty()) << j.dump();
  EXPECT_NEAR(j["push_length_m"].get<double>(), 0.15, 1e-3);
}

TEST(PushCommandTest, RejectionAndUsageErrors) {
  const std::string out = TempDir("rejected");
  // Cell (0, 0) is on the grid but outside the bin: the planner's rejection, exit 1.
  EXPECT_EQ(RunPushCommand({"--seed", "1", "--x", "0", "--y", "0", "--dir", "0", "--out", out}), 1);
  nlohmann::json j;
  std::ifstream(out + "/push.json") >> j;
  EXPECT_EQ(j["reject_code"], 2);  // REJECT_OUT_OF_BIN
  EXPECT_EQ(RunPushCommand({"--seed", "1", "--x", "3", "--out", out}), 2);
  EXPECT_EQ(RunPushCommand({"--bogus"}), 2);
  // Off the 28 x 28 grid, off the 8 directions, too large for an int: usage errors (exit 2),
  // never wrapped into another cell.
  EXPECT_EQ(RunPushCommand({"--x", "28", "--y", "1", "--dir", "0", "--out", out}), 2);
  EXPECT_EQ(RunPushCommand({"--x", "4294967306", "--y", "14", "--dir", "2", "--out", out}), 2);
  EXPECT_EQ(RunPushCommand({"--x", "1", "--y", "1", "--dir", "8", "--out", out}), 2);
  EXPECT_EQ(RunPushCommand({"--x", "1", "--y", "1", "--dir", "0", "--out", out, "extra"}), 2);
  EXPECT_EQ(RunPushCommand({"--stop", "--x", "1", "--out", out}), 2);
  EXPECT_EQ(RunPushCommand({"--help"}), 0);
  EXPECT_EQ(RunPushCommand(
                {"--difficulty", "medium", "--x", "1", "--y", "1", "--dir", "0", "--out", out}),
            2);
}

}  // namespace
}  // namespace mqa::cli
