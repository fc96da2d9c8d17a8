#include "components/cli/dataset_command.h"

#include "components/cli/cli11_parse.h"
#include "components/common/catalogue/catalogue.h"
#include "components/common/config/deploy_path.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "simulation/dataset/dataset_generator.h"
#include "simulation/dataset/dataset_stats.h"
#include "simulation/dataset/make_episode_world.h"
#include "simulation/questions/question_templates.h"

namespace mqa::cli {
namespace {

int Generate(dataset::GenerateOptions o, const std::string& templates_path) {
  const auto templates = questions::QuestionTemplates::Load(templates_path);
  o.config.templates_fingerprint = templates.Fingerprint();
  o.config.catalogue_fingerprint =
      sim::Catalogue::LoadFile(sim::DefaultCataloguePath()).Fingerprint();
  const auto sum = dataset::Generate(o, templates);
  std::printf("%d episodes in %s (%d written now)\n", sum.episodes_total, o.out_dir.c_str(),
              sum.episodes_written);
  return 0;
}

int Stats(const std::string& dir, const std::string& train_dir, bool json) {
  const auto s = dataset::ComputeStats(dir, train_dir);
  if (json) {
    std::printf("%s\n", s.dump().c_str());
  } else {
    std::printf("%s", dataset::FormatStats(s).c_str());
  }
  return 0;
}

int Show(const std::string& dir, const std::string& episode, std::string out) {
  // Without --out the strip goes under the dataset (DIR/show/, not canonical), never into the
  // working directory; the path written is printed either way.
  if (out.empty()) {
    std::filesystem::create_directories(dir + "/show");
    out = dir + "/show/" + episode + ".png";
  }
  dataset::ShowEpisode(dir, episode, out);
  std::printf("wrote %s\n", out.c_str());
  return 0;
}

int Bench(const dataset::GenerateOptions& base, const std::string& root,
          const std::vector<dataset::Difficulty>& difficulties) {
  const auto templates = questions::QuestionTemplates::Load(DeployPath("question_templates.yaml"));
  for (const auto d : difficulties) {
    dataset::GenerateOptions o = base;
    o.config.split = dataset::Split::kVal;
    o.config.difficulty = d;
    o.config.templates_fingerprint = templates.Fingerprint();
    o.config.catalogue_fingerprint =
        sim::Catalogue::LoadFile(sim::DefaultCataloguePath()).Fingerprint();
    o.out_dir = root + "/" + std::string(dataset::DifficultyName(d));
    o.progress = false;
    std::filesystem::remove_all(o.out_dir);
    const auto sum = dataset::Generate(o, templates);
    std::printf("%s (backend %s): %d episodes, %d scenes, %d workers, %.2f s, %.1f episodes/min\n",
                std::string(dataset::DifficultyName(d)).c_str(), o.config.backend.c_str(),
                sum.episodes_written, o.config.scenes, o.workers, sum.wall_s,
                sum.wall_s > 0 ? 60.0 * sum.episodes_written / sum.wall_s : 0.0);
  }
  return 0;
}

std::string DefaultTemplates() { return DeployPath("question_templates.yaml"); }

// Backend names: sim (default; Simbody world, OSMesa camera, UR5 pushes), toy-test (2.5-D test
// stand-in for fast unit tests, not for real datasets).
constexpr const char* kBackendHelp = "sim (default: Simbody, OSMesa, UR5) | toy-test (unit tests)";

}  // namespace

int RunDatasetCommand(const std::vector<std::string>& args) {
  CLI::App app{"mqa dataset: generate, inspect and time datasets of episodes", "mqa dataset"};
  app.require_subcommand(1);

  CLI::App* gen = app.add_subcommand("generate", "generate (or resume) a dataset split");
  dataset::GenerateOptions g;
  std::string split, difficulty, templates_path;
  uint64_t seed = 0;
  g.config.max_steps = 5;
  g.config.backend = std::string(dataset::kDefaultBackend);
  g.workers = 1;
  bool no_progress = false;
  gen->add_option("--split", split, "train | val | test")->required();
  gen->add_option("--difficulty", difficulty, "easy | hard")->required();
  gen->add_option("--scenes", g.config.scenes, "scenes")->required()->check(CLI::NonNegativeNumber);
  gen->add_option("--questions-per-scene", g.config.questions_per_scene, "questions per scene")
      ->required()
      ->check(CLI::NonNegativeNumber);
  gen->add_option("--seed", seed, "base seed (< 2^24)")->required();
  gen->add_option("--workers", g.workers, "worker processes")->check(CLI::Range(1, 256));
  gen->add_option("--out", g.out_dir, "output directory")->required();
  gen->add_option("--oracle-trials", g.config.oracle_trials,
                  "pushes the oracle tries in the simulator per step (0: geometric plan only, "
                  "many times faster, for perception frames)")
      ->capture_default_str()
      ->check(CLI::Range(0, 64));
  gen->add_option("--max-layers-above", g.config.max_layers_above,
                  "ask only about evidence under at most this many layers at frame 0 (-1: no "
                  "bound)")
      ->check(CLI::Range(-1, 64));
  gen->add_option("--max-steps", g.config.max_steps, "push budget per episode")
      ->check(CLI::NonNegativeNumber);
  gen->add_option("--backend", g.config.backend, kBackendHelp);
  gen->add_option("--templates", templates_path, "question templates YAML");
  gen->add_flag("--no-progress", no_progress, "no progress line on stderr");

  CLI::App* stats = app.add_subcommand("stats", "counts and balance of a dataset");
  std::string stats_dir, train_dir;
  bool json = false;
  stats->add_option("DIR", stats_dir, "dataset directory")->required();
  stats->add_option("--train", train_dir, "the train split, for overlap figures");
  stats->add_flag("--json", json, "print as JSON");

  CLI::App* show = app.add_subcommand("show", "one episode as a picture strip");
  std::string show_dir, episode, show_out;
  show->add_option("DIR", show_dir, "dataset directory")->required();
  show->add_option("EPISODE", episode, "episode id, e.g. s000000_q0")->required();
  show->add_option("--out", show_out, "picture path (default DIR/show/EPISODE.png)");

  CLI::App* bench = app.add_subcommand("bench", "episodes per minute of generation");
  dataset::GenerateOptions b;
  b.config.scenes = 8;
  b.config.questions_per_scene = 4;
  b.config.backend = std::string(dataset::kDefaultBackend);
  b.workers = 2;
  std::string bench_root = std::filesystem::temp_directory_path().string() + "/mqa-dataset-bench";
  std::string bench_difficulty;
  bench->add_option("--scenes", b.config.scenes, "scenes per difficulty")
      ->check(CLI::NonNegativeNumber);
  bench->add_option("--questions-per-scene", b.config.questions_per_scene, "questions per scene")
      ->check(CLI::NonNegativeNumber);
  bench->add_option("--workers", b.workers, "worker processes")->check(CLI::Range(1, 256));
  bench->add_option("--out", bench_root, "scratch directory (default under /tmp)");
  bench->add_option("--backend", b.config.backend, kBackendHelp);
  bench->add_option("--difficulty", bench_difficulty, "easy | hard (default both)");

  if (const auto rc = ParseCommandLine(app, args)) return *rc;
  try {
    if (gen->parsed()) {
      g.config.split = dataset::ParseSplit(split);
      g.config.difficulty = dataset::ParseDifficulty(difficulty);
      g.config.seed = seed;
      g.progress = !no_progress;
      return Generate(g, templates_path.empty() ? DefaultTemplates() : templates_path);
    }
    if (stats->parsed()) return Stats(stats_dir, train_dir, json);
    if (show->parsed()) return Show(show_dir, episode, show_out);
    std::vector<dataset::Difficulty> difficulties{dataset::Difficulty::kEasy,
                                                  dataset::Difficulty::kHard};
    if (!bench_difficulty.empty()) difficulties = {dataset::ParseDifficulty(bench_difficulty)};
    return Bench(b, bench_root, difficulties);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "mqa dataset: %s\nRun with --help for more information.\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mqa dataset: %s\n", e.what());
    return 1;
  }
}

}  // namespace mqa::cli
