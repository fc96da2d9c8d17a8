#include "components/cli/dataset_command.h"

#include "components/common/config/deploy_path.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <stdexcept>

#include "simulation/dataset/dataset_generator.h"
#include "simulation/dataset/dataset_stats.h"
#include "simulation/dataset/make_episode_world.h"
#include "simulation/questions/question_templates.h"

namespace mqa::cli {
namespace {

constexpr const char* kUsage =
    "usage: mqa dataset generate --split train|val|test --difficulty easy|hard --scenes N\n"
    "                            --questions-per-scene K --seed S [--workers W] --out DIR\n"
    "                            [--max-steps 5] [--backend sim|toy-test] [--templates FILE]\n"
    "                            [--no-progress]\n"
    "       mqa dataset stats DIR [--train TRAIN_DIR] [--json]\n"
    "       mqa dataset show DIR EPISODE [--out strip.png]   (default DIR/show/EPISODE.png)\n"
    "       mqa dataset bench [--backend sim|toy-test] [--difficulty easy|hard] [--scenes N]\n"
    "                         [--questions-per-scene K] [--workers W] [--out DIR]\n"
    "backends: sim (default; Simbody world, OSMesa camera, UR5 pushes), toy-test (2.5-D test\n"
    "          stand-in for fast unit tests, not for real datasets)\n";

struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::string> flags;
};

Args ParseArgs(const std::vector<std::string>& args, size_t from,
               const std::vector<std::string>& valued, const std::vector<std::string>& boolean) {
  Args a;
  for (size_t i = from; i < args.size(); ++i) {
    const std::string& s = args[i];
    if (s.rfind("--", 0) != 0) {
      a.positional.push_back(s);
      continue;
    }
    if (std::find(boolean.begin(), boolean.end(), s) != boolean.end()) {
      a.flags[s] = "1";
    } else if (std::find(valued.begin(), valued.end(), s) != valued.end()) {
      if (i + 1 >= args.size()) throw std::invalid_argument(s + " needs a value");
      a.flags[s] = args[++i];
    } else {
      throw std::invalid_argument("unknown option '" + s + "'");
    }
  }
  return a;
}

long long Int(const Args& a, const std::string& key, long long fallback, bool required = false) {
  const auto it = a.flags.find(key);
  if (it == a.flags.end()) {
    if (required) throw std::invalid_argument(key + " is required");
    return fallback;
  }
  size_t pos = 0;
  long long v = 0;
  try {
    v = std::stoll(it->second, &pos);
  } catch (const std::exception&) {
    pos = 0;
  }
  if (pos != it->second.size() || it->second.empty()) {
    throw std::invalid_argument(key + ": '" + it->second + "' is not an integer");
  }
  return v;
}

std::string Str(const Args& a, const std::string& key, const std::string& fallback,
                bool required = false) {
  const auto it = a.flags.find(key);
  if (it == a.flags.end()) {
    if (required) throw std::invalid_argument(key + " is required");
    return fallback;
  }
  return it->second;
}

std::string DefaultTemplates() { return DeployPath("question_templates.yaml"); }

int Generate(const std::vector<std::string>& args) {
  const Args a =
      ParseArgs(args, 1,
                {"--split", "--difficulty", "--scenes", "--questions-per-scene", "--seed",
                 "--workers", "--out", "--max-steps", "--backend", "--templates"},
                {"--no-progress"});
  if (!a.positional.empty())
    throw std::invalid_argument("unexpected argument '" + a.positional[0] + "'");
  dataset::GenerateOptions o;
  o.config.split = dataset::ParseSplit(Str(a, "--split", "", true));
  o.config.difficulty = dataset::ParseDifficulty(Str(a, "--difficulty", "", true));
  o.config.scenes = static_cast<int>(Int(a, "--scenes", 0, true));
  o.config.questions_per_scene = static_cast<int>(Int(a, "--questions-per-scene", 0, true));
  const long long seed = Int(a, "--seed", 0, true);
  if (seed < 0) throw std::invalid_argument("--seed must be >= 0");
  o.config.seed = static_cast<uint64_t>(seed);
  o.config.max_steps = static_cast<int>(Int(a, "--max-steps", 5));
  o.config.backend = Str(a, "--backend", std::string(dataset::kDefaultBackend));
  o.workers = static_cast<int>(Int(a, "--workers", 1));
  o.out_dir = Str(a, "--out", "", true);
  o.progress = a.flags.count("--no-progress") == 0;
  const auto templates =
      questions::QuestionTemplates::Load(Str(a, "--templates", DefaultTemplates()));
  o.config.templates_fingerprint = templates.Fingerprint();
  const auto sum = dataset::Generate(o, templates);
  std::printf("%d episodes in %s (%d written now)\n", sum.episodes_total, o.out_dir.c_str(),
              sum.episodes_written);
  return 0;
}

int Stats(const std::vector<std::string>& args) {
  const Args a = ParseArgs(args, 1, {"--train"}, {"--json"});
  if (a.positional.size() != 1) throw std::invalid_argument("stats needs exactly one DIR");
  const auto s = dataset::ComputeStats(a.positional[0], Str(a, "--train", ""));
  if (a.flags.count("--json")) {
    std::printf("%s\n", s.dump().c_str());
  } else {
    std::printf("%s", dataset::FormatStats(s).c_str());
  }
  return 0;
}

int Show(const std::vector<std::string>& args) {
  const Args a = ParseArgs(args, 1, {"--out"}, {});
  if (a.positional.size() != 2) throw std::invalid_argument("show needs DIR and EPISODE");
  // Without --out the strip goes under the dataset (DIR/show/, not canonical), never into the
  // working directory; the path written is printed either way.
  std::string out = Str(a, "--out", "");
  if (out.empty()) {
    const std::string dir = a.positional[0] + "/show";
    std::filesystem::create_directories(dir);
    out = dir + "/" + a.positional[1] + ".png";
  }
  dataset::ShowEpisode(a.positional[0], a.positional[1], out);
  std::printf("wrote %s\n", out.c_str());
  return 0;
}

int Bench(const std::vector<std::string>& args) {
  const Args a = ParseArgs(
      args, 1,
      {"--scenes", "--questions-per-scene", "--workers", "--out", "--backend", "--difficulty"}, {});
  if (!a.positional.empty())
    throw std::invalid_argument("unexpected argument '" + a.positional[0] + "'");
  const std::string root =
      Str(a, "--out", std::filesystem::temp_directory_path().string() + "/mqa-dataset-bench");
  const auto templates = questions::QuestionTemplates::Load(DefaultTemplates());
  std::vector<dataset::Difficulty> difficulties{dataset::Difficulty::kEasy,
                                                dataset::Difficulty::kHard};
  if (a.flags.count("--difficulty")) {
    difficulties = {dataset::ParseDifficulty(a.flags.at("--difficulty"))};
  }
  for (const auto d : difficulties) {
    dataset::GenerateOptions o;
    o.config.split = dataset::Split::kVal;
    o.config.difficulty = d;
    o.config.scenes = static_cast<int>(Int(a, "--scenes", 8));
    o.config.questions_per_scene = static_cast<int>(Int(a, "--questions-per-scene", 4));
    o.config.backend = Str(a, "--backend", std::string(dataset::kDefaultBackend));
    o.config.templates_fingerprint = templates.Fingerprint();
    o.workers = static_cast<int>(Int(a, "--workers", 2));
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

}  // namespace

int RunDatasetCommand(const std::vector<std::string>& args) {
  try {
    if (args.empty() || args[0] == "--help" || args[0] == "help") {
      std::fputs(kUsage, args.empty() ? stderr : stdout);
      return args.empty() ? 2 : 0;
    }
    if (args[0] == "generate") return Generate(args);
    if (args[0] == "stats") return Stats(args);
    if (args[0] == "show") return Show(args);
    if (args[0] == "bench") return Bench(args);
    std::fprintf(stderr, "mqa dataset: unknown subcommand '%s'\n%s", args[0].c_str(), kUsage);
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "mqa dataset: %s\n%s", e.what(), kUsage);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mqa dataset: %s\n", e.what());
    return 1;
  }
}

}  // namespace mqa::cli
