#include "simulation/dataset/dataset_generator.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <stdexcept>

#include "components/common/random/random.h"
#include "simulation/dataset/make_episode_world.h"
#include "simulation/oracle/oracle.h"
#include "simulation/questions/question_generator.h"

namespace mqa::dataset {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

void WritePng(const std::string& path, const cv::Mat& m) {
  if (!cv::imwrite(path, m)) throw std::runtime_error("cannot write '" + path + "'");
}

json ActionJson(const oracle::PushAction& a) {
  return {{"grid_x", a.grid_x}, {"grid_y", a.grid_y}, {"direction", a.direction}, {"stop", a.stop}};
}

// Runs one episode and writes it atomically.
void WriteEpisode(const std::string& out_dir, const GenerateConfig& c, int scene_index,
                  uint64_t scene_seed, int question_index, const questions::Question& q,
                  EpisodeWorld& world) {
  const std::string id = EpisodeId(scene_index, question_index);
  const std::string final_dir = out_dir + "/episodes/" + id;
  if (fs::exists(final_dir)) return;
  const std::string tmp = out_dir + "/episodes/.tmp-" + id + "-" + std::to_string(getpid());
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  world.RestoreState();
  json frames = json::array();
  questions::SeenHistory seen(c.seen_threshold);
  oracle::OracleOptions oo;
  oo.max_steps = c.max_steps;
  oo.trials_per_step = c.oracle_trials;
  oo.seen_threshold = c.seen_threshold;
  auto on_obs = [&](int step) {
    const Frame& f = world.LastFrame();
    const std::string s = std::to_string(step);
    cv::Mat bgr;
    cv::cvtColor(f.rgb, bgr, cv::COLOR_RGB2BGR);
    WritePng(tmp + "/rgb_" + s + ".png", bgr);
    WritePng(tmp + "/depth_" + s + ".png", DepthToMillimetres(f.depth_m));
    WritePng(tmp + "/ids_" + s + ".png", f.ids);
  };
  const oracle::OracleEpisode ep = oracle::RunOracle(q.program, world, oo, on_obs);
  bool answerable_at_0 = false;
  for (size_t k = 0; k < ep.observations.size(); ++k) {
    seen.Add(ep.observations[k].truth);
    const std::string s = std::to_string(k);
    const bool answerable = questions::IsAnswerable(q.program, ep.observations[0].truth, seen);
    if (k == 0) answerable_at_0 = answerable;
    frames.push_back({{"step", k},
                      {"rgb", "rgb_" + s + ".png"},
                      {"depth", "depth_" + s + ".png"},
                      {"ids", "ids_" + s + ".png"},
                      {"seen", std::vector<int>(seen.ids().begin(), seen.ids().end())},
                      {"answerable", answerable},
                      {"answerable_v1",
                       questions::IsAnswerableSeenOnly(q.program, ep.observations[0].truth, seen)},
                      {"observed", ToJson(seen.frames().back())},
                      {"truth", ToJson(ep.observations[k].truth)}});
  }
  json actions = json::array();
  for (size_t k = 0; k < ep.actions.size(); ++k) {
    json a = ActionJson(ep.actions[k]);
    if (k < ep.steps.size()) {
      const oracle::OracleStep& st = ep.steps[k];
      a["target"] = st.plan.target;
      a["occluder"] = st.plan.occluder;
      a["accepted"] = st.result.accepted;
      a["reason"] = st.result.reason;
      a["moved"] = st.result.moved;
      a["occluder_moved"] = st.occluder_moved;
      a["trials"] = st.trials;
      a["unreachable"] = st.unreachable;
    }
    actions.push_back(a);
  }
  const json episode = {{"format", "mqa-episode"},
                        {"version", kFormatVersion},
                        {"id", id},
                        {"split", SplitName(c.split)},
                        {"difficulty", DifficultyName(c.difficulty)},
                        {"scene_index", scene_index},
                        {"scene_seed", scene_seed},
                        {"question_index", question_index},
                        {"question", ToJson(q)},
                        {"needs_manipulation", !answerable_at_0},
                        {"oracle",
                         {{"pushes", ep.steps.size()},
                          {"answerable", ep.answerable},
                          {"stop_reason", ep.stop_reason},
                          {"refused", ep.refused}}},
                        {"actions", actions},
                        {"frames", frames}};
  WriteJsonFileAtomic(tmp + "/episode.json", episode);
  std::error_code ec;
  fs::rename(tmp, final_dir, ec);
  if (ec) fs::remove_all(tmp);  // another run finished it first
}

std::string PlanPath(const std::string& out_dir, int scene_index) {
  return out_dir + "/plan/" + SceneId(scene_index) + ".json";
}

std::vector<questions::Question> ReadPlan(const std::string& out_dir, int scene_index) {
  std::vector<questions::Question> qs;
  const json plan = ReadJsonFile(PlanPath(out_dir, scene_index));  // outlives the loop
  for (const json& q : plan.at("questions")) {
    qs.push_back(QuestionFromJson(q));
  }
  return qs;
}

// The question pass: scenes in order, each scene's questions drawn with the balancer state of
// every scene of an earlier block (block_scenes 1: every earlier scene), written to
// plan/<scene>.json. Runs in one process; plans already written are read, not redrawn.
void PlanQuestions(const std::string& out_dir, const GenerateConfig& c,
                   const questions::QuestionTemplates& templates, EpisodeWorld* world) {
  questions::BalanceState done;   // scenes of earlier blocks
  questions::BalanceState block;  // done + the current block's scenes
  for (int s = 0; s < c.scenes; ++s) {
    if (s % c.block_scenes == 0) done = block;
    std::vector<questions::Question> qs;
    if (fs::exists(PlanPath(out_dir, s))) {
      qs = ReadPlan(out_dir, s);
    } else {
      const uint64_t seed = SceneSeed(c.split, c.seed, static_cast<uint64_t>(s));
      world->Reset(seed, c.difficulty);
      const oracle::Observation first = world->Observe();
      Rng rng = Rng(seed).Fork("questions");
      questions::GeneratorOptions go;
      go.seen_threshold = c.seen_threshold;
      go.max_layers_above = c.max_layers_above;
      qs = questions::GenerateQuestions(first.truth, templates, done, c.questions_per_scene, rng,
                                        go);
      json qj = json::array();
      for (const questions::Question& q : qs) qj.push_back(ToJson(q));
      WriteJsonFileAtomic(PlanPath(out_dir, s),
                          {{"scene_index", s}, {"scene_seed", seed}, {"questions", qj}});
    }
    for (const questions::Question& q : qs) block.Add(q);
  }
}

void RunScene(const std::string& out_dir, const GenerateConfig& c, int scene_index,
              EpisodeWorld& world, int progress_fd) {
  const uint64_t seed = SceneSeed(c.split, c.seed, static_cast<uint64_t>(scene_index));
  world.Reset(seed, c.difficulty);
  world.SaveState();
  const oracle::Observation first = world.Observe();
  const std::vector<questions::Question> qs = ReadPlan(out_dir, scene_index);
  json qj = json::array();
  for (size_t k = 0; k < qs.size(); ++k) {
    WriteEpisode(out_dir, c, scene_index, seed, static_cast<int>(k), qs[k], world);
    qj.push_back(ToJson(qs[k]));
    if (progress_fd >= 0) {
      const char byte = 'e';
      if (write(progress_fd, &byte, 1) != 1) {
      }
    }
  }
  std::vector<double> fractions;
  for (const auto& o : first.truth.objects) fractions.push_back(o.visible_fraction);
  WriteJsonFileAtomic(out_dir + "/scenes/" + SceneId(scene_index) + ".json",
                      {{"scene_index", scene_index},
                       {"scene_seed", seed},
                       {"objects", first.truth.objects.size()},
                       {"visible_fractions", fractions},
                       {"questions", qj}});
}

// Runs fn(worker index) in `workers` forked processes (each dies with the parent) and reads
// their progress bytes; throws when one fails.
template <typename Fn>
void RunWorkers(int workers, const Fn& fn, const std::function<void(int)>& on_progress) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
  std::vector<pid_t> pids;
  for (int w = 0; w < workers; ++w) {
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      close(fds[0]);
      int rc = 0;
      try {
        fn(w, fds[1]);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "\nmqa dataset: worker %d: %s\n", w, e.what());
        rc = 1;
      }
      close(fds[1]);
      _exit(rc);
    }
    pids.push_back(pid);
  }
  close(fds[1]);
  char buf[64];
  ssize_t n;
  while ((n = read(fds[0], buf, sizeof(buf))) > 0 || (n < 0 && errno == EINTR)) {
    if (n > 0) on_progress(static_cast<int>(n));
  }
  close(fds[0]);
  bool failed = false;
  for (const pid_t pid : pids) {
    int status = 0;
    waitpid(pid, &status, 0);
    failed = failed || !WIFEXITED(status) || WEXITSTATUS(status) != 0;
  }
  if (failed) throw std::runtime_error("a worker failed (see above); rerun to resume");
}

void ProgressBar(int done, int total, double elapsed_s, int done_at_start) {
  const int width = 30;
  const int filled = total > 0 ? done * width / total : width;
  const double rate = elapsed_s > 0 ? (done - done_at_start) / elapsed_s : 0.0;
  const double eta = rate > 0 ? (total - done) / rate : 0.0;
  std::fprintf(stderr, "\r[%s%s] %d/%d episodes  %.1f/min  ETA %02d:%02d:%02d",
               std::string(static_cast<size_t>(filled), '#').c_str(),
               std::string(static_cast<size_t>(width - filled), '.').c_str(), done, total,
               rate * 60.0, static_cast<int>(eta) / 3600, static_cast<int>(eta) / 60 % 60,
               static_cast<int>(eta) % 60);
  std::fflush(stderr);
}

}  // namespace

GenerateSummary Generate(const GenerateOptions& o, const questions::QuestionTemplates& templates) {
  const auto t0 = std::chrono::steady_clock::now();
  const GenerateConfig& c = o.config;
  if (c.scenes < 0)
    throw std::invalid_argument("--scenes must be >= 0, got " + std::to_string(c.scenes));
  if (c.questions_per_scene < 0) {
    throw std::invalid_argument("--questions-per-scene must be >= 0, got " +
                                std::to_string(c.questions_per_scene));
  }
  if (o.workers < 1)
    throw std::invalid_argument("--workers must be >= 1, got " + std::to_string(o.workers));
  if (c.max_steps < 0) throw std::invalid_argument("--max-steps must be >= 0");
  if (c.oracle_trials < 0) throw std::invalid_argument("--oracle-trials must be >= 0");
  if (c.seed > kMaxBaseSeed) throw std::invalid_argument("--seed must be < 2^24");
  if (o.out_dir.empty()) throw std::invalid_argument("--out is required");
  std::error_code ec;
  fs::create_directories(o.out_dir + "/episodes", ec);
  fs::create_directories(o.out_dir + "/scenes", ec);
  fs::create_directories(o.out_dir + "/log", ec);
  if (ec || access(o.out_dir.c_str(), W_OK) != 0) {
    throw std::runtime_error("--out: cannot write to '" + o.out_dir + "'" +
                             (ec ? ": " + ec.message() : std::string()));
  }
  // Resume only the same dataset.
  if (fs::exists(o.out_dir + "/manifest.json")) {
    const Manifest old = ReadManifest(o.out_dir);
    if (old.version != kFormatVersion) {
      throw std::runtime_error("--out: '" + o.out_dir + "' holds a version-" +
                               std::to_string(old.version) +
                               " dataset; this build writes version " +
                               std::to_string(kFormatVersion) + ": choose another directory");
    }
    const std::string diff = ConfigDifference(old.config, c);
    if (!diff.empty()) {
      throw std::runtime_error("--out: '" + o.out_dir + "' holds another dataset (its '" + diff +
                               "' differs); choose another directory");
    }
  }
  Manifest m;
  m.config = c;
  WriteJsonFileAtomic(o.out_dir + "/manifest.json", ToJson(m));
  for (const auto& e : fs::directory_iterator(o.out_dir + "/episodes")) {
    if (e.path().filename().string().rfind(".tmp-", 0) == 0) fs::remove_all(e.path());
  }
  const int total = c.scenes * c.questions_per_scene;  // upper bound until scenes say otherwise
  const std::vector<std::string> categories = templates.Categories();
  fs::create_directories(o.out_dir + "/plan");
  // A scene is done when its record exists; the episodes of an unfinished scene are redone, so
  // they do not count as done at the start.
  std::vector<int> todo;
  bool plan_missing = false;
  int at_start = 0;
  for (int s = 0; s < c.scenes; ++s) {
    const std::string record = o.out_dir + "/scenes/" + SceneId(s) + ".json";
    if (fs::exists(record)) {
      at_start += static_cast<int>(ReadJsonFile(record).at("questions").size());
    } else {
      todo.push_back(s);
    }
    plan_missing = plan_missing || !fs::exists(PlanPath(o.out_dir, s));
  }
  int done = at_start;
  // Questions first, in scene order in one process (the balancer sees every earlier scene),
  // then the episodes, scenes dealt to the workers: the bytes do not depend on the workers.
  if (plan_missing) {
    RunWorkers(
        1,
        [&](int, int) {
          auto world = MakeEpisodeWorld(c.backend, categories);
          PlanQuestions(o.out_dir, c, templates, world.get());
        },
        [](int) {});
  }
  if (!todo.empty()) {
    const int workers = std::min<int>(o.workers, static_cast<int>(todo.size()));
    RunWorkers(
        workers,
        [&](int w, int fd) {
          auto world = MakeEpisodeWorld(c.backend, categories);
          for (size_t k = static_cast<size_t>(w); k < todo.size();
               k += static_cast<size_t>(workers)) {
            RunScene(o.out_dir, c, todo[k], *world, fd);
          }
        },
        [&](int n) {
          done += n;
          if (o.progress) {
            ProgressBar(
                done, total,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                at_start);
          }
        });
  }
  // Finalize.
  std::set<std::string> ids;
  for (int s = 0; s < c.scenes; ++s) {
    const json rec = ReadJsonFile(o.out_dir + "/scenes/" + SceneId(s) + ".json");
    for (size_t k = 0; k < rec.at("questions").size(); ++k)
      ids.insert(EpisodeId(s, static_cast<int>(k)));
  }
  m.complete = true;
  m.episodes.assign(ids.begin(), ids.end());
  WriteJsonFileAtomic(o.out_dir + "/manifest.json", ToJson(m));
  GenerateSummary sum;
  sum.episodes_total = static_cast<int>(ids.size());
  sum.episodes_written = sum.episodes_total - at_start;
  sum.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (o.progress) std::fprintf(stderr, "\n");
  std::ofstream log(o.out_dir + "/log/generate.log", std::ios::app);
  log << "episodes_written " << sum.episodes_written << " workers " << o.workers << " wall_s "
      << sum.wall_s << " episodes_per_min "
      << (sum.wall_s > 0 ? 60.0 * sum.episodes_written / sum.wall_s : 0.0) << "\n";
  return sum;
}

}  // namespace mqa::dataset
