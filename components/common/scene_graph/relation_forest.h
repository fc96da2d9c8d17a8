#pragma once
// The pair scorer of relation mode `learned` (relations.h): a random forest of regression
// trees (dlib's random_forest_regression_trainer, Debian libdlib-dev) over the pair
// features, its output the share of training pairs in the leaves that were stacked (the
// first over the second by the truth's 3-D relations). Trained by `mqa train relations`
// (components/eval/relation_training.h) on simulated frames; no truth at run time.
//
// File (dlib serialization, version 1): "mqa-relation-forest", the format version, the
// pair-feature version (relations.h kPairFeatureVersion), the category list, the features per
// row (PairFeatureCount of the categories, checked against this build), the threshold,
// a JSON text of how it was trained, then the forest. Loading checks each of them and names
// the file and what is wrong.

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "components/common/scene_graph/relations.h"

namespace mqa::graph {

// Training pairs: rows of PairFeatureCount(categories.size()) features, a label each
// (1: the first lies over the second, 0: not).
struct RelationSamples {
  std::vector<std::string> categories;
  std::vector<float> features;  // row-major
  std::vector<float> labels;
  size_t rows() const { return labels.size(); }
  int columns() const { return PairFeatureCount(categories.size()); }
};

struct RelationForestOptions {
  int trees = 40;
  int min_samples_per_leaf = 20;
  double feature_fraction = 1.0 / 3.0;  // features tried per split
  uint64_t seed = 1;
  double threshold = 0.5;
};

class RelationForest final : public PairScorer {
 public:
  RelationForest();
  ~RelationForest() override;
  RelationForest(RelationForest&&) noexcept;
  RelationForest& operator=(RelationForest&&) noexcept;

  // Trains on `samples` (throws std::invalid_argument naming the field: no rows, a row
  // count that does not match, a label other than 0 or 1, a non-finite feature, trees or
  // leaf size < 1, a feature fraction outside (0, 1], a threshold outside [0, 1]). The trees
  // are built on every core (dlib's thread pool); each tree draws from its own seeded
  // generator, so the forest does not depend on the thread count.
  static RelationForest Train(const RelationSamples& samples, const RelationForestOptions& options,
                              const std::string& training_json = "{}");
  // Throws std::runtime_error naming `path`: missing, corrupt, another format or feature
  // version.
  static RelationForest Load(const std::string& path);
  static std::shared_ptr<const RelationForest> LoadShared(const std::string& path);
  void Save(const std::string& path) const;  // throws std::runtime_error naming the path

  const std::vector<std::string>& categories() const override { return categories_; }
  double threshold() const override { return threshold_; }
  void set_threshold(double t);  // throws std::invalid_argument outside [0, 1]
  double Score(const float* features) const override;
  int trees() const;
  size_t nodes() const;  // interior nodes and leaves of all trees
  const std::string& training_json() const { return training_json_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<std::string> categories_;
  double threshold_ = 0.5;
  std::string training_json_ = "{}";
};

// Sets options->mode from `mode` (paper | mask | learned) and, for learned, loads the forest
// at `model_path` as the scorer (throws what ParseRelationMode and Load throw).
void UseRelationMode(std::string_view mode, const std::string& model_path,
                     RelationOptions* options);

}  // namespace mqa::graph
