#include "components/cli/eval_command.h"

#include "components/cli/cli11_parse.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "components/cli/eval_planner_command.h"
#include "components/cli/qa_eval_over_dds.h"
#include "components/cli/shipped_relations.h"
#include "components/common/config/deploy_path.h"
#include "components/common/scene_graph/relation_forest.h"
#include "components/eval/graph_eval.h"
#include "components/eval/qa_eval.h"
#include "components/eval/results_report.h"

namespace mqa::cli {
namespace {

// Help of --keep-refuted, the same flag of eval qa, graph and all.
constexpr const char* kKeepRefutedHelp =
    "keep detections a later frame refutes (the graph store's drop_refuted: false)";

// --learned-stop of eval qa and all: who stops the learned planner (their defaults differ).
CLI::Option* AddLearnedStopOption(CLI::App* app, std::string& value) {
  return app
      ->add_option("--learned-stop", value,
                   "who stops the learned planner: model (its stop class, the paper's) or graph "
                   "(the graph planner's evidence rule on the estimated graph; the shipped "
                   "planner.learned_stop)")
      ->check(CLI::IsMember(planner::learned::kStopRuleNames))
      ->capture_default_str();
}

// --relation-model of eval qa, graph and all.
constexpr const char* kRelationModelHelp =
    "relations learned: the forest (default deploy/models/relations.forest)";
const std::string kRelationThresholdHelp =
    "relations learned: stacked when the forest's score reaches this (default " +
    graph::ThresholdText(kShippedRelationThreshold) +
    ", the graph store's as shipped; negative, e.g. -1: the forest file's own)";

}  // namespace

int RunEvalCommand(const std::vector<std::string>& args) {
  if (!args.empty() && args[0] == "planner")  // the learned planner (eval_planner_command.h)
    return RunEvalPlannerCommand(std::vector<std::string>(args.begin() + 1, args.end()));
  CLI::App app{"mqa eval: evaluation of the system's cores in one process", "mqa eval"};
  app.require_subcommand(1);
  CLI::App* qa = app.add_subcommand("qa", "closed-loop question answering over a dataset split");
  std::string data, json_path, alignment = "tracked", relations = kShippedRelations;
  eval::QaEvalOptions o;
  o.graph.relations.learned_threshold = kShippedRelationThreshold;
  bool quiet = false;
  qa->add_option("--data", data, "dataset directory (mqa dataset generate)")->required();
  qa->add_option("--max-steps", o.max_steps, "push budget per question")->check(CLI::Range(0, 100));
  qa->add_option("--perception", o.perception, "perception backend")
      ->check(CLI::IsMember({"ground-truth", "learned"}));
  qa->add_option("--model", o.model,
                 "learned perception: the model file (default deploy/models/perception.pt)");
  qa->add_option("--threads", o.threads, "learned perception and planner: torch threads")
      ->check(CLI::Range(1, 64));
  qa->add_option("--symmetries", o.symmetries,
                 "learned perception: test-time views of each frame averaged, 1, 2, 4 or 8 (0: "
                 "the model's)")
      ->check(CLI::IsMember({0, 1, 2, 4, 8}));
  qa->add_option("--planner", o.planner,
                 "planner: graph, oracle (reads the truth: a ceiling), none, or a learned "
                 "encoder")
      ->check(CLI::IsMember({"graph", "oracle", "none", "gru", "lstm", "rnn", "transformer"}));
  qa->add_option("--planner-model", o.planner_model,
                 "learned planner: the model file (default deploy/models/planner_gru.pt)");
  std::string learned_stop = "model";
  AddLearnedStopOption(qa, learned_stop);
  std::string learned_push = "grid";
  qa->add_option("--learned-push", learned_push,
                 "learned planner: grid (any cell and direction, the paper's decoder) or objects "
                 "(the best of the push geometry's pushes of the detected objects)")
      ->check(CLI::IsMember(planner::learned::kPushChoiceNames))
      ->capture_default_str();
  qa->add_option("--alignment", alignment, "dynamic-graph alignment")
      ->check(CLI::IsMember({"paper", "tracked"}));
  std::string relation_model, graph_relation_model, all_relation_model;
  qa->add_option("--relation-model", relation_model, kRelationModelHelp);
  qa->add_option("--relation-threshold", o.graph.relations.learned_threshold,
                 kRelationThresholdHelp)
      ->check(CLI::Range(-1.0, 1.0));
  qa->add_option("--relations", relations, "relation rule of one frame")
      ->check(CLI::IsMember({"paper", "mask", "learned"}))
      ->capture_default_str();
  bool keep_refuted = false;
  qa->add_flag("--keep-refuted", keep_refuted, kKeepRefutedHelp);
  qa->add_option("--limit", o.limit, "at most this many episodes (0: all)")
      ->check(CLI::Range(0, 1000000));
  qa->add_option("--json", json_path, "write the report as JSON to this file");
  qa->add_option("--trace", o.trace_dir,
                 "write each episode's steps here: detections, the nodes they continue, the "
                 "truth's objects (JSON) and the graph over each frame (PNG)");
  qa->add_flag("--quiet", quiet, "no progress on stderr");
  bool over_dds = false;
  OverDdsOptions dds_options;
  CLI::Option* over_dds_flag = qa->add_flag(
      "--over-dds", over_dds,
      "through the components over DDS (perception and planner as launched), not in one process");
  qa->add_option("--launch", dds_options.launch,
                 "with --over-dds: start these components first (e.g. deploy/launch/local.yaml)")
      ->needs(over_dds_flag);
  qa->add_option("--timeout", dds_options.timeout_s,
                 "with --over-dds: seconds to wait for each reset and each answer")
      ->check(CLI::Range(1.0, 86400.0))
      ->needs(over_dds_flag);
  for (const char* in_process :
       {"--perception", "--model", "--planner", "--planner-model", "--learned-stop",
        "--learned-push", "--alignment", "--relations", "--relation-model", "--relation-threshold",
        "--keep-refuted", "--trace", "--symmetries", "--threads"}) {
    over_dds_flag->excludes(qa->get_option(in_process));
  }

  CLI::App* gr = app.add_subcommand(
      "graph", "the dynamic scene graph over a dataset's recorded frames against its truth");
  std::vector<std::string> graph_data;
  std::string graph_json, graph_alignment = "tracked", graph_relations = kShippedRelations;
  eval::GraphEvalOptions go;
  go.graph.relations.learned_threshold = kShippedRelationThreshold;
  gr->add_option("--data", graph_data, "dataset directory; repeat for easy and hard")->required();
  gr->add_option("--perception", go.perception, "perception backend")
      ->check(CLI::IsMember({"ground-truth", "learned"}));
  gr->add_option("--model", go.model,
                 "learned perception: the model file (default deploy/models/perception.pt)");
  gr->add_option("--threads", go.threads, "learned perception: torch threads")
      ->check(CLI::Range(1, 64));
  gr->add_option("--alignment", graph_alignment, "dynamic-graph alignment")
      ->check(CLI::IsMember({"paper", "tracked"}));
  gr->add_option("--relations", graph_relations, "relation rule of one frame")
      ->check(CLI::IsMember({"paper", "mask", "learned"}))
      ->capture_default_str();
  gr->add_option("--relation-model", graph_relation_model, kRelationModelHelp);
  gr->add_option("--relation-threshold", go.graph.relations.learned_threshold,
                 kRelationThresholdHelp)
      ->check(CLI::Range(-1.0, 1.0));
  gr->add_option("--mask-through-stack-px", go.graph.relations.through_stack_overlap_px,
                 "mask: box overlap (px) that relates A on C on B as A over B (0: off)")
      ->check(CLI::Range(0.0, 224.0 * 224.0))
      ->capture_default_str();
  bool graph_keep_refuted = false;
  gr->add_flag("--keep-refuted", graph_keep_refuted, kKeepRefutedHelp);
  gr->add_option("--limit", go.limit, "at most this many episodes per directory (0: all)")
      ->check(CLI::Range(0, 1000000));
  gr->add_option("--json", graph_json, "write every figure as JSON to this file");
  gr->add_option("--db", go.db_path, "also write every step's graph to this SQLite store");
  gr->add_flag("--quiet", quiet, "no progress on stderr");
  int graph_errors = 0;
  std::string graph_errors_tsv;
  gr->add_option("--errors", graph_errors,
                 "diagnostics: above/below errors by kind and the first N (fp, fn) with their "
                 "image evidence")
      ->check(CLI::Range(0, 1000000));
  gr->add_option("--errors-tsv", graph_errors_tsv, "diagnostics: every above/below error, TSV");
  std::string graph_pairs_tsv;
  gr->add_option("--pairs-tsv", graph_pairs_tsv,
                 "diagnostics: every touching or overlapping pair with its evidence and the "
                 "truth's word, TSV");
  gr->add_option("--scene-parity", go.scene_parity,
                 "only scenes whose index % 2 is this (two disjoint halves; -1: all)")
      ->check(CLI::Range(-1, 1));

  CLI::App* all = app.add_subcommand("all", "every QA table of the paper, into OUT.md and OUT/");
  eval::ResultsOptions ro;
  std::string all_relations = kShippedRelations, all_alignment = "tracked";
  ro.graph.relations.learned_threshold = kShippedRelationThreshold;
  all->add_option("--easy", ro.easy_dir, "easy test split");
  all->add_option("--hard", ro.hard_dir, "hard test split");
  all->add_option("--out", ro.out_dir, "output (docs/results: docs/results.md + docs/results/)")
      ->required();
  all->add_option("--limit", ro.limit, "episodes per run (0: all)")->check(CLI::Range(0, 1000000));
  bool no_learned = false;
  all->add_flag("--no-learned", no_learned, "skip the rows of the learned detector and planner");
  all->add_option("--model", ro.perception_model,
                  "learned perception: the model file (default deploy/models/perception.pt)");
  all->add_option("--planner-model", ro.planner_model,
                  "learned planner: the model file (default deploy/models/planner_gru.pt)");
  all->add_option("--threads", ro.threads, "torch threads of the learned parts")
      ->check(CLI::Range(1, 64));
  all->add_option("--relations", all_relations, "relation rule of one frame")
      ->check(CLI::IsMember({"paper", "mask", "learned"}))
      ->capture_default_str();
  all->add_option("--relation-model", all_relation_model, kRelationModelHelp);
  all->add_option("--relation-threshold", ro.graph.relations.learned_threshold,
                  kRelationThresholdHelp)
      ->check(CLI::Range(-1.0, 1.0));
  all->add_option("--alignment", all_alignment)->check(CLI::IsMember({"paper", "tracked"}));
  bool all_keep_refuted = false;
  all->add_flag("--keep-refuted", all_keep_refuted, kKeepRefutedHelp);
  std::string all_learned_stop = "graph";  // the GRU rows run as shipped
  AddLearnedStopOption(all, all_learned_stop);

  if (const auto rc = ParseCommandLine(app, args)) return *rc;
  if (gr->parsed()) {
    go.graph.alignment = graph_store::ParseAlignmentMode(graph_alignment);
    go.graph.drop_refuted = !graph_keep_refuted;
    go.collect_errors = graph_errors > 0 || !graph_errors_tsv.empty();
    go.collect_pairs = !graph_pairs_tsv.empty();
    try {
      graph::UseRelationMode(graph_relations, RelationModel(graph_relation_model),
                             &go.graph.relations);
      std::vector<eval::GraphEvalReport> reports;
      for (const std::string& dir : graph_data) {
        reports.push_back(eval::RunGraphEval(dir, go, [&](int done, int total) {
          if (!quiet)
            std::fprintf(stderr, "\r[eval graph] %s: %d/%d episodes", dir.c_str(), done, total);
        }));
        if (!quiet) std::fprintf(stderr, "\n");
      }
      std::printf("%s", eval::GraphEvalToMarkdown(reports).c_str());
      if (go.collect_errors) {
        std::vector<eval::RelationError> errors;
        for (const auto& r : reports) errors.insert(errors.end(), r.errors.begin(), r.errors.end());
        if (graph_errors > 0) {
          std::printf("\n%s", eval::RelationErrorsSummary(errors, graph_errors).c_str());
        }
        if (!graph_errors_tsv.empty()) {
          std::ofstream(graph_errors_tsv) << eval::RelationErrorsToTsv(errors);
          std::printf("errors: %s\n", graph_errors_tsv.c_str());
        }
      }
      if (go.collect_pairs) {
        std::ofstream pairs(graph_pairs_tsv);
        for (size_t r = 0; r < reports.size(); ++r) {
          const std::string& t = reports[r].pairs_tsv;
          pairs << (r == 0 ? t : t.substr(std::min(t.size(), t.find('\n') + 1)));
        }
        std::printf("pairs: %s\n", graph_pairs_tsv.c_str());
      }
      if (!graph_json.empty()) {
        std::ofstream(graph_json) << eval::GraphEvalToJson(reports) << "\n";
        std::printf("report: %s\n", graph_json.c_str());
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "mqa eval graph: %s\n", e.what());
      return 2;
    }
    return 0;
  }
  if (all->parsed()) {
    ro.learned = !no_learned;
    ro.graph.alignment = graph_store::ParseAlignmentMode(all_alignment);
    ro.graph.drop_refuted = !all_keep_refuted;
    ro.learned_stop = planner::learned::ParseStopRule(all_learned_stop);
    try {
      graph::UseRelationMode(all_relations, RelationModel(all_relation_model), &ro.graph.relations);
      ro.relation_model = all_relation_model;
      std::printf("%s", eval::RunAllEvaluations(ro).c_str());
      std::printf("written: %s.md, %s/\n", ro.out_dir.c_str(), ro.out_dir.c_str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "mqa eval all: %s\n", e.what());
      return 2;
    }
    return 0;
  }
  o.graph.alignment = graph_store::ParseAlignmentMode(alignment);
  o.graph.drop_refuted = !keep_refuted;
  o.learned_stop = planner::learned::ParseStopRule(learned_stop);
  o.learned_push = planner::learned::ParsePushChoice(learned_push);
  try {
    // Over DDS the graph store applies its own relations (deploy/graph_store.yaml): no forest
    // is loaded here.
    if (!over_dds) {
      graph::UseRelationMode(relations, RelationModel(relation_model), &o.graph.relations);
    }
    const auto show = [&](int done, int total) {
      if (!quiet) std::fprintf(stderr, "\r[eval qa] %d/%d episodes", done, total);
    };
    const eval::QaEvalReport report =
        over_dds ? RunQaEvalOverDds(data, o, dds_options, show) : eval::RunQaEval(data, o, show);
    if (!quiet) std::fprintf(stderr, "\n");
    std::printf("%s", eval::ToMarkdown(report).c_str());
    if (!json_path.empty()) {
      std::ofstream(json_path) << eval::ToJson(report) << "\n";
      std::printf("report: %s\n", json_path.c_str());
    }
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "mqa eval qa: %s\n", e.what());
    return 2;
  } catch (const NoSystemError& e) {
    std::fprintf(stderr, "mqa eval qa: %s\n", e.what());
    return 3;
  }
  return 0;
}

}  // namespace mqa::cli
