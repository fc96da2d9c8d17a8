#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "components/cli/dataset_command.h"
#include "simulation/dataset/dataset_format.h"
#include "simulation/dataset/test/sim_truth_expectations.h"
#include "simulation/ground_truth/ground_truth_calculator.h"
#include "simulation/questions/question.h"
#include "simulation/render/renderer.h"
#include "simulation/world/world.h"

namespace mqa::dataset {
namespace {
namespace fs = std::filesystem;

using namespace mqa::dataset::testing;  // NOLINT(build/namespaces): shared test helpers

// The sim backend end to end through `mqa dataset generate`. Its own binary: the generator
// forks its workers, and a process that already holds an OSMesa (llvmpipe) context must not
// fork (the child's renderer would wait on the parent's pipe threads), so nothing here
// renders before the generation.
std::map<std::string, std::string> Files(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), dir).string();
    if (rel.rfind("log/", 0) == 0) continue;
    std::ifstream in(e.path(), std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    files[rel] = ss.str();
  }
  return files;
}

std::vector<std::string> Args(const std::string& out, int workers) {
  // No --backend: "sim" is the default.
  return {"generate",
          "--split",
          "val",
          "--difficulty",
          "easy",
          "--scenes",
          "2",
          "--questions-per-scene",
          "1",
          "--seed",
          "3",
          "--workers",
          std::to_string(workers),
          "--out",
          out,
          "--no-progress"};
}

TEST(SimDatasetTest, TinyEasySetIsWholeMatchesTheWorldAndIsTheSameForOneAndTwoWorkers) {
  const std::string root = ::testing::TempDir() + "/sim_dataset_test";
  fs::remove_all(root);
  const std::string a = root + "/w1", b = root + "/w2";
  ASSERT_EQ(cli::RunDatasetCommand(Args(a, 1)), 0);
  ASSERT_EQ(cli::RunDatasetCommand(Args(b, 2)), 0);
  const auto fa = Files(a), fb = Files(b);
  ASSERT_EQ(fa.size(), fb.size());
  for (const auto& [path, bytes] : fa) {
    ASSERT_TRUE(fb.count(path)) << path;
    EXPECT_TRUE(fb.at(path) == bytes) << path;
  }
  const Manifest m = ReadManifest(a);
  EXPECT_TRUE(m.complete);
  EXPECT_EQ(m.config.backend, "sim");
  ASSERT_EQ(m.episodes.size(), 2u);
  for (const std::string& id : m.episodes) {
    const std::string dir = a + "/episodes/" + id;
    const auto e = ReadJsonFile(dir + "/episode.json");
    const auto q = QuestionFromJson(e.at("question"));
    const auto& frames = e.at("frames");
    ASSERT_EQ(frames.size(), e.at("actions").size()) << id;
    EXPECT_TRUE(e.at("actions").back().at("stop").get<bool>());
    const sim::FrameTruth t0 = FrameTruthFromJson(frames.at(0).at("truth"));
    EXPECT_EQ(questions::ComputeAnswer(q.program, t0), q.answer) << id;
    // Frame 0 is the World's settled scene of the episode's seed.
    ExpectSameTruth(t0, ReferenceTruth(e.at("scene_seed").get<uint64_t>(), sim::Difficulty::kEasy),
                    1e-9);
    // Every frame's id image agrees with its ground truth.
    for (const auto& f : frames) {
      const cv::Mat ids =
          cv::imread(dir + "/" + f.at("ids").get<std::string>(), cv::IMREAD_UNCHANGED);
      ExpectFrameMatchesTruth(ids, FrameTruthFromJson(f.at("truth")));
      const cv::Mat rgb = cv::imread(dir + "/" + f.at("rgb").get<std::string>());
      EXPECT_EQ(rgb.rows, 224);
    }
  }
  fs::remove_all(root);
}

}  // namespace
}  // namespace mqa::dataset
