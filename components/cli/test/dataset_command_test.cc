#include "components/cli/dataset_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "simulation/dataset/dataset_format.h"
#include "simulation/dataset/dataset_stats.h"

namespace mqa::dataset {
namespace {
namespace fs = std::filesystem;

std::string Tmp(const std::string& name) {
  const std::string d = ::testing::TempDir() + "/dataset_command_test/" + name;
  fs::remove_all(d);
  return d;
}

int RunCmd(std::vector<std::string> args) { return cli::RunDatasetCommand(args); }

std::vector<std::string> GenArgs(const std::string& out, int workers, int scenes = 6,
                                 const std::string& split = "train") {
  return {"generate",
          "--split",
          split,
          "--difficulty",
          "easy",
          "--scenes",
          std::to_string(scenes),
          "--questions-per-scene",
          "3",
          "--seed",
          "11",
          "--workers",
          std::to_string(workers),
          "--out",
          out,
          "--backend",
          "toy-test",
          "--no-progress"};
}

// path relative to dir -> bytes, log/ excluded.
std::map<std::string, std::string> Snapshot(const std::string& dir) {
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

TEST(DatasetCommandTest, ByteIdenticalWhateverTheWorkers) {
  const std::string a = Tmp("w1"), b = Tmp("w2");
  ASSERT_EQ(RunCmd(GenArgs(a, 1, 10)), 0);
  ASSERT_EQ(RunCmd(GenArgs(b, 2, 10)), 0);
  const auto sa = Snapshot(a), sb = Snapshot(b);
  EXPECT_GT(sa.size(), 100u);
  ASSERT_EQ(sa.size(), sb.size());
  for (const auto& [path, bytes] : sa) {
    ASSERT_TRUE(sb.count(path)) << path;
    EXPECT_TRUE(sb.at(path) == bytes) << path;
  }
  // Every episode is whole and its answer is the ground truth of frame 0.
  const Manifest m = ReadManifest(a);
  EXPECT_TRUE(m.complete);
  EXPECT_EQ(m.episodes.size(), 30u);
  for (const std::string& id : m.episodes) {
    const auto e = ReadJsonFile(a + "/episodes/" + id + "/episode.json");
    const auto q = QuestionFromJson(e.at("question"));
    const auto t0 = FrameTruthFromJson(e.at("frames").at(0).at("truth"));
    EXPECT_EQ(questions::ComputeAnswer(q.program, t0), q.answer) << id;
    EXPECT_EQ(e.at("frames").size(), e.at("actions").size());
    EXPECT_TRUE(e.at("actions").back().at("stop").get<bool>());
    EXPECT_LE(e.at("oracle").at("pushes").get<int>(), 5);
    for (const auto& f : e.at("frames")) {
      EXPECT_TRUE(fs::exists(a + "/episodes/" + id + "/" + f.at("ids").get<std::string>()));
    }
  }
  // Rerunning a finished dataset writes nothing and changes nothing.
  ASSERT_EQ(RunCmd(GenArgs(a, 2, 10)), 0);
  EXPECT_TRUE(Snapshot(a) == sa);
}

TEST(DatasetCommandTest, StatsShowAndBlindBaseline) {
  const std::string train = Tmp("stats_train"), test = Tmp("stats_test");
  ASSERT_EQ(RunCmd(GenArgs(train, 2, 8)), 0);
  ASSERT_EQ(RunCmd(GenArgs(test, 2, 4, "test")), 0);
  const auto s = ComputeStats(test, train);
  EXPECT_EQ(s.at("episodes").get<int>(), 12);
  EXPECT_TRUE(s.contains("blind_baseline"));
  EXPECT_TRUE(s.at("oracle_pushes").contains("all"));
  EXPECT_EQ(RunCmd({"stats", test, "--train", train, "--json"}), 0);
  const std::string png = Tmp("show") + ".png";
  EXPECT_EQ(RunCmd({"show", test, "s000000_q0", "--out", png}), 0);
  EXPECT_TRUE(fs::exists(png));
  // Without --out: under DIR/show/, never the working directory.
  const fs::path cwd = fs::current_path();
  const std::string elsewhere = Tmp("show_cwd");
  fs::create_directories(elsewhere);
  fs::current_path(elsewhere);
  EXPECT_EQ(RunCmd({"show", test, "s000000_q1"}), 0);
  fs::current_path(cwd);
  EXPECT_TRUE(fs::exists(test + "/show/s000000_q1.png"));
  EXPECT_TRUE(fs::is_empty(elsewhere));
  // Version 2 (and 3): the strict rule recomputed, the blind baselines of frame 0.
  EXPECT_EQ(s.at("format_version").get<int>(), dataset::kFormatVersion);
  EXPECT_TRUE(s.at("answerability").contains("all"));
  EXPECT_TRUE(s.at("blind_frame0").contains("all"));
  EXPECT_TRUE(s.contains("spatial_yesno_negative_kinds"));
  // Version 5: every episode in one evidence-depth bin, none deeper than the manifest's bound.
  int binned = 0;
  for (const auto& [layers, v] : s.at("answerable_by_evidence_layers_above").items()) {
    EXPECT_LE(std::stoi(layers), ReadManifest(test).config.max_layers_above);
    binned += v.at("n").get<int>();
  }
  EXPECT_EQ(binned, 12);
  // Train and test scenes never share a seed.
  const auto s0 = ReadJsonFile(train + "/scenes/s000000.json"),
             t0 = ReadJsonFile(test + "/scenes/s000000.json");
  EXPECT_NE(s0.at("scene_seed"), t0.at("scene_seed"));
}

TEST(DatasetCommandTest, EpisodesRecordVersionTwoFields) {
  const std::string out = Tmp("v2");
  auto args = GenArgs(out, 1, 8);
  args[4] = "hard";
  ASSERT_EQ(RunCmd(args), 0);
  int needing = 0, total = 0;
  for (const std::string& id : ReadManifest(out).episodes) {
    const auto e = ReadJsonFile(out + "/episodes/" + id + "/episode.json");
    EXPECT_EQ(e.at("version").get<int>(), dataset::kFormatVersion);
    const auto& frames = e.at("frames");
    ASSERT_FALSE(frames.empty());
    EXPECT_EQ(e.at("needs_manipulation").get<bool>(), !frames[0].at("answerable").get<bool>());
    EXPECT_EQ(e.at("oracle").at("answerable"), frames.back().at("answerable"));
    EXPECT_TRUE(e.at("oracle").contains("refused"));
    EXPECT_LE(e.at("question").at("evidence_layers_above").get<int>(),
              ReadManifest(out).config.max_layers_above);  // v5
    for (const auto& f : frames) {
      ASSERT_TRUE(f.contains("observed")) << id;
      EXPECT_TRUE(f.at("observed").contains("relations"));
      EXPECT_TRUE(f.at("observed").contains("undersides"));
      EXPECT_TRUE(f.at("observed").contains("tops"));
      EXPECT_TRUE(f.contains("answerable_v1"));
    }
    for (size_t k = 0; k + 1 < e.at("actions").size(); ++k) {
      EXPECT_TRUE(e.at("actions")[k].contains("unreachable"));
    }
    needing += e.at("needs_manipulation").get<bool>();
    ++total;
  }
  EXPECT_GT(total, 0);
  EXPECT_GT(needing, 0);  // toy hard scenes overlap: some questions need a push
}

TEST(DatasetCommandTest, AVersionOneDirectoryIsNotResumed) {
  const std::string out = Tmp("v1dir");
  ASSERT_EQ(RunCmd(GenArgs(out, 1, 2)), 0);
  auto m = ReadJsonFile(out + "/manifest.json");
  m["version"] = 1;
  WriteJsonFileAtomic(out + "/manifest.json", m);
  EXPECT_EQ(RunCmd(GenArgs(out, 1, 2)), 1);
}

TEST(DatasetCommandTest, BadInputGivesClearErrors) {
  const std::string out = Tmp("bad");
  auto args = GenArgs(out, 1);
  args[2] = "dev";
  EXPECT_EQ(RunCmd(args), 2);
  args = GenArgs(out, 1);
  args[6] = "-3";
  EXPECT_EQ(RunCmd(args), 2);
  args = GenArgs(out, 1);
  args[8] = "-1";
  EXPECT_EQ(RunCmd(args), 2);
  args = GenArgs(out, 1);
  args[12] = "0";
  EXPECT_EQ(RunCmd(args), 2);
  args = GenArgs(out, 1);
  args[6] = "many";
  EXPECT_EQ(RunCmd(args), 2);
  EXPECT_EQ(RunCmd({"generate", "--split", "train"}), 2);
  EXPECT_EQ(RunCmd({"frobnicate"}), 2);
  if (geteuid() != 0) {
    const std::string ro = Tmp("readonly");
    fs::create_directories(ro);
    fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
    EXPECT_EQ(RunCmd(GenArgs(ro + "/ds", 1)), 1);
  }
  EXPECT_EQ(RunCmd(GenArgs("/proc/mqa_cannot_write_here", 1)), 1);
  // A corrupt manifest: generate refuses to resume and stats says so.
  ASSERT_EQ(RunCmd(GenArgs(out, 1, 1)), 0);
  std::ofstream(out + "/manifest.json") << "{not json";
  EXPECT_EQ(RunCmd(GenArgs(out, 1, 1)), 1);
  EXPECT_EQ(RunCmd({"stats", out}), 1);
  // Another dataset in the same directory.
  const std::string other = Tmp("other");
  ASSERT_EQ(RunCmd(GenArgs(other, 1, 1)), 0);
  EXPECT_EQ(RunCmd(GenArgs(other, 1, 2)), 1);
  EXPECT_EQ(RunCmd({"show", other, "s999999_q0"}), 1);
}

TEST(DatasetCommandTest, KilledGeneratorLeavesWholeEpisodesAndResumes) {
  const char* bin = std::getenv("MQA_BIN_DIR");
  ASSERT_NE(bin, nullptr);
  const std::string exe = std::string(bin) + "/mqa";
  const std::string ref = Tmp("kill_ref"), out = Tmp("kill");
  ASSERT_EQ(RunCmd(GenArgs(ref, 2, 24)), 0);
  std::vector<std::string> args = GenArgs(out, 2, 24);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::string dataset = "dataset";
    std::vector<char*> argv{const_cast<char*>(exe.c_str()), dataset.data()};
    for (auto& s : args) argv.push_back(s.data());
    argv.push_back(nullptr);
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  // Kill it once some episodes exist (never depends on wall time for the verdict).
  for (int i = 0; i < 20000; ++i) {
    int n = 0;
    if (fs::exists(out + "/episodes")) {
      for (const auto& e : fs::directory_iterator(out + "/episodes"))
        n += e.path().filename().string()[0] == 's';
    }
    if (n >= 10) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // children die with the parent
  EXPECT_FALSE(ReadManifest(out).complete);
  // Every visible episode is whole.
  const auto sr = Snapshot(ref);
  for (const auto& e : fs::directory_iterator(out + "/episodes")) {
    const std::string name = e.path().filename().string();
    if (name.rfind(".tmp-", 0) == 0) continue;
    const auto files = Snapshot(e.path().string());
    for (const auto& [f, bytes] : files) {
      EXPECT_TRUE(sr.at("episodes/" + name + "/" + f) == bytes) << name << "/" << f;
    }
    EXPECT_EQ(files.size(), Snapshot(ref + "/episodes/" + name).size()) << name;
  }
  ASSERT_EQ(RunCmd(GenArgs(out, 1, 24)), 0);
  EXPECT_TRUE(Snapshot(out) == sr);
}

}  // namespace
}  // namespace mqa::dataset
