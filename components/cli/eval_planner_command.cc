#include "components/cli/eval_planner_command.h"

#include "components/cli/cli11_parse.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <filesystem>

#include "components/common/torch/torch_threads.h"
#include "components/planner/learned/planner_eval.h"

namespace mqa::cli {

int RunEvalPlannerCommand(const std::vector<std::string>& args) {
  namespace pl = mqa::planner::learned;
  CLI::App app{"mqa eval planner: imitation errors of the learned planner (teacher-forced)",
               "mqa eval planner"};
  std::vector<std::string> data;
  std::string model_path, easy, hard, models_dir;
  bool json = false, ablation = false, quiet = false;
  int threads = 1;
  app.add_option("--data", data, "test split(s), comma-separated or repeated")->delimiter(',');
  app.add_option("--model", model_path, "model file (mqa train planner)");
  app.add_flag("--ablation", ablation, "Table III: every encoder on --easy and --hard");
  app.add_option("--easy", easy, "easy test split (--ablation)");
  app.add_option("--hard", hard, "hard test split (--ablation)");
  app.add_option("--models", models_dir, "folder of planner_<encoder>.pt (--ablation)");
  app.add_option("--threads", threads, "torch threads")->check(CLI::Range(1, 256));
  app.add_flag("--json", json, "JSON on stdout instead of the table");
  app.add_flag("--quiet", quiet, "no progress on stderr");
  if (const auto rc = ParseCommandLine(app, args)) return *rc;
  auto progress = [&](const std::string& what) {
    return [&, what](int done, int total) {
      if (!quiet)
        std::fprintf(stderr, "\r[eval planner] %s: %d/%d episodes", what.c_str(), done, total);
      if (!quiet && done == total) std::fprintf(stderr, "\n");
    };
  };
  try {
    SetTorchThreads(threads);
    if (ablation) {
      if (easy.empty() || hard.empty() || models_dir.empty()) {
        std::fprintf(stderr, "mqa eval planner --ablation: needs --easy, --hard and --models\n");
        return 2;
      }
      std::vector<pl::AblationRow> rows;
      for (const std::string enc : {"transformer", "rnn", "lstm", "gru"}) {
        const std::string path = models_dir + "/planner_" + enc + ".pt";
        const pl::PlannerModel m = pl::PlannerModel::Load(path);
        if (m.config().encoder != enc)
          throw std::runtime_error(path + ": holds a " + m.config().encoder + " model, not " + enc);
        pl::AblationRow row;
        row.encoder = enc;
        row.easy = pl::EvaluatePlannerOnDir(m, easy, progress(enc + " easy"));
        row.hard = pl::EvaluatePlannerOnDir(m, hard, progress(enc + " hard"));
        row.easy.model_path = row.hard.model_path = path;
        rows.push_back(row);
      }
      std::printf("%s\n",
                  json ? pl::AblationToJson(rows).c_str() : pl::AblationToMarkdown(rows).c_str());
      return 0;
    }
    if (data.empty() || model_path.empty()) {
      std::fprintf(stderr, "mqa eval planner: needs --data and --model (or --ablation)\n");
      return 2;
    }
    const pl::PlannerModel m = pl::PlannerModel::Load(model_path);
    for (const std::string& d : data) {
      pl::PlannerEvalReport r = pl::EvaluatePlannerOnDir(m, d, progress(d));
      r.model_path = model_path;
      std::printf("%s\n", json ? pl::ToJson(r).c_str() : pl::ToMarkdown(r).c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mqa eval planner: %s\n", e.what());
    return 2;
  }
  return 0;
}

}  // namespace mqa::cli
