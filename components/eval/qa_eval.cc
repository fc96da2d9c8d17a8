#include "components/eval/qa_eval.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "components/common/catalogue/catalogue.h"
#include "components/common/config/deploy_path.h"
#include "components/common/scene_graph/graph_picture.h"
#include "components/common/stats/percentile.h"
#include "components/common/torch/torch_threads.h"
#include "components/eval/answer_errors.h"
#include "components/perception/backends/backend_registry.h"
#include "components/perception/core/instance_matching.h"
#include "components/planner/core/graph_planner.h"
#include "components/planner/learned/learned_planner.h"
#include "components/qa/core/answerer.h"
#include "components/qa/core/question_parser.h"
#include "simulation/dataset/dataset_format.h"
#include "simulation/dataset/make_episode_world.h"
#include "simulation/oracle/oracle.h"
#include "simulation/questions/answerability.h"
#include "simulation/questions/question_templates.h"

namespace mqa::eval {
namespace {

using nlohmann::json;

// The frame the sim world rendered, as the perception core takes it (0 depth = no hit).
perception::RgbdFrame ToRgbdFrame(const dataset::Frame& f, int step) {
  perception::RgbdFrame r;
  r.episode_id = "eval";
  r.step = step;
  r.color_width = f.rgb.cols;
  r.color_height = f.rgb.rows;
  r.rgb.assign(f.rgb.datastart, f.rgb.dataend);
  r.depth.width = f.depth_m.cols;
  r.depth.height = f.depth_m.rows;
  r.depth.data.resize(static_cast<size_t>(f.depth_m.total()));
  for (int v = 0; v < f.depth_m.rows; ++v) {
    for (int u = 0; u < f.depth_m.cols; ++u) {
      const float d = f.depth_m.at<float>(v, u);
      r.depth.data[static_cast<size_t>(v) * f.depth_m.cols + u] =
          d > 0 ? d : std::numeric_limits<float>::quiet_NaN();
    }
  }
  return r;
}

perception::SimTruth ToSimTruth(const dataset::Frame& f, const sim::FrameTruth& t, int step) {
  perception::SimTruth s;
  s.episode_id = "eval";
  s.step = step;
  s.width = f.ids.cols;
  s.height = f.ids.rows;
  s.ids.assign(reinterpret_cast<const uint16_t*>(f.ids.datastart),
               reinterpret_cast<const uint16_t*>(f.ids.dataend));
  for (const auto& o : t.objects) s.objects.push_back({o.id, o.category, o.visible_fraction});
  return s;
}

// What the evaluation needs of one step to say later why an answer was wrong: each object's
// true visible fraction, and which truth object each detection's mask matched (IoU >= 0.5).
StepEvidence EvidenceOf(const graph::FrameDetections& d, const graph_store::DynamicGraph& graph,
                        const sim::FrameTruth& truth, const dataset::Frame& f) {
  StepEvidence e;
  std::vector<int> truth_ids;
  for (const sim::ObjectTruth& o : truth.objects) {
    e.visible[o.id] = o.visible_fraction;
    if (o.visible_pixels > 0) truth_ids.push_back(o.id);
  }
  std::vector<const graph::Mask*> masks;
  for (const graph::Detection& x : d.detections) masks.push_back(&x.mask);
  const perception::InstanceMatch m = perception::MatchInstances(
      masks, reinterpret_cast<const uint16_t*>(f.ids.data), f.ids.cols, f.ids.rows, truth_ids);
  for (size_t k = 0; k < d.detections.size(); ++k) {
    const auto node = graph.last_assignment().find(d.detections[k].id);
    const int t = m.truth_of_detection[k];
    e.matches.push_back({node == graph.last_assignment().end() ? 0 : node->second,
                         t >= 0 ? truth_ids[static_cast<size_t>(t)] : 0});
  }
  return e;
}

double Ratio(int num, int den) { return den > 0 ? static_cast<double>(num) / den : 0.0; }

Scores ScoreOf(const std::vector<const EpisodeResult*>& rs, bool yes_no) {
  Scores s;
  s.episodes = static_cast<int>(rs.size());
  if (rs.empty()) return s;
  int correct = 0, pushes = 0, answerable = 0, known = 0;
  std::vector<double> each;
  for (const auto* r : rs) {
    correct += r->correct;
    pushes += r->pushes;
    each.push_back(r->pushes);
    if (r->answerable.has_value()) {
      ++known;
      answerable += *r->answerable;
    }
  }
  s.accuracy = Ratio(correct, s.episodes);
  s.mean_pushes = static_cast<double>(pushes) / s.episodes;
  s.median_pushes = stats::Median(std::move(each));
  if (known > 0) s.answerable_rate = Ratio(answerable, known);
  if (yes_no) {
    // Positive class: yes.
    int tp = 0, predicted = 0, actual = 0;
    for (const auto* r : rs) {
      tp += r->answer == "yes" && r->truth == "yes";
      predicted += r->answer == "yes";
      actual += r->truth == "yes";
    }
    s.precision = Ratio(tp, predicted);
    s.recall = Ratio(tp, actual);
  } else {
    // Macro average over the answer classes present in the truth.
    std::set<std::string> classes;
    for (const auto* r : rs) classes.insert(r->truth);
    double p = 0, rc = 0;
    for (const auto& c : classes) {
      int tp = 0, predicted = 0, actual = 0;
      for (const auto* r : rs) {
        tp += r->answer == c && r->truth == c;
        predicted += r->answer == c;
        actual += r->truth == c;
      }
      p += Ratio(tp, predicted);
      rc += Ratio(tp, actual);
    }
    s.precision = p / classes.size();
    s.recall = rc / classes.size();
  }
  return s;
}

// One step of an episode's trace: the push, the detections with the node each continues, and
// the truth's objects (evaluation only: nothing downstream of the camera reads them).
json TraceStep(const graph::FrameDetections& d, const graph_store::DynamicGraph& graph,
               const sim::FrameTruth& truth, const std::optional<graph_store::PushCore>& push) {
  json dets = json::array();
  for (const graph::Detection& x : d.detections) {
    const auto node = graph.last_assignment().find(x.id);
    dets.push_back({{"category", x.category},
                    {"score", x.score},
                    {"bbox", {x.bbox.x, x.bbox.y, x.bbox.w, x.bbox.h}},
                    {"visible", x.visible_fraction},
                    {"node", node == graph.last_assignment().end() ? -1 : node->second}});
  }
  json objects = json::array();
  for (const sim::ObjectTruth& o : truth.objects) {
    if (o.visible_pixels == 0) continue;
    objects.push_back({{"id", o.id},
                       {"category", o.category},
                       {"visible", o.visible_fraction},
                       {"bbox", {o.bbox_x, o.bbox_y, o.bbox_w, o.bbox_h}}});
  }
  json j = {{"step", d.step},
            {"nodes", graph.graph().nodes.size()},
            {"detections", dets},
            {"truth_visible", objects}};
  if (push) j["push"] = {push->grid_x, push->grid_y, push->direction};
  return j;
}

json ToJson(const Scores& s) {
  return {{"episodes", s.episodes},
          {"accuracy", s.accuracy},
          {"precision", s.precision},
          {"recall", s.recall},
          {"mean_pushes", s.mean_pushes},
          {"median_pushes", s.median_pushes},
          {"answerable_rate", s.answerable_rate >= 0 ? json(s.answerable_rate) : json(nullptr)}};
}

// A learned encoder's name (gru, lstm, rnn, transformer), not graph, oracle or none.
bool IsLearnedPlanner(const std::string& planner) {
  const auto& names = planner::learned::kEncoderNames;
  return std::find(names.begin(), names.end(), planner) != names.end();
}

}  // namespace

std::map<std::string, Scores> ScoreByType(const std::vector<EpisodeResult>& results) {
  std::map<std::string, std::vector<const EpisodeResult*>> groups;
  for (const auto& r : results) {
    groups[r.type].push_back(&r);
    groups["ALL"].push_back(&r);
    if (r.type == "SPATIAL_YESNO" || r.type == "SPATIAL_WHAT") groups["SPATIAL"].push_back(&r);
  }
  std::map<std::string, Scores> out;
  for (const auto& [type, rs] : groups) {
    out[type] = ScoreOf(rs, type == "EXIST" || type == "SPATIAL_YESNO");
  }
  // SPATIAL and ALL: accuracy over the union; precision/recall the mean of the parts.
  for (const std::string& u : {std::string("SPATIAL"), std::string("ALL")}) {
    if (out.count(u) == 0) continue;
    double p = 0, rc = 0;
    int parts = 0;
    for (const auto& [type, s] : out) {
      const bool part = u == "ALL" ? (type != "ALL" && type != "SPATIAL")
                                   : (type == "SPATIAL_YESNO" || type == "SPATIAL_WHAT");
      if (!part) continue;
      p += s.precision;
      rc += s.recall;
      ++parts;
    }
    out[u].precision = parts ? p / parts : 0;
    out[u].recall = parts ? rc / parts : 0;
  }
  return out;
}

QaEvalReport RunQaEval(const std::string& data_dir, const QaEvalOptions& options,
                       const Progress& progress) {
  const bool learned_planner = IsLearnedPlanner(options.planner);
  if (options.planner != "graph" && options.planner != "oracle" && options.planner != "none" &&
      !learned_planner) {
    throw std::invalid_argument(
        "--planner: expected graph, oracle, none, gru, lstm, rnn or transformer, got '" +
        options.planner + "'");
  }
  if (options.max_steps < 0) throw std::invalid_argument("--max-steps must be >= 0");
  const dataset::Manifest manifest = dataset::ReadManifest(data_dir);
  QaEvalReport report;
  report.options = options;
  report.data_dir = data_dir;
  const std::vector<QaEpisodeSpec> specs =
      ReadQaEpisodes(data_dir, options.limit, &report.difficulty);

  // The cores, built once.
  // The world is built as the dataset tool builds it, from the question templates' categories
  // (with the catalogue's, the toy-test world drew other scenes from the same seeds).
  const std::vector<std::string> categories =
      questions::QuestionTemplates::Load(DeployPath("question_templates.yaml")).Categories();
  const qa::QuestionParser parser(
      qa::LoadVocabulary(DeployPath("question_vocabulary.yaml"), sim::DefaultCataloguePath()));
  std::unique_ptr<dataset::EpisodeWorld> world =
      dataset::MakeEpisodeWorld(manifest.config.backend, categories);
  // The detector: the ground truth's, or the learned model (never shown the truth).
  const std::unique_ptr<perception::Detector> detector = perception::MakeDetector(
      options.perception,
      {options.model.empty() ? DeployPath("models/perception.pt") : options.model, options.threads,
       options.symmetries});

  // The learned planner: its weights, and refused if they hold another encoder.
  std::unique_ptr<planner::learned::LearnedPlanner> learned;
  if (learned_planner) {
    SetTorchThreads(options.threads);
    learned = std::make_unique<planner::learned::LearnedPlanner>(
        options.planner_model.empty() ? DeployPath("models/planner_gru.pt") : options.planner_model,
        options.learned_push);
    if (learned->model().config().encoder != options.planner) {
      throw std::invalid_argument("--planner " + options.planner + ": the model file '" +
                                  learned->model_path() + "' holds the " +
                                  learned->model().config().encoder + " encoder");
    }
  }

  int done = 0;
  for (const QaEpisodeSpec& spec : specs) {
    const std::string& id = spec.id;
    EpisodeResult r = ResultOf(spec);
    const questions::Question& question = spec.question;

    // Frame 0.
    world->Reset(spec.scene_seed, dataset::ParseDifficulty(spec.difficulty));
    oracle::Observation obs = world->Observe();
    const sim::FrameTruth initial = obs.truth;
    questions::SeenHistory seen;
    seen.Add(obs.truth);
    graph_store::DynamicGraph graph(options.graph);
    int step = 0;
    json trace_steps = json::array();
    std::vector<StepEvidence> step_evidence;
    const auto perceive = [&](const std::optional<graph_store::PushCore>& push) {
      const dataset::Frame& f = world->LastFrame();
      const perception::RgbdFrame frame = ToRgbdFrame(f, step);
      const perception::SimTruth truth = ToSimTruth(f, obs.truth, step);
      graph::FrameDetections d =
          detector->Detect(frame, detector->needs_truth() ? &truth : nullptr);
      d.episode_id = id;
      graph.Update(d, frame.depth, push);
      step_evidence.push_back(EvidenceOf(d, graph, obs.truth, f));
      // The trace: this step's detections and nodes, and the graph drawn over the frame.
      if (!options.trace_dir.empty()) {
        trace_steps.push_back(TraceStep(d, graph, obs.truth, push));
        graph::PictureOptions po;
        if (push) po.push = graph::PicturePush{push->grid_x, push->grid_y, push->direction};
        cv::Mat bgr;
        cv::cvtColor(f.rgb, bgr, cv::COLOR_RGB2BGR);
        cv::imwrite(options.trace_dir + "/" + id + "_step" + std::to_string(step) + ".png",
                    graph::DrawGraphPicture(graph.graph(), bgr, po));
      }
    };
    if (!options.trace_dir.empty()) std::filesystem::create_directories(options.trace_dir);
    perceive(std::nullopt);

    // Explore.
    planner::PlannerMemory memory;
    if (learned) learned->Begin(question.text, question.program.a, question.program.b);
    while (r.pushes < options.max_steps && options.planner != "none") {
      oracle::PushAction action;
      int pushed_node = 0;
      planner::learned::PlannerAction learned_push;
      if (learned) {
        // The frame, the question and what the perception detected in the frame (LearnedPlanner
        // re-plans the same frame after a refusal without running the model again).
        // With the graph stop rule the evidence rule on the estimated graph says when to stop.
        const bool graph_stop = options.learned_stop == planner::learned::StopRule::kGraph;
        if (graph_stop && planner::PlanGraphStep(question.program, graph.graph(), memory).stop) {
          break;
        }
        const dataset::Frame& f = world->LastFrame();
        const planner::learned::LearnedPlan plan = learned->Plan(
            f.rgb, f.depth_m, planner::learned::DetectedNow(graph.graph()), !graph_stop);
        if (plan.stop) break;
        learned_push = plan.push;
        action = {plan.push.grid_x, plan.push.grid_y, plan.push.direction, false};
      } else if (options.planner == "graph") {
        const planner::PlanStep plan =
            planner::PlanGraphStep(question.program, graph.graph(), memory);
        if (plan.stop) break;
        action = {plan.push.grid_x, plan.push.grid_y, plan.push.direction, false};
        pushed_node = plan.pushed_node;
      } else {
        // The dataset oracle's next push, as it was taken.
        if (r.pushes >= static_cast<int>(spec.oracle_pushes.size())) break;
        action = spec.oracle_pushes[static_cast<size_t>(r.pushes)];
      }
      // The push; each planner hears whether it was refused (it then proposes another).
      const oracle::PushResult result = world->Push(action);
      if (!result.accepted) {
        ++r.rejected;
        // The replayed oracle was accepted when it was recorded: the world differs, stop.
        if (options.planner == "oracle") break;
        if (learned) {
          learned->Refused(learned_push);
        } else {
          memory.failed.insert({pushed_node, action.direction});
        }
        if (r.rejected > options.max_rejections) break;
        continue;
      }
      if (learned) {
        learned->Accepted(learned_push);
      } else {
        memory.pushed.insert(pushed_node);
      }
      ++r.pushes;
      ++step;
      obs = world->Observe();
      seen.Add(obs.truth);
      perceive(graph_store::PushCore{action.grid_x, action.grid_y, action.direction, true});
      // The learned planner does not know which node it pushed: what the graph shows moved.
      if (learned) {
        for (int moved : planner::MovedAt(graph.graph(), step)) memory.pushed.insert(moved);
      }
    }

    // Answer from the final graph, from the question as a person would type it.
    try {
      const questions::Program program = parser.Parse(question.text);
      const qa::AnswerResult a = qa::AnswerQuestion(program, graph.graph());
      r.answer = a.answer;
      r.evidence = a.evidence_ids;
    } catch (const std::exception& e) {
      r.error = e.what();
    }
    r.correct = r.error.empty() && r.answer == r.truth;
    // Why it is wrong, from the truth (the dataset's program: what the truth's answer means).
    r.error_cause = std::string(AnswerErrorName(
        ClassifyAnswerError({question.program, r.truth, r.answer, r.error, r.evidence}, initial,
                            step_evidence, graph.graph(), questions::kDefaultSeenThreshold)));
    r.answerable = questions::IsAnswerable(question.program, initial, seen);
    if (!options.trace_dir.empty()) {
      const json t = {{"id", id},
                      {"text", question.text},
                      {"truth", r.truth},
                      {"answer", r.answer},
                      {"evidence", r.evidence},
                      {"steps", trace_steps},
                      {"graph", json::parse(graph::ToJson(graph.graph()))}};
      std::ofstream(options.trace_dir + "/" + id + ".json") << t.dump(1) << "\n";
    }
    report.episodes.push_back(std::move(r));
    if (progress) progress(++done, static_cast<int>(specs.size()));
  }
  ScoreReport(report);
  return report;
}

std::vector<QaEpisodeSpec> ReadQaEpisodes(const std::string& data_dir, int limit,
                                          std::string* difficulty) {
  const dataset::Manifest manifest = dataset::ReadManifest(data_dir);
  if (!manifest.complete) {
    throw std::invalid_argument(data_dir + ": the dataset is not complete (manifest)");
  }
  if (difficulty) *difficulty = std::string(dataset::DifficultyName(manifest.config.difficulty));
  std::vector<std::string> ids = manifest.episodes;
  if (limit > 0 && static_cast<int>(ids.size()) > limit) ids.resize(limit);
  std::vector<QaEpisodeSpec> specs;
  for (const std::string& id : ids) {
    const json ep = dataset::ReadJsonFile(data_dir + "/episodes/" + id + "/episode.json");
    QaEpisodeSpec s;
    s.id = id;
    s.difficulty = ep.at("difficulty").get<std::string>();
    s.scene_seed = ep.at("scene_seed").get<uint64_t>();
    s.question = dataset::QuestionFromJson(ep.at("question"));
    s.needs_manipulation = !ep.at("frames").at(0).at("answerable").get<bool>();
    for (const json& a : ep.at("actions")) {
      if (a.at("stop").get<bool>() || !a.value("accepted", true)) continue;
      s.oracle_pushes.push_back({a.at("grid_x").get<int>(), a.at("grid_y").get<int>(),
                                 a.at("direction").get<int>(), false});
    }
    specs.push_back(std::move(s));
  }
  return specs;
}

EpisodeResult ResultOf(const QaEpisodeSpec& spec) {
  EpisodeResult r;
  r.id = spec.id;
  r.difficulty = spec.difficulty;
  r.type = std::string(questions::TypeName(spec.question.program.type));
  r.text = spec.question.text;
  r.truth = spec.question.answer;
  r.needs_manipulation = spec.needs_manipulation;
  return r;
}

std::map<std::string, std::map<std::string, int>> ErrorCausesByType(
    const std::vector<EpisodeResult>& results) {
  std::map<std::string, std::map<std::string, int>> out;
  for (const EpisodeResult& r : results) {
    if (r.error_cause.empty()) continue;
    ++out[r.type][r.error_cause];
    ++out["ALL"][r.error_cause];
  }
  return out;
}

std::string ErrorCauseHeaderCells() {
  std::string out = " wrong |";
  for (const AnswerError c : AnswerErrorCauses())
    out += " " + std::string(AnswerErrorName(c)) + " |";
  return out;
}

std::string ErrorCauseSeparatorCells() {
  std::string out = "---|";
  for (size_t k = 0; k < AnswerErrorCauses().size(); ++k) out += "---|";
  return out;
}

std::string ErrorCauseCells(const std::map<std::string, std::map<std::string, int>>& causes,
                            const std::string& type) {
  const auto it = causes.find(type);
  const auto count = [&](const std::string& cause) {
    if (it == causes.end()) return 0;
    const auto k = it->second.find(cause);
    return k == it->second.end() ? 0 : k->second;
  };
  int wrong = 0;
  std::string cells;
  for (const AnswerError c : AnswerErrorCauses()) {
    const int n = count(std::string(AnswerErrorName(c)));
    wrong += n;
    cells += " " + std::to_string(n) + " |";
  }
  return " " + std::to_string(wrong) + " |" + cells;
}

void ScoreReport(QaEvalReport& report) {
  report.by_type = ScoreByType(report.episodes);
  std::vector<EpisodeResult> needs;
  for (const auto& e : report.episodes) {
    if (e.needs_manipulation) needs.push_back(e);
  }
  report.by_type_needs_manipulation = ScoreByType(needs);
}

std::string ToJson(const QaEvalReport& report) {
  json j;
  j["data"] = report.data_dir;
  j["difficulty"] = report.difficulty;
  j["max_steps"] = report.options.max_steps;
  if (!report.over_dds.empty()) {
    // Perception, planner and graph store: as launched, with their own configuration; this
    // command's in-process settings did not apply, so none is written.
    j["over_dds"] = report.over_dds;
  } else {
    j["perception"] = report.options.perception;
    j["planner"] = report.options.planner;
    if (!report.options.planner_model.empty()) j["planner_model"] = report.options.planner_model;
    j["learned_stop"] = std::string(planner::learned::StopRuleName(report.options.learned_stop));
    j["learned_push"] = std::string(planner::learned::PushChoiceName(report.options.learned_push));
    j["alignment"] = std::string(graph_store::AlignmentModeName(report.options.graph.alignment));
    j["drop_refuted"] = report.options.graph.drop_refuted;
    j["relations"] = std::string(graph::RelationModeName(report.options.graph.relations.mode));
    if (const double t = graph::AppliedLearnedThreshold(report.options.graph.relations); t >= 0) {
      j["relation_threshold"] = t;
    }
  }
  for (const auto& [type, s] : report.by_type) j["scores"][type] = ToJson(s);
  for (const auto& [type, s] : report.by_type_needs_manipulation) {
    j["scores_needs_manipulation"][type] = ToJson(s);
  }
  json episodes = json::array();
  for (const auto& e : report.episodes) {
    json x = {{"id", e.id},
              {"type", e.type},
              {"text", e.text},
              {"truth", e.truth},
              {"answer", e.answer},
              {"error", e.error},
              {"correct", e.correct},
              {"pushes", e.pushes},
              {"rejected", e.rejected},
              {"needs_manipulation", e.needs_manipulation},
              {"answerable", e.answerable ? json(*e.answerable) : json(nullptr)},
              {"evidence", e.evidence}};
    // In one process only: over DDS the evaluation reads no truth to judge by.
    if (report.over_dds.empty()) x["error_cause"] = e.error_cause;
    episodes.push_back(std::move(x));
  }
  j["episodes"] = episodes;
  if (report.over_dds.empty()) {
    json causes = json::object();
    for (const auto& [type, by_cause] : ErrorCausesByType(report.episodes)) {
      causes[type] = by_cause;
    }
    j["error_causes"] = causes;
  }
  return j.dump(2);
}

std::string ToMarkdown(const QaEvalReport& report) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(3);
  const auto table = [&](const std::map<std::string, Scores>& scores, const char* title) {
    out << "\n"
        << title
        << "\n\n| type | episodes | accuracy | precision | recall | pushes | median pushes | "
           "answerable at the end |\n"
        << "|---|---|---|---|---|---|---|---|\n";
    for (const std::string t :
         {"EXIST", "COUNT", "SPATIAL_YESNO", "SPATIAL_WHAT", "SPATIAL", "ALL"}) {
      auto it = scores.find(t);
      if (it == scores.end()) continue;
      const Scores& s = it->second;
      out << "| " << t << " | " << s.episodes << " | " << s.accuracy << " | " << s.precision
          << " | " << s.recall << " | " << s.mean_pushes << " | " << s.median_pushes << " | ";
      if (s.answerable_rate >= 0) {
        out << s.answerable_rate << " |\n";
      } else {
        out << "- |\n";
      }
    }
  };
  out << "mqa eval qa: " << report.data_dir << " (" << report.difficulty << "), ";
  if (!report.over_dds.empty()) {
    out << "over DDS (" << report.over_dds << ")";
  } else {
    out << "perception " << report.options.perception << ", planner " << report.options.planner;
    if (report.options.learned_stop == planner::learned::StopRule::kGraph &&
        IsLearnedPlanner(report.options.planner)) {
      out << " (stopped by the graph's evidence rule)";
    }
    if (report.options.learned_push == planner::learned::PushChoice::kObjects &&
        IsLearnedPlanner(report.options.planner)) {
      out << " (pushing detected objects only)";
    }
    out << ", relations " << graph::RelationModeName(report.options.graph.relations.mode);
    if (const double t = graph::AppliedLearnedThreshold(report.options.graph.relations); t >= 0) {
      out << " (threshold " << graph::ThresholdText(t) << ")";
    }
    out << ", alignment " << graph_store::AlignmentModeName(report.options.graph.alignment)
        << (report.options.graph.drop_refuted ? "" : ", refuted detections kept");
  }
  out << ", max steps " << report.options.max_steps << "\n";
  table(report.by_type, "All episodes:");
  table(report.by_type_needs_manipulation, "Needs manipulation (not answerable at frame 0):");
  if (report.over_dds.empty()) {
    // Why the wrong answers are wrong (answer_errors.h), judged from the truth.
    const auto causes = ErrorCausesByType(report.episodes);
    out << "\nWrong answers by cause (the first stage that lost the evidence; from the truth):\n\n"
        << "| type |" << ErrorCauseHeaderCells() << "\n|---|" << ErrorCauseSeparatorCells() << "\n";
    for (const std::string t : {"EXIST", "COUNT", "SPATIAL_YESNO", "SPATIAL_WHAT", "ALL"}) {
      if (report.by_type.count(t) == 0) continue;
      out << "| " << t << " |" << ErrorCauseCells(causes, t) << "\n";
    }
  }
  return out.str();
}

}  // namespace mqa::eval
