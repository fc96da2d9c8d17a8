#include "components/common/scene_graph/relation_forest.h"

#include <dlib/random_forest.h>
#include <dlib/serialize.h>

#include <cmath>
#include <fstream>
#include <stdexcept>

namespace mqa::graph {

namespace {
constexpr const char* kMagic = "mqa-relation-forest";
constexpr int kFormatVersion = 1;
using Sample = dlib::matrix<double, 0, 1>;
using Forest = dlib::random_forest_regression_function<dlib::dense_feature_extractor>;
}  // namespace

struct RelationForest::Impl {
  Forest forest;
  int columns = 0;
};

RelationForest::RelationForest() : impl_(std::make_unique<Impl>()) {}
RelationForest::~RelationForest() = default;
RelationForest::RelationForest(RelationForest&&) noexcept = default;
RelationForest& RelationForest::operator=(RelationForest&&) noexcept = default;

void RelationForest::set_threshold(double t) {
  if (!(t >= 0 && t <= 1)) throw std::invalid_argument("threshold: must be in [0, 1]");
  threshold_ = t;
}

RelationForest RelationForest::Train(const RelationSamples& samples,
                                     const RelationForestOptions& options,
                                     const std::string& training_json) {
  // Check the samples and the options, naming what is wrong.
  const size_t cols = static_cast<size_t>(samples.columns());
  if (samples.rows() == 0) throw std::invalid_argument("samples: no training pairs");
  if (samples.features.size() != samples.rows() * cols) {
    throw std::invalid_argument("samples.features: " + std::to_string(samples.features.size()) +
                                " values for " + std::to_string(samples.rows()) + " rows of " +
                                std::to_string(cols));
  }
  for (size_t r = 0; r < samples.rows(); ++r) {
    if (samples.labels[r] != 0.0f && samples.labels[r] != 1.0f) {
      throw std::invalid_argument("samples.labels[" + std::to_string(r) + "]: must be 0 or 1");
    }
  }
  for (size_t k = 0; k < samples.features.size(); ++k) {
    if (!std::isfinite(samples.features[k])) {
      throw std::invalid_argument("samples.features: row " + std::to_string(k / cols) + " column " +
                                  std::to_string(k % cols) + " is not finite");
    }
  }
  if (options.trees < 1) throw std::invalid_argument("trees: must be >= 1");
  if (options.min_samples_per_leaf < 1) {
    throw std::invalid_argument("min_samples_per_leaf: must be >= 1");
  }
  if (!(options.feature_fraction > 0 && options.feature_fraction <= 1)) {
    throw std::invalid_argument("feature_fraction: must be in (0, 1]");
  }
  RelationForest out;
  out.set_threshold(options.threshold);
  out.categories_ = samples.categories;
  out.training_json_ = training_json;
  out.impl_->columns = static_cast<int>(cols);
  // dlib's dense samples.
  std::vector<Sample> x(samples.rows());
  std::vector<double> y(samples.rows());
  for (size_t r = 0; r < samples.rows(); ++r) {
    x[r].set_size(static_cast<long>(cols));
    for (size_t c = 0; c < cols; ++c) x[r](static_cast<long>(c)) = samples.features[r * cols + c];
    y[r] = samples.labels[r];
  }
  dlib::random_forest_regression_trainer<dlib::dense_feature_extractor> trainer;
  trainer.set_num_trees(static_cast<size_t>(options.trees));
  trainer.set_min_samples_per_leaf(static_cast<size_t>(options.min_samples_per_leaf));
  trainer.set_feature_subsampling_fraction(options.feature_fraction);
  trainer.set_seed("mqa-relations-" + std::to_string(options.seed));
  out.impl_->forest = trainer.train(x, y);
  return out;
}

double RelationForest::Score(const float* features) const {
  // One sample buffer per thread, sized once.
  thread_local Sample x;
  if (x.size() != impl_->columns) x.set_size(impl_->columns);
  for (long c = 0; c < impl_->columns; ++c) x(c) = features[c];
  return impl_->forest(x);
}

int RelationForest::trees() const { return static_cast<int>(impl_->forest.get_num_trees()); }

size_t RelationForest::nodes() const {
  size_t total = 0;
  for (const auto& t : impl_->forest.get_internal_tree_nodes()) total += t.size();
  for (const auto& l : impl_->forest.get_tree_leaves()) total += l.size();
  return total;
}

void RelationForest::Save(const std::string& path) const {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot write the relation model");
  dlib::serialize(std::string(kMagic), out);
  dlib::serialize(kFormatVersion, out);
  dlib::serialize(kPairFeatureVersion, out);
  dlib::serialize(categories_, out);
  dlib::serialize(impl_->columns, out);
  dlib::serialize(threshold_, out);
  dlib::serialize(training_json_, out);
  serialize(impl_->forest, out);  // a hidden friend: found by ADL only
  if (!out) throw std::runtime_error(path + ": write failed");
}

RelationForest RelationForest::Load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read the relation model (missing?)");
  RelationForest out;
  try {
    std::string magic;
    dlib::deserialize(magic, in);
    if (magic != kMagic) throw std::runtime_error("not an mqa relation model");
    int format = 0, features = 0;
    dlib::deserialize(format, in);
    if (format != kFormatVersion) {
      throw std::runtime_error("format version " + std::to_string(format) + ", this build reads " +
                               std::to_string(kFormatVersion));
    }
    dlib::deserialize(features, in);
    if (features != kPairFeatureVersion) {
      throw std::runtime_error("pair-feature version " + std::to_string(features) +
                               ", this build computes " + std::to_string(kPairFeatureVersion) +
                               " (retrain with mqa train relations)");
    }
    dlib::deserialize(out.categories_, in);
    int columns = 0;
    dlib::deserialize(columns, in);
    if (columns != PairFeatureCount(out.categories_.size())) {
      throw std::runtime_error("rows of " + std::to_string(columns) + " features, this build " +
                               "computes " +
                               std::to_string(PairFeatureCount(out.categories_.size())) +
                               " (retrain with mqa train relations)");
    }
    double threshold = 0;
    dlib::deserialize(threshold, in);
    out.set_threshold(threshold);
    dlib::deserialize(out.training_json_, in);
    deserialize(out.impl_->forest, in);  // a hidden friend: found by ADL only
  } catch (const dlib::serialization_error& e) {
    throw std::runtime_error(path + ": corrupt relation model (" + std::string(e.what()) + ")");
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  out.impl_->columns = PairFeatureCount(out.categories_.size());
  if (out.impl_->forest.get_num_trees() == 0) {
    throw std::runtime_error(path + ": corrupt relation model (no trees)");
  }
  // Every split must name a feature of the row.
  for (const auto& tree : out.impl_->forest.get_internal_tree_nodes()) {
    for (const auto& node : tree) {
      if (node.split_feature >= static_cast<uint32_t>(out.impl_->columns)) {
        throw std::runtime_error(path + ": corrupt relation model (a split on feature " +
                                 std::to_string(node.split_feature) + " of " +
                                 std::to_string(out.impl_->columns) + ")");
      }
    }
  }
  return out;
}

std::shared_ptr<const RelationForest> RelationForest::LoadShared(const std::string& path) {
  return std::make_shared<const RelationForest>(Load(path));
}

void UseRelationMode(std::string_view mode, const std::string& model_path,
                     RelationOptions* options) {
  options->mode = ParseRelationMode(mode);
  options->scorer =
      options->mode == RelationMode::kLearned ? RelationForest::LoadShared(model_path) : nullptr;
}

}  // namespace mqa::graph
