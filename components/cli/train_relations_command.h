#pragma once
// `mqa train relations --data DIR[,DIR...] [--val DIR[,DIR...]] --seed S --out MODEL
//   [--trees N] [--min-leaf N] [--perception ground-truth|learned] [--limit N]`:
// the random forest of relation mode `learned` (components/eval/relation_training.h) on the
// candidate pairs of datasets' frames. Progress on stderr; MODEL and MODEL_STEM.curve.png
// (validation precision / recall by threshold). Exit 0 on success, 2 on bad usage or data.

#include <string>
#include <vector>

namespace mqa::cli {

// args: what follows `train relations`.
int RunTrainRelationsCommand(const std::vector<std::string>& args);

}  // namespace mqa::cli
