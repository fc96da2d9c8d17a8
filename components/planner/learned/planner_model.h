#pragma once
// The paper's imitation learner for pushing (Deng et al., Manipulation Module), in libtorch,
// behind a torch-free interface (torch/torch.h stays in planner_model.cc).
//
// State at step t = [ image feature g(frame t) (a small CNN over the 4 x 56 x 56 RGB-D input,
// trained jointly, with coordinate channels) ; question encoding (word embedding + 2-layer
// LSTM over the question's tokens) ; embedding of the last action (x, y, direction; a start
// token at t = 0) ], projected to `hidden`; a sequence encoder over the states (gru | lstm |
// rnn | transformer with a causal mask: step t sees steps <= t only); a linear decoder with
// decoupled heads x (28), y (28) and direction (8 + stop = 9).
// Loss = 0.25 loss_x + 0.25 loss_y + 0.5 loss_o (cross entropies); loss_x and loss_y over the
// steps where the target pushes (a stop has no cell), loss_o over every step.
//
// The model file is a torch serialize archive holding "format" ("mqa-planner-model"),
// "meta" (this config as JSON: encoder, sizes, vocabulary) and "model" (the weights).

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "components/planner/learned/episode_reader.h"
#include "components/planner/learned/vocabulary.h"

namespace mqa::planner::learned {

inline const std::vector<std::string> kEncoderNames = {"gru", "lstm", "rnn", "transformer"};
// Throws std::invalid_argument "encoder: unknown 'X' (one of gru, lstm, rnn, transformer)".
void CheckEncoderName(const std::string& name);

inline constexpr double kLossWeightX = 0.25;
inline constexpr double kLossWeightY = 0.25;
inline constexpr double kLossWeightDirection = 0.5;
inline double CombinedLoss(double loss_x, double loss_y, double loss_o) {
  return kLossWeightX * loss_x + kLossWeightY * loss_y + kLossWeightDirection * loss_o;
}

struct PlannerModelConfig {
  std::string encoder = "gru";
  int image_size = 56;  // the image input is InputChannels() x image_size x image_size
  // 0: the frame only (the paper's input); kQuestionChannels: the frame and the question
  // channels (episode_reader.h: where the detector saw the question's objects).
  int question_channels = 0;
  int InputChannels() const { return kImageChannels + question_channels; }
  int image_dim = 128;    // CNN feature
  int word_dim = 32;      // word embedding
  int question_dim = 64;  // 2-layer LSTM hidden size
  int action_dim = 8;     // embedding of each part (x, y, direction) of the last action
  int hidden = 128;       // sequence encoder width
  int transformer_layers = 2;
  int transformer_heads = 4;
  int max_steps = 32;  // positions of the transformer
  Vocabulary vocabulary;
};
std::string ConfigToJson(const PlannerModelConfig& config);
// Throws std::invalid_argument naming the field.
PlannerModelConfig ConfigFromJson(const std::string& json);

// One episode as the learner sees it, teacher-forced: frames[t] is the image input of step t
// (FrameFeatures), actions[t] the oracle's action after frame t (the target of step t and the
// last-action input of step t + 1).
struct PlannerSample {
  std::vector<int> tokens;
  std::vector<std::vector<float>> frames;
  std::vector<PlannerAction> actions;
};

// Logits of one step.
struct StepPrediction {
  std::array<float, kGridCells> x{};
  std::array<float, kGridCells> y{};
  std::array<float, kDirectionClasses> direction{};  // class kStopClass = stop
  int BestX() const;
  int BestY() const;
  int BestDirection() const;  // argmax over the eight directions (stop left out)
  bool Stop() const;          // the nine-way argmax is the stop class
  PlannerAction Best() const;
};

struct LossParts {
  double total = 0, x = 0, y = 0, direction = 0;
};

struct TrainHyper {
  double learning_rate = 1e-3;
  // x and y targets: one-hot (0), or a Gaussian over the neighbouring cells with this standard
  // deviation in cells (a near miss costs less than a far one; still a cross entropy).
  double cell_sigma = 0;
  double weight_decay = 1e-5;
  // Weight of the stop class in the direction loss (1: the paper's loss). Below 1 a push
  // costs less to predict than a stop: most oracle steps are stops (an episode ends with one,
  // most need no push), and a model trained at 1 learns to stop at once.
  double stop_weight = 1.0;
};

class PlannerModel {
 public:
  // Fresh weights from `seed` (torch's generator is seeded with it).
  PlannerModel(const PlannerModelConfig& config, uint64_t seed);
  ~PlannerModel();
  PlannerModel(PlannerModel&&) noexcept;
  PlannerModel& operator=(PlannerModel&&) noexcept;

  // Throws std::runtime_error naming the file when it is missing or not a planner model.
  static PlannerModel Load(const std::string& path);
  void Save(const std::string& path) const;  // via a temp file and a rename

  const PlannerModelConfig& config() const;
  int64_t ParameterCount() const;

  // Teacher-forced logits of every step. Throws std::invalid_argument for a malformed sample.
  std::vector<StepPrediction> Predict(const PlannerSample& sample) const;
  std::vector<std::vector<StepPrediction>> PredictBatch(
      const std::vector<const PlannerSample*>& batch) const;
  LossParts Loss(const std::vector<const PlannerSample*>& batch, double cell_sigma = 0,
                 double stop_weight = 1.0) const;
  // One Adam step on the batch; returns the loss before the step.
  LossParts TrainStep(const std::vector<const PlannerSample*>& batch, const TrainHyper& hyper);

  // Model, optimiser and the trainer's own state (opaque text) in one archive.
  void SaveCheckpoint(const std::string& path, const std::string& trainer_state) const;
  static PlannerModel LoadCheckpoint(const std::string& path, std::string* trainer_state);

  struct Impl;
  Impl& impl() const { return *impl_; }

 private:
  PlannerModel() = default;
  std::unique_ptr<Impl> impl_;
};

// Online planning, one frame at a time: Step(frame t) gives step t's logits from the frames
// and actions so far; Commit(action) records the action taken after it (the next step's
// last-action input). The image features of earlier frames are kept, not recomputed.
class PlannerSession {
 public:
  PlannerSession(const PlannerModel& model, const std::string& question_text);
  ~PlannerSession();
  StepPrediction Step(const std::vector<float>& frame);
  void Commit(const PlannerAction& taken);
  int steps() const;

 private:
  struct State;
  const PlannerModel* model_;
  std::unique_ptr<State> state_;
};

}  // namespace mqa::planner::learned
