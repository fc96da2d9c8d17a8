#pragma once
// `mqa train relations`: the pair scorer of relation mode `learned` (relations.h,
// relation_forest.h), trained on the candidate pairs of the frames of datasets made by
// `mqa dataset generate` (replayed by RunGraphEval with collect_relation_samples: the
// detections of a perception backend, the recorded depth, labels from the frames' 3-D
// truth). The threshold is the one of a grid (0.20, 0.22, ..., 0.80) that maximises the
// smaller of precision and recall of above/below on the validation datasets, scored as
// `mqa eval graph` scores one frame (a truth pair that is no candidate counts as missed);
// 0.5 without validation data.

#include <functional>
#include <string>
#include <vector>

#include "components/common/scene_graph/relation_forest.h"

namespace mqa::eval {

struct RelationTrainOptions {
  std::vector<std::string> data;  // training datasets
  std::vector<std::string> val;   // validation datasets (the threshold); may be empty
  // Whose detections the pairs are made of: ground-truth and / or learned (the detector on
  // the recorded frames, matched to the truth's instances); each dataset once per backend.
  std::vector<std::string> perception = {"ground-truth"};
  std::string model;  // learned perception's weights
  int threads = 1;    // learned perception's torch threads (the CLI also sizes dlib's pool)
  int limit = 0;      // episodes per dataset (0: all)
  // The categories of the one-hot features (default: the catalogue's, set by the caller).
  std::vector<std::string> categories;
  graph::RelationForestOptions forest;
  std::string out;         // the model file
  std::string curve_path;  // precision / recall by threshold, PNG ("": none)
  // Diagnostics: every training and validation row as TSV (split, label, the features by
  // name), "" for none.
  std::string samples_tsv;
};

struct ThresholdPoint {
  double threshold = 0, precision = 0, recall = 0;
};

struct RelationTrainReport {
  size_t train_rows = 0, train_positive = 0, val_rows = 0;
  int val_truth_outside = 0;          // validation truth pairs that were no candidate
  std::vector<ThresholdPoint> curve;  // validation (empty without)
  double threshold = 0.5;
  double data_seconds = 0, train_seconds = 0;
  int trees = 0;
  size_t nodes = 0;
};

// Above/below precision and recall of `scorer` at `threshold` on candidate rows (both orders
// of each pair next to each other, as CalcPairFeatures writes them), with `truth_outside`
// truth pairs that no row holds.
ThresholdPoint ScorePairs(const graph::RelationSamples& samples, const graph::PairScorer& scorer,
                          double threshold, int truth_outside);

// Throws std::invalid_argument naming the option (no --data, no --out, a bad dataset) and
// what RelationForest::Train throws.
RelationTrainReport TrainRelations(const RelationTrainOptions& options,
                                   const std::function<void(const std::string&)>& progress = {});

}  // namespace mqa::eval
