#include "components/eval/results_report.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <vector>

namespace mqa::eval {
namespace {

// The paper's Tables I and II (Deng et al.): easy, hard.
struct PaperCell {
  double precision, recall, accuracy;
};
const std::map<std::string, std::map<std::string, PaperCell>> kPaperTableI = {
    {"easy",
     {{"EXIST", {0.591, 0.553, 0.863}},
      {"COUNT", {0.982, 0.745, 0.945}},
      {"SPATIAL", {0.609, 0.622, 0.611}}}},
    {"hard",
     {{"EXIST", {0.502, 0.486, 0.834}},
      {"COUNT", {0.927, 0.656, 0.799}},
      {"SPATIAL", {0.650, 0.433, 0.400}}}}};
const std::map<std::string, std::map<int, double>> kPaperTableII = {
    {"easy", {{0, 0.685}, {1, 0.804}, {5, 0.875}}}, {"hard", {{0, 0.543}, {1, 0.785}, {5, 0.821}}}};

const char* kTypes[] = {"EXIST", "COUNT", "SPATIAL_YESNO", "SPATIAL_WHAT", "SPATIAL", "ALL"};

struct Run {
  std::string perception = "ground-truth";
  std::string planner;
  int max_steps = 0;
  QaEvalReport report;
};

std::string F3(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", v);
  return b;
}

const Scores* Find(const std::map<std::string, Scores>& m, const std::string& type) {
  auto it = m.find(type);
  return it == m.end() ? nullptr : &it->second;
}

// Grouped bars per type: one colour per series, values 0..1.
void DrawBars(const std::string& path, const std::string& title,
              const std::vector<std::string>& groups,
              const std::vector<std::pair<std::string, std::vector<double>>>& series) {
  const int w = 900, h = 420, left = 60, bottom = 60, top = 50;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Scalar colours[] = {
      {180, 119, 31}, {44, 160, 44}, {14, 127, 255}, {128, 128, 128}, {189, 103, 148}};
  cv::putText(img, title, {left, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.7, {0, 0, 0}, 2);
  const int plot_h = h - bottom - top;
  for (int i = 0; i <= 10; i += 2) {
    const int y = h - bottom - plot_h * i / 10;
    cv::line(img, {left, y}, {w - 20, y}, {220, 220, 220}, 1);
    cv::putText(img, F3(i / 10.0).substr(0, 3), {10, y + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                {0, 0, 0}, 1);
  }
  const int group_w = (w - left - 20) / static_cast<int>(groups.size());
  const int bar_w = (group_w - 20) / static_cast<int>(series.size());
  for (size_t g = 0; g < groups.size(); ++g) {
    const int x0 = left + static_cast<int>(g) * group_w + 10;
    for (size_t s = 0; s < series.size(); ++s) {
      const double v = series[s].second[g];
      if (v < 0) continue;  // no figure
      const int x = x0 + static_cast<int>(s) * bar_w;
      const int y = h - bottom - static_cast<int>(plot_h * v);
      cv::rectangle(img, {x, y}, {x + bar_w - 2, h - bottom}, colours[s % 5], cv::FILLED);
    }
    cv::putText(img, groups[g], {x0, h - bottom + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0},
                1);
  }
  for (size_t s = 0; s < series.size(); ++s) {
    const int x = left + static_cast<int>(s) * 170;
    cv::rectangle(img, {x, h - 25}, {x + 14, h - 11}, colours[s % 5], cv::FILLED);
    cv::putText(img, series[s].first, {x + 20, h - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0},
                1);
  }
  cv::Mat bgr;
  cv::cvtColor(img, bgr, cv::COLOR_RGB2BGR);
  cv::imwrite(path, bgr);
}

}  // namespace

std::map<std::string, double> BlindTypeMajority(const std::vector<EpisodeResult>& results) {
  std::map<std::string, std::map<std::string, int>> counts;
  std::map<std::string, int> totals;
  for (const auto& r : results) {
    counts[r.type][r.truth]++;
    totals[r.type]++;
    if (r.type == "SPATIAL_YESNO" || r.type == "SPATIAL_WHAT") totals["SPATIAL"]++;
    totals["ALL"]++;
  }
  std::map<std::string, double> out;
  std::map<std::string, int> best_of;
  for (const auto& [type, answers] : counts) {
    int best = 0;
    for (const auto& [answer, n] : answers) best = std::max(best, n);
    best_of[type] = best;
    out[type] = static_cast<double>(best) / totals[type];
  }
  const int spatial = best_of["SPATIAL_YESNO"] + best_of["SPATIAL_WHAT"];
  if (totals["SPATIAL"] > 0) out["SPATIAL"] = static_cast<double>(spatial) / totals["SPATIAL"];
  int all = 0;
  for (const auto& [type, n] : best_of) {
    if (type != "SPATIAL") all += n;
  }
  if (totals["ALL"] > 0) out["ALL"] = static_cast<double>(all) / totals["ALL"];
  return out;
}

std::string RunAllEvaluations(const ResultsOptions& o) {
  if (o.out_dir.empty()) throw std::invalid_argument("--out: required");
  std::filesystem::create_directories(o.out_dir);
  // OUT.md links its pictures in OUT/ by the folder's own name.
  const std::string pictures = std::filesystem::path(o.out_dir).filename().string();
  std::map<std::string, std::string> dirs;
  if (!o.easy_dir.empty()) dirs["easy"] = o.easy_dir;
  if (!o.hard_dir.empty()) dirs["hard"] = o.hard_dir;
  if (dirs.empty()) throw std::invalid_argument("--easy or --hard: give at least one split");

  // Every configuration on every split: (perception, planner, max steps).
  std::vector<std::tuple<std::string, std::string, int>> configs = {{"ground-truth", "graph", 5},
                                                                    {"ground-truth", "graph", 1},
                                                                    {"ground-truth", "graph", 0},
                                                                    {"ground-truth", "oracle", 5}};
  if (o.learned) {
    for (const auto& c :
         std::vector<std::tuple<std::string, std::string, int>>{{"learned", "oracle", 5},
                                                                {"learned", "graph", 5},
                                                                {"ground-truth", "gru", 5},
                                                                {"learned", "gru", 5}}) {
      configs.push_back(c);
    }
  }
  std::map<std::string, std::vector<Run>> runs;
  for (const auto& [difficulty, dir] : dirs) {
    for (const auto& [perception, planner, steps] : configs) {
      QaEvalOptions q;
      q.perception = perception;
      q.model = o.perception_model;
      q.planner = planner;
      q.planner_model = o.planner_model;
      q.learned_stop = o.learned_stop;
      q.threads = o.threads;
      q.max_steps = steps;
      q.limit = o.limit;
      q.graph = o.graph;
      const std::string label =
          difficulty + " " + perception + " " + planner + " max-steps " + std::to_string(steps);
      Run r{perception, planner, steps, RunQaEval(dir, q, [&](int done, int total) {
              if (o.progress)
                std::fprintf(stderr, "\r[eval all] %s: %d/%d", label.c_str(), done, total);
            })};
      if (o.progress) std::fprintf(stderr, "\n");
      runs[difficulty].push_back(std::move(r));
    }
  }
  const auto run_with = [&](const std::string& d, const std::string& perception,
                            const std::string& planner, int steps) -> const Run& {
    for (const Run& r : runs.at(d)) {
      if (r.perception == perception && r.planner == planner && r.max_steps == steps) return r;
    }
    throw std::logic_error("no such run");
  };
  const auto run_of = [&](const std::string& d, const std::string& planner,
                          int steps) -> const Run& {
    return run_with(d, "ground-truth", planner, steps);
  };

  // The relations' threshold as applied (mode learned only), as an option of the command.
  std::string relation_threshold_option;
  if (const double t = graph::AppliedLearnedThreshold(o.graph.relations); t >= 0) {
    relation_threshold_option = " --relation-threshold " + graph::ThresholdText(t);
  }
  std::ostringstream md;
  nlohmann::json js;
  md << "# mqa results\n\nRegenerated by `mqa eval all"
     << (o.easy_dir.empty() ? std::string() : " --easy " + o.easy_dir)
     << (o.hard_dir.empty() ? std::string() : " --hard " + o.hard_dir) << " --out " << o.out_dir
     << (o.limit > 0 ? " --limit " + std::to_string(o.limit) : std::string())
     << (o.learned ? "" : " --no-learned")
     << (o.learned && !o.perception_model.empty() ? " --model " + o.perception_model : "")
     << (o.learned && !o.planner_model.empty() ? " --planner-model " + o.planner_model : "")
     << (o.graph.drop_refuted ? "" : " --keep-refuted") << " --relations "
     << graph::RelationModeName(o.graph.relations.mode)
     << (o.graph.relations.mode == graph::RelationMode::kLearned && !o.relation_model.empty()
             ? " --relation-model " + o.relation_model
             : "")
     << relation_threshold_option << " --alignment "
     << graph_store::AlignmentModeName(o.graph.alignment)
     << (o.learned
             ? " --learned-stop " + std::string(planner::learned::StopRuleName(o.learned_stop))
             : std::string())
     << "` (every figure below; nothing typed by hand). Closed loop in the simulator, the "
        "system's cores in one process (`mqa eval qa`); perception `ground-truth`, dynamic "
        "graph `"
     << graph::RelationModeName(o.graph.relations.mode) << "` relations with `"
     << graph_store::AlignmentModeName(o.graph.alignment) << "` alignment"
     << (o.graph.drop_refuted ? ", refuted detections dropped"
                              : ", refuted detections kept (--keep-refuted)")
     << ". Planners: `graph` (ours, no learning, reads only the estimated graph) "
        "and `oracle` (replays the pushes the dataset's oracle chose with its trials in the "
        "simulator; it read the truth: a ceiling)."
     << (o.learned ? " The learned parts (our detector `learned` and the paper's GRU planner "
                     "`gru`, the weights of deploy/models/) are in the ablation at the end."
                   : " The learned parts were not run (`--no-learned`).")
     << "\n\n"
        "Precision and recall: for yes/no questions the positive class is `yes`; for COUNT and "
        "SPATIAL_WHAT the macro average over the answer classes present in the truth; SPATIAL "
        "(the paper's column) is SPATIAL_YESNO and SPATIAL_WHAT together (accuracy over both, "
        "precision and recall the mean of the two). Blind: always the most frequent true answer "
        "of the question type in the same split (an upper bound of any blind guesser).\n";

  for (const auto& [difficulty, dir] : dirs) {
    const Run& ours = run_of(difficulty, "graph", 5);
    const Run& oracle = run_of(difficulty, "oracle", 5);
    const std::map<std::string, double> blind = BlindTypeMajority(ours.report.episodes);
    const auto& paper = kPaperTableI.at(difficulty);
    md << "\n## Table I, " << difficulty << " (max steps 5; " << dir << ", "
       << ours.report.episodes.size() << " episodes)\n\n"
       << "| type | n | ours precision | ours recall | ours accuracy | paper precision | paper "
          "recall | paper accuracy | oracle planner accuracy | blind accuracy | mean pushes |\n"
       << "|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const std::string type : kTypes) {
      const Scores* s = Find(ours.report.by_type, type);
      if (s == nullptr) continue;
      const Scores* os = Find(oracle.report.by_type, type);
      auto p = paper.find(type);
      md << "| " << type << " | " << s->episodes << " | " << F3(s->precision) << " | "
         << F3(s->recall) << " | **" << F3(s->accuracy) << "** | "
         << (p != paper.end() ? F3(p->second.precision) : "") << " | "
         << (p != paper.end() ? F3(p->second.recall) : "") << " | "
         << (p != paper.end() ? F3(p->second.accuracy) : "") << " | "
         << (os ? F3(os->accuracy) : "") << " | " << F3(blind.count(type) ? blind.at(type) : 0)
         << " | " << F3(s->mean_pushes) << " |\n";
      js[difficulty]["table_1"][type] = {
          {"precision", s->precision},
          {"recall", s->recall},
          {"accuracy", s->accuracy},
          {"episodes", s->episodes},
          {"mean_pushes", s->mean_pushes},
          {"oracle_accuracy", os ? os->accuracy : 0.0},
          {"blind_accuracy", blind.count(type) ? blind.at(type) : 0}};
    }
    md << "\nNeeds manipulation (not answerable at frame 0 by the dataset's rule):\n\n"
       << "| type | n | ours accuracy | oracle planner accuracy | no pushes accuracy |\n"
       << "|---|---|---|---|---|\n";
    const Run& none = run_of(difficulty, "graph", 0);
    for (const std::string type : kTypes) {
      const Scores* s = Find(ours.report.by_type_needs_manipulation, type);
      if (s == nullptr) continue;
      const Scores* os = Find(oracle.report.by_type_needs_manipulation, type);
      const Scores* ns = Find(none.report.by_type_needs_manipulation, type);
      md << "| " << type << " | " << s->episodes << " | **" << F3(s->accuracy) << "** | "
         << (os ? F3(os->accuracy) : "") << " | " << (ns ? F3(ns->accuracy) : "") << " |\n";
      js[difficulty]["needs_manipulation"][type] = {{"accuracy", s->accuracy},
                                                    {"episodes", s->episodes},
                                                    {"oracle_accuracy", os ? os->accuracy : 0.0},
                                                    {"no_push_accuracy", ns ? ns->accuracy : 0.0}};
    }

    // Pictures: accuracy per type.
    std::vector<std::string> groups = {"EXIST", "COUNT", "SPATIAL"};
    std::vector<double> v_ours, v_oracle, v_blind, v_paper;
    for (const auto& g : groups) {
      const Scores* s = Find(ours.report.by_type, g);
      const Scores* os = Find(oracle.report.by_type, g);
      v_ours.push_back(s ? s->accuracy : -1);
      v_oracle.push_back(os ? os->accuracy : -1);
      v_blind.push_back(blind.count(g) ? blind.at(g) : -1);
      v_paper.push_back(paper.count(g) ? paper.at(g).accuracy : -1);
    }
    DrawBars(o.out_dir + "/accuracy_" + difficulty + ".png",
             "QA accuracy per type, " + difficulty + " (max steps 5)", groups,
             {{"ours (graph)", v_ours},
              {"oracle planner", v_oracle},
              {"paper", v_paper},
              {"blind", v_blind}});
    md << "\n![accuracy per type, " << difficulty << "](" << pictures << "/accuracy_" << difficulty
       << ".png)\n";
  }

  // Table II.
  md << "\n## Table II: accuracy by max steps\n\n| difficulty | steps | ours | paper | needs "
        "manipulation (ours) |\n|---|---|---|---|---|\n";
  std::vector<std::string> groups;
  std::vector<double> ours_v, paper_v;
  for (const auto& [difficulty, dir] : dirs) {
    for (int steps : {0, 1, 5}) {
      const Run& r = run_of(difficulty, "graph", steps);
      const Scores* s = Find(r.report.by_type, "ALL");
      const Scores* n = Find(r.report.by_type_needs_manipulation, "ALL");
      const double paper = kPaperTableII.at(difficulty).at(steps);
      md << "| " << difficulty << " | " << steps << " | **" << F3(s ? s->accuracy : 0) << "** | "
         << F3(paper) << " | " << (n ? F3(n->accuracy) : "") << " |\n";
      js[difficulty]["table_2"][std::to_string(steps)] = {
          {"accuracy", s ? s->accuracy : 0},
          {"paper", paper},
          {"needs_manipulation_accuracy", n ? n->accuracy : 0}};
      groups.push_back(difficulty.substr(0, 1) + " " + std::to_string(steps));
      ours_v.push_back(s ? s->accuracy : -1);
      paper_v.push_back(paper);
    }
  }
  DrawBars(o.out_dir + "/accuracy_by_steps.png", "QA accuracy by max steps (e = easy, h = hard)",
           groups, {{"ours (graph)", ours_v}, {"paper", paper_v}});
  md << "\n![accuracy by max steps](" << pictures << "/accuracy_by_steps.png)\n";

  // Ablation.
  md << "\n## Ablation: where the error comes from (accuracy, max steps 5; needs manipulation "
        "in brackets)\n\n"
        "| perception | planner | easy | hard | easy per type (EXIST / COUNT / SPATIAL) | hard "
        "per type |\n|---|---|---|---|---|---|\n";
  std::vector<std::tuple<std::string, std::string, int, std::string>> rows = {
      {"ground-truth", "oracle", 5, "oracle (truth: the ceiling)"},
      {"ground-truth", "graph", 5, "graph (ours)"},
      {"ground-truth", "graph", 0, "none (frame 0 only)"}};
  if (o.learned) {
    rows.push_back({"learned", "oracle", 5, "oracle (truth: the ceiling)"});
    rows.push_back({"learned", "graph", 5, "graph (ours)"});
    const std::string gru = o.learned_stop == planner::learned::StopRule::kGraph
                                ? "gru (the paper's learner; the graph's evidence rule stops it)"
                                : "gru (the paper's learner; its stop class stops it)";
    rows.push_back({"ground-truth", "gru", 5, gru});
    rows.push_back({"learned", "gru", 5, gru});
  }
  std::ostringstream causes_md;  // the rows of the causes table below, filled alongside
  for (const auto& [perception, planner, steps, label] : rows) {
    md << "| " << perception << " | " << label << " |";
    std::string per_type;
    for (const std::string d : {"easy", "hard"}) {
      if (!dirs.count(d)) {
        md << " |";
        per_type += " |";
        continue;
      }
      const Run& r = run_with(d, perception, planner, steps);
      const Scores* s = Find(r.report.by_type, "ALL");
      const Scores* n = Find(r.report.by_type_needs_manipulation, "ALL");
      md << " " << F3(s ? s->accuracy : 0) << " (" << (n ? F3(n->accuracy) : "-") << ") |";
      per_type += " ";
      for (const char* t : {"EXIST", "COUNT", "SPATIAL"}) {
        const Scores* ts = Find(r.report.by_type, t);
        per_type += (ts ? F3(ts->accuracy) : "-") + std::string(t[0] == 'S' ? "" : " / ");
      }
      per_type += " |";
      const auto causes = ErrorCausesByType(r.report.episodes);
      const auto all = causes.find("ALL");
      if (steps == 5) {
        causes_md << "| " << perception << " | " << label << " | " << d << " |"
                  << ErrorCauseCells(causes, "ALL") << "\n";
      }
      js[d]["ablation"][perception + " " + planner + " " + std::to_string(steps)] = {
          {"accuracy", s ? s->accuracy : 0},
          {"needs_manipulation_accuracy", n ? n->accuracy : 0},
          {"mean_pushes", s ? s->mean_pushes : 0},
          {"error_causes",
           all != causes.end() ? nlohmann::json(all->second) : nlohmann::json::object()}};
    }
    md << per_type << "\n";
  }

  // Why the wrong answers of each ablation row are wrong (answer_errors.h).
  md << "\n### Why the wrong answers are wrong (max steps 5)\n\n"
        "Each wrong answer is charged to the first stage that lost what the question needed, "
        "judged from the truth (README, \"Why the wrong answers are wrong\"): `not_uncovered` "
        "(a needed object never showed half of itself), `not_detected`, `misnamed`, `spurious` "
        "(a node that matched no object of its category), `duplicate`, `relation` (every needed "
        "object detected and named; the SPATIAL relation wrong), `other`, `error`.\n\n"
        "| perception | planner | split |"
     << ErrorCauseHeaderCells() << "\n|---|---|---|" << ErrorCauseSeparatorCells() << "\n";
  md << causes_md.str();

  std::ofstream(o.out_dir + ".md") << md.str();
  std::ofstream(o.out_dir + "/results.json") << js.dump(2) << "\n";
  return md.str();
}

}  // namespace mqa::eval
