#include "components/cli/snapshot_command.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

namespace mqa::cli {
namespace {

std::string TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("mqa_snapshot_test_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(dir);
  return dir.string();
}

TEST(SnapshotCommandTest, WritesTheFiles) {
  const std::string dir = TempDir("easy");
  ASSERT_EQ(RunSnapshotCommand({"--seed", "3", "--difficulty", "easy", "--out", dir}), 0);
  for (const char* file : {"rgb.png", "depth.png", "depth_mm.png", "instances.png"}) {
    EXPECT_GT(std::filesystem::file_size(dir + "/" + file), 1000u) << file;
  }
  std::ifstream in(dir + "/ground_truth.json");
  const nlohmann::json json = nlohmann::json::parse(in);
  EXPECT_EQ(json["seed"], 3);
  EXPECT_EQ(json["difficulty"], "easy");
  EXPECT_GE(json["objects"].size(), 8u);
  EXPECT_LE(json["objects"].size(), 14u);
  EXPECT_EQ(json["camera_info"]["K"][0], 373.33);
  int visible = 0;
  for (const auto& o : json["objects"]) visible += o["visible_pixels"].get<int>() > 0;
  EXPECT_GE(visible, 6);
  // The scene is the World's, settled by physics, and scene.json holds the same objects.
  EXPECT_EQ(json["scene_source"], "world");
  EXPECT_TRUE(json["settled"].get<bool>());
  std::ifstream scene_in(dir + "/scene.json");
  const nlohmann::json scene = nlohmann::json::parse(scene_in);
  EXPECT_EQ(scene["format"], "mqa.scene/1");
  ASSERT_EQ(scene["objects"].size(), json["objects"].size());
  for (size_t k = 0; k < json["objects"].size(); ++k) {
    EXPECT_EQ(scene["objects"][k]["id"], json["objects"][k]["id"]);
    EXPECT_EQ(scene["objects"][k]["category"], json["objects"][k]["category"]);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(scene["objects"][k]["X_WO"]["p"][i].get<double>(),
                  json["objects"][k]["X_WO"]["p"][i].get<double>(), 1e-9);
    }
    // Settled objects lie inside the bin.
    EXPECT_LE(std::abs(json["objects"][k]["X_WO"]["p"][0].get<double>()), 0.25);
    EXPECT_LE(std::abs(json["objects"][k]["X_WO"]["p"][1].get<double>()), 0.25);
  }
  std::filesystem::remove_all(dir);
}

TEST(SnapshotCommandTest, SameSeedSameGroundTruth) {
  const std::string a = TempDir("a"), b = TempDir("b");
  ASSERT_EQ(RunSnapshotCommand({"--seed", "11", "--difficulty", "hard", "--out", a}), 0);
  ASSERT_EQ(RunSnapshotCommand({"--seed", "11", "--difficulty", "hard", "--out", b}), 0);
  std::ifstream ia(a + "/ground_truth.json"), ib(b + "/ground_truth.json");
  const nlohmann::json ja = nlohmann::json::parse(ia), jb = nlohmann::json::parse(ib);
  EXPECT_EQ(ja, jb);
  EXPECT_GE(ja["objects"].size(), 20u);
  // Hard scenes stack: some relations exist and something is occluded.
  EXPECT_FALSE(ja["relations"].empty());
  int occluded = 0;
  for (const auto& o : ja["objects"]) occluded += o["visible_fraction"].get<double>() < 0.9;
  EXPECT_GE(occluded, 3);
  std::filesystem::remove_all(a);
  std::filesystem::remove_all(b);
}

TEST(SnapshotCommandTest, BadArgumentsAreNamed) {
  testing::internal::CaptureStderr();
  EXPECT_EQ(RunSnapshotCommand({"--seed", "1", "--difficulty", "medium", "--out", "/tmp/x"}), 2);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("--difficulty: medium not in {easy,hard}"),
            std::string::npos);
  testing::internal::CaptureStderr();
  EXPECT_EQ(RunSnapshotCommand({"--seed", "x1", "--difficulty", "easy", "--out", "/tmp/x"}), 2);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("--seed: Value x1 not in range"),
            std::string::npos);
  testing::internal::CaptureStderr();
  EXPECT_EQ(RunSnapshotCommand({"--sed", "1"}), 2);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("not expected: --sed"), std::string::npos);
  testing::internal::CaptureStderr();
  EXPECT_EQ(RunSnapshotCommand({"--seed"}), 2);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("--seed: 1 required"), std::string::npos);
  testing::internal::CaptureStderr();
  EXPECT_EQ(RunSnapshotCommand({"--seed", "1"}), 2);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("required"), std::string::npos);
}

}  // namespace
}  // namespace mqa::cli
