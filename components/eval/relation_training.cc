#include "components/eval/relation_training.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "components/common/plot/line_chart.h"
#include "components/eval/graph_eval.h"

namespace mqa::eval {

namespace {

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// The candidate pairs of every frame of `dirs`.
graph::RelationSamples Collect(const std::vector<std::string>& dirs,
                               const RelationTrainOptions& options, int* truth_outside,
                               const std::function<void(const std::string&)>& progress) {
  graph::RelationSamples all;
  all.categories = options.categories;
  for (const std::string& backend : options.perception) {
    for (const std::string& dir : dirs) {
      GraphEvalOptions g;
      g.perception = backend;
      g.model = options.model;
      g.threads = options.threads;
      g.limit = options.limit;
      g.collect_relation_samples = true;
      g.relation_categories = options.categories;
      GraphEvalReport r = RunGraphEval(dir, g, [&](int done, int total) {
        if (progress && (done % 50 == 0 || done == total)) {
          progress(dir + " (" + backend + "): " + std::to_string(done) + "/" +
                   std::to_string(total) + " episodes");
        }
      });
      all.features.insert(all.features.end(), r.relation_samples.features.begin(),
                          r.relation_samples.features.end());
      all.labels.insert(all.labels.end(), r.relation_samples.labels.begin(),
                        r.relation_samples.labels.end());
      *truth_outside += r.relation_truth_outside;
    }
  }
  return all;
}

// The rows of both sets as TSV (diagnostics).
void WriteSamplesTsv(const std::string& path, const graph::RelationSamples& train,
                     const graph::RelationSamples& val) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write the samples");
  out << "split\tlabel";
  for (const std::string& n : graph::PairFeatureNames()) out << '\t' << n;
  for (const std::string& c : train.categories) out << "\ta_" << c;
  for (const std::string& c : train.categories) out << "\tb_" << c;
  out << '\n';
  const size_t cols = static_cast<size_t>(train.columns());
  for (const auto* set : {&train, &val}) {
    for (size_t r = 0; r < set->rows(); ++r) {
      out << (set == &train ? "train" : "val") << '\t' << set->labels[r];
      for (size_t c = 0; c < cols; ++c) out << '\t' << set->features[r * cols + c];
      out << '\n';
    }
  }
}

}  // namespace

namespace {

// The scorer's score of every row (each pair's two orders are adjacent rows).
std::vector<double> RowScores(const graph::RelationSamples& samples,
                              const graph::PairScorer& scorer) {
  const size_t cols = static_cast<size_t>(samples.columns());
  std::vector<double> scores(samples.rows());
  for (size_t r = 0; r < samples.rows(); ++r) scores[r] = scorer.Score(&samples.features[r * cols]);
  return scores;
}

ThresholdPoint ScoredPairsAt(const graph::RelationSamples& samples,
                             const std::vector<double>& scores, double threshold,
                             int truth_outside) {
  int tp = 0, predicted = 0, truth = truth_outside;
  for (size_t r = 0; r + 1 < samples.rows(); r += 2) {
    truth += (samples.labels[r] > 0) + (samples.labels[r + 1] > 0);
    // As CalcFrameRelations decides.
    const int upper = graph::LearnedStack(scores[r], scores[r + 1], threshold);
    if (upper < 0) continue;
    ++predicted;
    tp += samples.labels[r + static_cast<size_t>(upper)] > 0;
  }
  ThresholdPoint p;
  p.threshold = threshold;
  p.precision = predicted > 0 ? static_cast<double>(tp) / predicted : 0.0;
  p.recall = truth > 0 ? static_cast<double>(tp) / truth : 0.0;
  return p;
}

}  // namespace

ThresholdPoint ScorePairs(const graph::RelationSamples& samples, const graph::PairScorer& scorer,
                          double threshold, int truth_outside) {
  return ScoredPairsAt(samples, RowScores(samples, scorer), threshold, truth_outside);
}

RelationTrainReport TrainRelations(const RelationTrainOptions& options,
                                   const std::function<void(const std::string&)>& progress) {
  if (options.data.empty()) throw std::invalid_argument("--data: no training dataset");
  if (options.out.empty()) throw std::invalid_argument("--out: no model file");
  if (options.categories.empty()) throw std::invalid_argument("categories: none given");
  if (options.perception.empty()) throw std::invalid_argument("--perception: no backend");
  RelationTrainReport report;
  // The training pairs.
  const auto t0 = std::chrono::steady_clock::now();
  int train_outside = 0;
  const graph::RelationSamples train = Collect(options.data, options, &train_outside, progress);
  report.train_rows = train.rows();
  report.train_positive =
      static_cast<size_t>(std::count(train.labels.begin(), train.labels.end(), 1.0f));
  int val_outside = 0;
  const graph::RelationSamples val = options.val.empty()
                                         ? graph::RelationSamples{options.categories, {}, {}}
                                         : Collect(options.val, options, &val_outside, progress);
  report.val_rows = val.rows();
  report.val_truth_outside = val_outside;
  report.data_seconds = Seconds(t0);
  if (!options.samples_tsv.empty()) WriteSamplesTsv(options.samples_tsv, train, val);
  if (progress) {
    progress("pairs: " + std::to_string(report.train_rows) + " training rows (" +
             std::to_string(report.train_positive) + " stacked), " +
             std::to_string(report.val_rows) + " validation rows; training " +
             std::to_string(options.forest.trees) + " trees");
  }
  // The forest.
  const auto t1 = std::chrono::steady_clock::now();
  nlohmann::json how = {{"data", options.data},
                        {"val", options.val},
                        {"perception", options.perception},
                        {"limit", options.limit},
                        {"trees", options.forest.trees},
                        {"min_samples_per_leaf", options.forest.min_samples_per_leaf},
                        {"feature_fraction", options.forest.feature_fraction},
                        {"seed", options.forest.seed},
                        {"train_rows", report.train_rows},
                        {"train_positive", report.train_positive}};
  graph::RelationForest forest = graph::RelationForest::Train(train, options.forest, how.dump());
  report.train_seconds = Seconds(t1);
  report.trees = forest.trees();
  report.nodes = forest.nodes();
  // The threshold on validation: the best smaller of precision and recall.
  if (val.rows() > 0) {
    double best = -1;
    const std::vector<double> scores = RowScores(val, forest);  // once, for every threshold
    for (int k = 0; k <= 30; ++k) {
      const ThresholdPoint p = ScoredPairsAt(val, scores, 0.2 + 0.02 * k, val_outside);
      report.curve.push_back(p);
      if (std::min(p.precision, p.recall) > best) {
        best = std::min(p.precision, p.recall);
        report.threshold = p.threshold;
      }
    }
  } else {
    report.threshold = options.forest.threshold;
  }
  forest.set_threshold(report.threshold);
  forest.Save(options.out);
  if (!options.curve_path.empty() && !report.curve.empty()) {
    plot::LineChart c{"relation model: validation above/below by threshold", "threshold", {}};
    plot::Series p{"precision", {}, {}, true}, r{"recall", {}, {}, true};
    for (const ThresholdPoint& q : report.curve) {
      p.x.push_back(q.threshold);
      p.y.push_back(q.precision);
      r.x.push_back(q.threshold);
      r.y.push_back(q.recall);
    }
    c.series = {p, r};
    plot::WriteLineChart(c, options.curve_path);
  }
  return report;
}

}  // namespace mqa::eval
