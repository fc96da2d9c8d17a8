#include "components/cli/train_relations_command.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>

#include "components/cli/cli11_parse.h"
#include "components/common/catalogue/catalogue.h"
#include "components/eval/relation_training.h"

namespace mqa::cli {

int RunTrainRelationsCommand(const std::vector<std::string>& args) {
  CLI::App app{"mqa train relations: the pair forest of relation mode `learned`",
               "mqa train relations"};
  eval::RelationTrainOptions o;
  app.add_option("--data", o.data, "training dataset directories (comma-separated or repeated)")
      ->required()
      ->delimiter(',');
  app.add_option("--val", o.val, "validation datasets: the threshold is chosen on them")
      ->delimiter(',');
  app.add_option("--seed", o.forest.seed, "seed of the trees' bootstraps and splits")->required();
  app.add_option("--out", o.out, "model file (the curve goes beside it)")->required();
  app.add_option("--trees", o.forest.trees, "trees of the forest")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  app.add_option("--min-leaf", o.forest.min_samples_per_leaf, "least training pairs per leaf")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option("--perception", o.perception,
                 "whose detections the pairs are made of (comma-separated: both)")
      ->delimiter(',')
      ->check(CLI::IsMember({"ground-truth", "learned"}))
      ->capture_default_str();
  app.add_option("--model", o.model, "learned perception: the weights");
  app.add_option("--threads", o.threads,
                 "threads of learned perception (torch) and of growing the trees (dlib's pool; "
                 "each tree has its own seed, so the forest does not change with it)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_option("--limit", o.limit, "at most this many episodes per dataset (0: all)")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
  app.add_option("--samples-tsv", o.samples_tsv,
                 "diagnostics: every training and validation pair as TSV (label, features)");
  if (const auto rc = ParseCommandLine(app, args)) return *rc;
  // dlib's global thread pool reads its size once, when the first tree is grown.
  setenv("DLIB_NUM_THREADS", std::to_string(o.threads).c_str(), 1);
  try {
    const sim::Catalogue catalogue = sim::Catalogue::LoadFile(sim::DefaultCataloguePath());
    for (const auto& c : catalogue.categories()) {
      o.categories.push_back(c.name);
    }
    const std::filesystem::path out(o.out);
    o.curve_path = (out.parent_path() / (out.stem().string() + ".curve.png")).string();
    const eval::RelationTrainReport r = eval::TrainRelations(o, [](const std::string& line) {
      std::fprintf(stderr, "%s\n", line.c_str());
      std::fflush(stderr);
    });
    std::printf("threshold | val precision | val recall\n");
    for (const eval::ThresholdPoint& p : r.curve) {
      std::printf("%.2f | %.4f | %.4f\n", p.threshold, p.precision, p.recall);
    }
    std::printf(
        "model %s: %d trees, %zu nodes, threshold %.2f; %zu training pairs (%zu stacked), %zu "
        "validation (%d truth pairs no candidate); %.1f s pairs, %.1f s training%s%s\n",
        o.out.c_str(), r.trees, r.nodes, r.threshold, r.train_rows, r.train_positive, r.val_rows,
        r.val_truth_outside, r.data_seconds, r.train_seconds, r.curve.empty() ? "" : "; curve ",
        r.curve.empty() ? "" : o.curve_path.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mqa train relations: %s\n", e.what());
    return 2;
  }
  return 0;
}

}  // namespace mqa::cli
