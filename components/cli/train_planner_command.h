#pragma once
// `mqa train planner --data DIR[,DIR...] --encoder gru|lstm|rnn|transformer --seed S
//   --out MODEL [--epochs N] [--minutes M] [--threads T] [--batch-size B] [--lr LR]
//   [--patience P] [--val-fraction F] [--no-augment] [--no-resume]`:
// imitation training of the learned planner (components/planner/learned/planner_trainer.h).
// Progress lines on stderr; MODEL (best weights), MODEL.ckpt (resumable), MODEL_STEM.curve.png.
// Exit 0 on success, 2 on bad usage or unreadable data.

#include <string>
#include <vector>

namespace mqa::cli {

// args: what follows `train planner`.
int RunTrainPlannerCommand(const std::vector<std::string>& args);

}  // namespace mqa::cli
