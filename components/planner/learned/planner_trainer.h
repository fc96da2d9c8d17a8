#pragma once
// Training of the learned planner by imitation of the dataset's oracle (mqa train planner).
//
// Validation split by scene (every question of a scene on one side), deterministic from the
// seed; Adam over shuffled mini-batches (order from the seed and the epoch); random
// horizontal/vertical flips of the frames with the actions mirrored to match (from the seed,
// the epoch and the episode; and the mirror about the diagonal, so every symmetry of the
// square bin); early stopping on the validation loss; the best model written to
// MODEL, MODEL.ckpt after every epoch (a killed run started again with the same command
// resumes from it and continues the same sequence), a training curve MODEL_STEM.curve.png.
// With a fixed thread count and --epochs (no --minutes cut) a seed gives the same model.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "components/planner/learned/episode_reader.h"
#include "components/planner/learned/planner_model.h"

namespace mqa::planner::learned {

struct TrainPlannerOptions {
  std::vector<std::string> data_dirs;
  std::string encoder = "gru";
  uint64_t seed = 0;
  std::string out;     // MODEL
  int epochs = 200;    // at most
  double minutes = 0;  // training-time budget, summed over resumed runs (0: none)
  int threads = 1;
  int batch_size = 16;
  double learning_rate = 1e-3;
  double weight_decay = 1e-5;
  double cell_sigma = 0;     // TrainHyper::cell_sigma (0: the paper's one-hot targets)
  double stop_weight = 1.0;  // TrainHyper::stop_weight (1: the paper's loss)
  double val_fraction = 0.1;
  int patience = 25;  // epochs without a better validation loss before stopping
  bool augment = true;
  bool augment_transpose = true;  // with augment: the diagonal mirror too (8 symmetries, not 4)
  bool resume = true;             // continue from MODEL.ckpt when it exists
  PlannerModelConfig model;       // sizes; encoder and vocabulary are filled in
};

struct EpochRecord {
  int epoch = 0;  // 1-based
  double train_loss = 0, val_loss = 0, val_dis_e = 0, val_a_e = 0, val_stop_accuracy = 0;
  double elapsed_s = 0;  // training time so far
};

struct TrainPlannerReport {
  std::vector<EpochRecord> history;
  int best_epoch = 0;
  double best_val_loss = 0;
  int train_episodes = 0, val_episodes = 0, train_scenes = 0, val_scenes = 0;
  int train_steps = 0;
  double train_seconds = 0;  // training time, all runs together (loading excluded)
  double load_seconds = 0;   // this run's loading of the frames
  bool resumed = false;
  bool already_finished = false;
  std::string stop_reason;  // epochs | patience | minutes
  std::string model_path, checkpoint_path, curve_path;
  int64_t parameters = 0;
};

struct SceneSplit {
  std::vector<int> train, val;  // episode indices, ascending
  int train_scenes = 0, val_scenes = 0;
};
// At least one validation scene when there are two or more scenes; throws
// std::invalid_argument for a fraction outside [0, 0.9].
SceneSplit SplitByScene(const std::vector<PlannerEpisode>& episodes, double val_fraction,
                        uint64_t seed);

// The sample mirrored left-right (u -> 223 - u) and/or top-bottom, actions to match.
PlannerSample FlipSample(const PlannerSample& sample, bool horizontal, bool vertical,
                         int image_size);
// The sample mirrored about the main diagonal (u <-> v), actions to match. With the two flips
// it gives all eight symmetries of the square.
PlannerSample TransposeSample(const PlannerSample& sample, int image_size);

std::string CheckpointPath(const std::string& model_path);  // MODEL.ckpt
std::string CurvePath(const std::string& model_path);       // MODEL without .pt + .curve.png

// Throws std::invalid_argument for bad options (naming the flag) or an empty dataset,
// std::runtime_error for unreadable files.
TrainPlannerReport TrainPlanner(const TrainPlannerOptions& options,
                                const std::function<void(const std::string&)>& log = {});

// Draws the curve (train and validation loss; validation dis_e and a_e) into a PNG.
void WriteTrainingCurve(const std::vector<EpochRecord>& history, const std::string& title,
                        const std::string& path);

}  // namespace mqa::planner::learned
