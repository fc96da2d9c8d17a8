// `mqa eval qa --over-dds` against the in-process evaluation: the same seeded episodes through
// the six components as processes (sim, ur_driver, perception with the ground-truth backend,
// graph_store, the graph planner, qa) and through their cores in one process.

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "components/cli/qa_eval_over_dds.h"
#include "components/eval/qa_eval.h"
#include "simulation/dataset/test/write_split.h"
#include "tests/system_test_helpers.h"

namespace mqa {
namespace {

using systest::Process;
using systest::ShippedConfigWith;
using systest::Source;

// A small easy test split of the real simulator (the live sim must rebuild its scenes).
std::string SimSplit(const std::filesystem::path& dir) {
  const std::string out = (dir / "easy").string();
  dataset::testing::WriteSplit(out, dataset::Split::kTest, dataset::Difficulty::kEasy, 3, 2, 11,
                               "sim", /*oracle_trials=*/0);
  return out;
}

TEST(EvalOverDdsTest, TheComponentsGiveTheInProcessAnswers) {
  setenv("MQA_DOMAIN_ID", "79", 1);
  const std::filesystem::path tmp =
      std::filesystem::temp_directory_path() / ("mqa_eval_over_dds_" + std::to_string(getpid()));
  std::filesystem::remove_all(tmp);
  std::filesystem::create_directories(tmp);
  const std::string data = SimSplit(tmp);
  const std::string store_config = (tmp / "graph_store.yaml").string();
  std::ofstream(store_config) << "graph_store:\n  data_dir: " << tmp.string() << "\n";
  // The dataset's world renders without sensor noise; deploy/sim.yaml adds it (RGB 2 levels,
  // depth 1.5 mm z^2), and then a relation decided by a depth step can flip. Without it the
  // two paths are the same code on the same scene.
  const std::string sim_config = (tmp / "sim.yaml").string();
  std::ofstream(sim_config)
      << "sim:\n  rgb_noise_stddev: 0.0\n  depth_noise_m: 0.0\n  publish_instances: true\n";

  // Nothing runs yet: the runner says so instead of waiting for ever.
  eval::QaEvalOptions o;
  o.max_steps = 0;
  cli::OverDdsOptions none;
  none.timeout_s = 1;
  EXPECT_THROW(cli::RunQaEvalOverDds(data, o, none), cli::NoSystemError);

  Process sim("mqa-sim-node", {"--config", sim_config});
  Process driver("mqa-ur-driver-node", {"--config", Source("deploy/ur_driver.yaml")});
  // The shipped files with the ground-truth backend and the graph planner: the answers are
  // checked against the truth (the learned parts are measured by the evaluations).
  const std::string perception_config = ShippedConfigWith(
      "deploy/perception.yaml", "  backend: ", "  backend: ground-truth", tmp / "perception.yaml");
  const std::string planner_config = ShippedConfigWith(
      "deploy/planner.yaml", "  default: ", "  default: graph", tmp / "planner.yaml");
  Process perception("mqa-perception-node", {"--config", perception_config});
  Process store("mqa-graph-store-node", {"--config", store_config});
  Process planner("mqa-planner-node", {"--config", planner_config});
  Process qa("mqa-qa-node", {"--config", Source("deploy/qa.yaml")});
  cli::OverDdsOptions running;
  running.timeout_s = 120;

  // The same scenes from the same seeds, the same pushes from the same planner: the same
  // answers and evidence, at frame 0 and after pushes.
  o.perception = "ground-truth";
  o.planner = "graph";
  for (const int max_steps : {0, 3}) {
    o.max_steps = max_steps;
    const eval::QaEvalReport local = eval::RunQaEval(data, o);
    const eval::QaEvalReport remote = cli::RunQaEvalOverDds(data, o, running);
    ASSERT_EQ(remote.episodes.size(), 6u);
    ASSERT_EQ(local.episodes.size(), remote.episodes.size());
    EXPECT_NE(remote.over_dds.find("domain 79"), std::string::npos) << remote.over_dds;
    int pushed = 0;
    for (size_t i = 0; i < local.episodes.size(); ++i) {
      const eval::EpisodeResult& a = local.episodes[i];
      const eval::EpisodeResult& b = remote.episodes[i];
      EXPECT_EQ(b.id, a.id);
      EXPECT_EQ(b.error, "") << b.id;
      EXPECT_EQ(b.answer, a.answer) << b.id << " at max steps " << max_steps << ": " << a.text;
      EXPECT_EQ(b.evidence, a.evidence) << b.id;
      EXPECT_EQ(b.pushes, a.pushes) << b.id;
      EXPECT_LE(b.pushes, max_steps) << b.id;
      pushed += b.pushes > 0;
    }
    if (max_steps > 0) {
      EXPECT_GE(pushed, 2);  // the comparison covers pushes
    }
    EXPECT_EQ(remote.by_type.at("ALL").accuracy, local.by_type.at("ALL").accuracy);
  }
  for (Process* proc : {&qa, &planner, &store, &perception, &driver, &sim}) {
    EXPECT_TRUE(proc->Alive());
    EXPECT_EQ(proc->Stop(), 0);
  }
  std::filesystem::remove_all(tmp);
}

}  // namespace
}  // namespace mqa
