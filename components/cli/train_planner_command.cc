#include "components/cli/train_planner_command.h"

#include "components/cli/cli11_parse.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "components/planner/learned/planner_trainer.h"

namespace mqa::cli {

int RunTrainPlannerCommand(const std::vector<std::string>& args) {
  namespace pl = mqa::planner::learned;
  CLI::App app{"mqa train planner: imitation training of the learned planner", "mqa train planner"};
  pl::TrainPlannerOptions o;
  std::vector<std::string> data;
  bool no_augment = false, flips_only = false, no_resume = false;
  app.add_option("--data", data, "dataset directories (comma-separated or repeated)")
      ->required()
      ->delimiter(',');
  app.add_option("--encoder", o.encoder, "sequence encoder")
      ->check(CLI::IsMember(pl::kEncoderNames))
      ->capture_default_str();
  app.add_option("--seed", o.seed, "seed of the weights, the split and the batch order")
      ->required();
  app.add_option("--out", o.out, "model file (MODEL.ckpt and the curve go beside it)")->required();
  app.add_option("--epochs", o.epochs, "at most this many epochs")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option("--minutes", o.minutes, "training-time budget in minutes (0: none)")
      ->check(CLI::Range(0.0, 100000.0))
      ->capture_default_str();
  app.add_option("--threads", o.threads, "torch threads")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  app.add_option("--batch-size", o.batch_size, "episodes per batch")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  app.add_option("--lr", o.learning_rate, "Adam learning rate")
      ->check(CLI::Range(1e-7, 1.0))
      ->capture_default_str();
  app.add_option("--cell-sigma", o.cell_sigma,
                 "x/y targets: Gaussian over neighbouring cells, std in cells (0: one-hot)")
      ->check(CLI::Range(0.0, 28.0))
      ->capture_default_str();
  app.add_option("--stop-weight", o.stop_weight,
                 "weight of the stop class in the direction loss (1: the paper's loss)")
      ->check(CLI::Range(1e-3, 1e3));
  bool question_channels = false;
  app.add_flag("--question-channels", question_channels,
               "also give the learner where the detector saw the question's objects (three "
               "more input channels; the paper's learner has the frame only)");
  app.add_option("--patience", o.patience, "early stopping: epochs without a better val loss")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option("--val-fraction", o.val_fraction, "scenes held out for validation")
      ->check(CLI::Range(0.0, 0.9))
      ->capture_default_str();
  app.add_flag("--no-augment", no_augment, "no random flips or diagonal mirror");
  app.add_flag("--flips-only", flips_only,
               "augment with the two flips only, not the diagonal mirror (4 symmetries of the "
               "square, as models trained before 2026-12-24)");
  app.add_flag("--no-resume", no_resume, "ignore an existing MODEL.ckpt (it is overwritten)");
  if (const auto rc = ParseCommandLine(app, args)) return *rc;
  o.data_dirs = data;
  o.augment = !no_augment;
  o.augment_transpose = !flips_only;
  o.model.question_channels = question_channels ? pl::kQuestionChannels : 0;
  o.resume = !no_resume;
  try {
    const pl::TrainPlannerReport r = pl::TrainPlanner(o, [](const std::string& line) {
      std::fprintf(stderr, "%s\n", line.c_str());
      std::fflush(stderr);
    });
    std::printf(
        "model %s (%s, %lld parameters): best epoch %d of %zu, val loss %.4f, stop %s\n"
        "train %d episodes / %d scenes, validation %d / %d; %.1f s training, %.1f s loading\n"
        "checkpoint %s, curve %s\n",
        r.model_path.c_str(), o.encoder.c_str(), static_cast<long long>(r.parameters), r.best_epoch,
        r.history.size(), r.best_val_loss, r.stop_reason.c_str(), r.train_episodes, r.train_scenes,
        r.val_episodes, r.val_scenes, r.train_seconds, r.load_seconds, r.checkpoint_path.c_str(),
        r.curve_path.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mqa train planner: %s\n", e.what());
    return 2;
  }
  return 0;
}

}  // namespace mqa::cli
