#include "components/cli/bench_planner_command.h"

#include "components/cli/cli11_parse.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "components/common/config/deploy_path.h"
#include "components/common/random/random.h"
#include "components/common/stats/percentile.h"
#include "components/common/torch/torch_threads.h"
#include "components/planner/learned/planner_model.h"

namespace mqa::cli {
namespace {
using Clock = std::chrono::steady_clock;

using stats::Median;

}  // namespace

int RunBenchPlannerCommand(const std::vector<std::string>& args) {
  namespace pl = mqa::planner::learned;
  CLI::App app{"mqa bench planner: time of one learned planning step", "mqa bench planner"};
  std::string model_path;
  int steps = 300, episode_steps = 6;
  bool json = false;
  app.add_option("--model", model_path, "model file (default deploy/models/planner_gru.pt)");
  app.add_option("--steps", steps, "timed steps per thread count")->check(CLI::Range(1, 1000000));
  app.add_option("--episode-steps", episode_steps, "steps before a new question")
      ->check(CLI::Range(1, 32));
  app.add_flag("--json", json, "JSON on stdout");
  if (const auto rc = ParseCommandLine(app, args)) return *rc;
  try {
    std::optional<pl::PlannerModel> model;
    std::string source;
    if (model_path.empty() && std::filesystem::exists(DeployPath("models/planner_gru.pt")))
      model_path = DeployPath("models/planner_gru.pt");
    if (!model_path.empty()) {
      model.emplace(pl::PlannerModel::Load(model_path));
      source = model_path;
    } else {
      pl::PlannerModelConfig c;
      c.vocabulary = pl::Vocabulary::Build({"How many pens are in the bin?"});
      model.emplace(c, 1);
      source = "fresh gru weights (no deploy/models/planner_gru.pt)";
    }
    const int side = model->config().image_size;
    Rng rng(1);
    std::vector<std::vector<float>> frames(8);
    for (auto& f : frames) {
      f.resize(static_cast<size_t>(model->config().InputChannels()) * side * side);
      for (float& v : f) v = static_cast<float>(rng.Uniform(-0.5, 0.5));
    }
    cv::Mat rgb(224, 224, CV_8UC3, cv::Scalar(90, 120, 150));
    cv::Mat depth(224, 224, CV_32FC1, cv::Scalar(0.95f));
    nlohmann::json out = {{"model", source},
                          {"encoder", model->config().encoder},
                          {"parameters", model->ParameterCount()},
                          {"steps", steps}};
    std::printf("mqa bench planner: %s (%s, %lld parameters), %d steps per thread count\n",
                source.c_str(), model->config().encoder.c_str(),
                static_cast<long long>(model->ParameterCount()), steps);
    for (int threads : {1, 2}) {
      SetTorchThreads(threads);
      std::vector<double> step_ms, session_ms, features_ms;
      const int warmup = std::min(20, steps);
      std::optional<pl::PlannerSession> session;
      for (int i = 0; i < steps + warmup; ++i) {
        if (!session || session->steps() >= episode_steps) {
          const auto t0 = Clock::now();
          session.emplace(*model, "Is there a pen under the notebook?");
          if (i >= warmup)
            session_ms.push_back(
                std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        }
        const auto t0 = Clock::now();
        const auto f = pl::FrameFeatures(rgb, depth, side);
        const auto t1 = Clock::now();
        const pl::StepPrediction p = session->Step(frames[i % frames.size()]);
        const auto t2 = Clock::now();
        session->Commit(p.Best());
        if (i >= warmup) {
          features_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
          step_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
        }
        if (f.empty()) return 1;
      }
      std::printf(
          "  threads %d: planning step median %.3f ms (p90 %.3f); new question %.3f ms; frame "
          "features (224 -> %d) %.3f ms\n",
          threads, Median(step_ms),
          [&] {
            auto v = step_ms;
            std::sort(v.begin(), v.end());
            return v[static_cast<size_t>(0.9 * (v.size() - 1))];
          }(),
          Median(session_ms), side, Median(features_ms));
      out["threads_" + std::to_string(threads)] = {{"step_median_ms", Median(step_ms)},
                                                   {"question_median_ms", Median(session_ms)},
                                                   {"features_median_ms", Median(features_ms)}};
    }
    if (json) std::printf("%s\n", out.dump(2).c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mqa bench planner: %s\n", e.what());
    return 2;
  }
  return 0;
}

}  // namespace mqa::cli
