// mqa: the command line of the system. One binary, subcommands:
//   mqa topic list|echo|hz ...   inspect the DDS topics
//   mqa ask "QUESTION"           ask the QA service and print the answer
//   mqa parse "QUESTION"         the question program, without DDS
//   mqa graph [episodes]         the latest scene graph (DDS) or the store's history
//   mqa reset / mqa push         drive the simulation and the robot by hand
//   mqa launch FILE              start the components of a launch file
//   mqa bench dds|sim|graph      benchmarks
//   mqa sim snapshot|push        simulation pictures
//   mqa dataset generate|stats|show
//   mqa eval qa|graph|all         closed-loop QA / scene-graph evaluation, every table
//   mqa watch --out DIR           a picture per step while the system runs
// Global option: --domain-id N (else env MQA_DOMAIN_ID, else 0).
// Exit codes of every subcommand (README): 0 ok, 1 rejected by the system, 2 bad usage,
// 3 timeout / no peer. `mqa --help` and `mqa <command> --help` print the usage (exit 0).

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "components/cli/ask_command.h"
#include "components/cli/bench_dds_command.h"
#include "components/cli/bench_episode_command.h"
#include "components/cli/bench_graph_command.h"
#include "components/cli/bench_planner_command.h"
#include "components/cli/bench_sim_command.h"
#include "components/cli/dataset_command.h"
#include "components/cli/episode_command.h"
#include "components/cli/eval_command.h"
#include "components/cli/graph_command.h"
#include "components/cli/launch_command.h"
#include "components/cli/parse_command.h"
#include "components/cli/perception_commands.h"
#include "components/cli/push_command.h"
#include "components/cli/snapshot_command.h"
#include "components/cli/topic_command.h"
#include "components/cli/train_planner_command.h"
#include "components/cli/train_relations_command.h"
#include "components/cli/watch_command.h"

namespace {

void Usage() {
  std::printf(
      "usage: mqa [--domain-id N] COMMAND ...\n"
      "  topic list|echo TOPIC|hz TOPIC   inspect DDS topics\n"
      "  ask \"QUESTION\" [--timeout S]      ask the QA service\n"
      "  parse \"QUESTION\" [--json]         the question program (no DDS)\n"
      "  graph [--format json|dot|png]     latest scene graph (DDS)\n"
      "  graph --episode E [--step K] ...  a stored step (graph store, read-only)\n"
      "  graph episodes [--db FILE]        stored episodes\n"
      "  reset [--seed N] [--difficulty D]  new scene in the simulation\n"
      "  push GX GY DIR | --stop           one push through the robot driver\n"
      "  launch FILE                       start components from a launch file\n"
      "  bench dds|sim|graph [--quick]     benchmarks\n"
      "  sim snapshot|push ...             simulation pictures\n"
      "  dataset generate|stats|show ...   datasets\n"
      "  eval qa --data DIR ...            closed-loop QA evaluation (in one process)\n"
      "  eval graph --data DIR ...         scene-graph relations and alignment vs truth\n"
      "  eval all --easy D --hard D --out docs/results   every QA table (docs/results.md)\n"
      "  train perception --data DIR --seed S --out MODEL   train the RGB-D segmenter\n"
      "  eval perception --data DIR --model MODEL   the segmenter against the truth\n"
      "  perceive --rgb FILE --depth FILE --out DIR   detections of one image pair\n"
      "  bench perception [--model MODEL]  segmenter speed (1 and 2 threads)\n"
      "  tune perception --data VAL --model MODEL   the grouping, on validation frames\n"
      "  train planner --data DIR --encoder E --seed S --out MODEL   train the planner\n"
      "  eval planner --data DIR --model MODEL | --ablation ...   Table III errors\n"
      "  train relations --data DIR --seed S --out MODEL   train relation mode learned\n"
      "  bench planner [--model MODEL]     learned planning step time (1 and 2 threads)\n"
      "  bench episode [--launch FILE]     question -> answer over DDS, where the time goes\n"
      "  watch --out DIR                   a picture per step while the system runs\n");
}

int Dispatch(const std::vector<std::string>& args) {
  const std::string& cmd = args[0];
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  auto rest_after = [&](size_t n) {
    return std::vector<std::string>(args.begin() + std::min(n, args.size()), args.end());
  };
  const std::string sub = args.size() > 1 ? args[1] : "";
  if (cmd == "topic") return mqa::cli::RunTopicCommand(rest);
  if (cmd == "ask") return mqa::cli::RunAskCommand(rest);
  if (cmd == "parse") return mqa::cli::RunParseCommand(rest);
  if (cmd == "train" && sub == "planner") return mqa::cli::RunTrainPlannerCommand(rest_after(2));
  if (cmd == "train" && sub == "relations") {
    return mqa::cli::RunTrainRelationsCommand(rest_after(2));
  }
  if (cmd == "bench" && sub == "planner") return mqa::cli::RunBenchPlannerCommand(rest_after(2));
  if (cmd == "train" && sub == "perception") {
    return mqa::cli::RunTrainPerceptionCommand(rest_after(2));
  }
  if (cmd == "eval" && sub == "perception") {
    return mqa::cli::RunEvalPerceptionCommand(rest_after(2));
  }
  if (cmd == "perceive") return mqa::cli::RunPerceiveCommand(rest);
  if (cmd == "tune" && sub == "perception") {
    return mqa::cli::RunTunePerceptionCommand(rest_after(2));
  }
  if (cmd == "bench" && sub == "perception") {
    return mqa::cli::RunBenchPerceptionCommand(rest_after(2));
  }
  if (cmd == "eval") return mqa::cli::RunEvalCommand(rest);
  if (cmd == "watch") return mqa::cli::RunWatchCommand(rest);
  if (cmd == "graph") return mqa::cli::RunGraphCommand(rest);
  if (cmd == "reset") return mqa::cli::RunResetCommand(rest);
  if (cmd == "push") return mqa::cli::RunDdsPushCommand(rest);
  if (cmd == "launch") {
    return mqa::cli::RunLaunchCommand(rest);
  }
  if (cmd == "bench" && sub == "dds") return mqa::cli::RunBenchDdsCommand(rest_after(2));
  if (cmd == "bench" && sub == "graph") return mqa::cli::RunBenchGraphCommand(rest_after(2));
  if (cmd == "bench" && sub == "episode") return mqa::cli::RunBenchEpisodeCommand(rest_after(2));
  if (cmd == "bench" && sub == "sim") {
    return mqa::cli::RunBenchSimCommand(rest_after(2));
  }
  if (cmd == "sim" && sub == "snapshot") {
    return mqa::cli::RunSnapshotCommand(rest_after(2));
  }
  if (cmd == "sim" && sub == "push") {
    return mqa::cli::RunPushCommand(rest_after(2));
  }
  if (cmd == "dataset") {
    return mqa::cli::RunDatasetCommand(rest);
  }
  // A command word with its subcommand missing (`mqa bench`, `mqa sim --help`): the usage.
  static const char* kGroups[] = {"bench", "sim", "train", "tune"};
  const bool help = sub == "--help" || sub == "-h";
  if (std::find(std::begin(kGroups), std::end(kGroups), cmd) != std::end(kGroups) &&
      (sub.empty() || help)) {
    Usage();
    return help ? 0 : 2;
  }
  std::fprintf(stderr, "mqa: unknown command '%s'\n",
               (cmd + (sub.empty() ? "" : " " + sub)).c_str());
  Usage();
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  // Global options come before the command (CLI11, stopping at the command word).
  CLI::App global{"mqa: the command line of the system", "mqa"};
  global.set_help_flag();  // `mqa --help` prints Usage() below
  global.prefix_command();
  int domain_id = -1;
  global.add_option("--domain-id", domain_id, "DDS domain (else MQA_DOMAIN_ID, else 0)")
      ->check(CLI::Range(0, 232));
  std::vector<std::string> args;
  try {
    global.parse(argc, argv);
    args = global.remaining();
  } catch (const CLI::ParseError& e) {
    global.exit(e);
    return 2;
  }
  if (domain_id >= 0) setenv("MQA_DOMAIN_ID", std::to_string(domain_id).c_str(), 1);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    Usage();
    return args.empty() ? 2 : 0;
  }
  try {
    return Dispatch(args);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mqa %s: error: %s\n", args[0].c_str(), e.what());
    return 2;
  }
}
