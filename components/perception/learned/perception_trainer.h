#pragma once
// Training of the RGB-D segmenter (`mqa train perception`). No torch type here;
// the implementation is the only torch translation unit of training.
//
// Data: labelled frames (frame_dataset.h), split by scene into train and
// validation (SplitByScene with the seed). Targets per frame, after a seeded
// augmentation (rotation by a multiple of 90 degrees, mirror, brightness/contrast,
// depth noise) of the image, depth and id image together:
//   semantic class per pixel (category index + 1, 0 = background);
//   centre heatmap at the instance maps' resolution (1/2 for model version 3, the
//     default; full for version 4): a Gaussian (sigma 4 full-resolution pixels) at the
//     centroid of each instance's visible pixels (instances of >= 8 px);
//   offsets from each instance pixel to its centroid; visible fraction per pixel.
// Loss = hardest-30 % pixel cross-entropy (optionally weighted for small instances) + 200 x centre
// MSE + offset L1 (on instance pixels, in units of 8 px) + visible-fraction L1 (instance pixels).
// AdamW (lr 2e-3, weight decay 1e-4), polynomial decay (power 0.9) over
// epochs x batches. The validation after each epoch reports its loss and the
// instance recall / precision at mask IoU >= 0.5 (recall over objects with truth
// visible fraction >= 0.5) with the default grouping.
//
// Checkpoints: OUT.ckpt/ (model, optimiser, state.json) after every epoch; a run
// with the same options and data resumes from it (epochs are the unit: the data
// order and augmentation of epoch e depend only on (seed, e)). The best model by
// validation (recall + precision; ties: the lower validation loss) is written to OUT, a curve to
// OUT.curve.png and the per-epoch history to OUT.history.json. Reproducibility: the same seed, data
// and thread count give the same weights; a different thread count may change the float summation
// order.
//
// Warm start (`init`): the weights (and batch-norm statistics) of an earlier model file replace
// the seeded initialisation, tensor by tensor of the same name and shape; its categories, frame
// size and width must be those of this run, and its version not newer (std::invalid_argument
// naming `--init` otherwise). A version-3 file starts a version-4 model: the new full-resolution
// instance refinement keeps its seeded start (its corrections zero); a 4-channel file starts a
// 5-channel (`relief`) model, its input convolutions widened with zero weights for the relief. The
// optimiser and the learning-rate schedule start afresh. The file's path and byte size are part
// of the checkpoint's fingerprint.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "components/perception/learned/frame_dataset.h"

namespace mqa::perception {

struct PerceptionTrainOptions {
  std::string out;  // the model file
  uint64_t seed = 1;
  int epochs = 20;
  double max_minutes = 0;  // 0 = no limit; else stop after the epoch that passes it
  int threads = 1;
  int batch = 8;
  double lr = 2e-3;
  double val_fraction = 0.08;
  int base_channels = 16;
  // The encoder's 1/8 stage width (its 1/16 stage twice it); 0: 4 x base_channels (segmenter.h).
  int deep_channels = 0;
  bool resume = true;
  std::string init;  // a model file to start from ("" = the seeded initialisation)
  bool augment = true;
  // 3 (the shipped weights' version) or 4 (instance maps at full resolution; tried, not shipped:
  // deploy/models/perception.md); segmenter_io.h, segmenter_net.h.
  int model_version = 3;
  // Small instances weigh up to this much more in the centre and offset losses
  // (sqrt(1000 px / visible area), clamped to [1, this]); 1: every pixel alike, as before.
  double small_instance_weight = 1;
  // Small instances' pixels weigh up to this much more in the semantic cross-entropy (the same
  // sqrt(1000 px / area) rule, applied before the hardest 30 % are chosen); 1: as before.
  double small_semantic_weight = 1;
  // A fifth input channel, the local relief (segmenter_input.h): a 3 mm key on a book stands
  // out of it where the height channel barely shows it. With `init` a 4-channel file starts the
  // model, the relief's input weights at zero.
  bool relief = false;
  int log_every_batches = 20;
};

struct EpochRecord {
  int epoch = 0;
  double train_loss = 0, val_loss = 0;
  double val_recall = 0, val_precision = 0;
  double seconds = 0;  // wall time of the run so far (not canonical)
};

struct PerceptionTrainReport {
  std::vector<EpochRecord> history;
  int train_frames = 0, val_frames = 0;
  int64_t parameters = 0;
  int best_epoch = -1;
  bool resumed = false;
  std::vector<std::string> categories;
};

// Throws std::invalid_argument for bad options or no training frames.
PerceptionTrainReport TrainPerception(const std::vector<LabelledFrame>& frames,
                                      const PerceptionTrainOptions& options, std::ostream& log);

}  // namespace mqa::perception
