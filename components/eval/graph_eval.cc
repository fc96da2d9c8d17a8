#include "components/eval/graph_eval.h"

#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "components/graph_store/core/graph_db.h"
#include "components/perception/core/ground_truth_detector.h"
#include "simulation/dataset/dataset_format.h"

namespace mqa::eval {
namespace {

using nlohmann::json;

double Ratio(int num, int den) { return den > 0 ? static_cast<double>(num) / den : 0.0; }

cv::Mat ReadPng(const std::string& path, int flags, int type) {
  cv::Mat m = cv::imread(path, flags);
  if (m.empty()) throw std::runtime_error("cannot read '" + path + "'");
  if (m.type() != type) throw std::runtime_error("'" + path + "': unexpected pixel type");
  return m;
}

graph::DepthMap ToDepthMap(const cv::Mat& depth_m) {
  graph::DepthMap d;
  d.width = depth_m.cols;
  d.height = depth_m.rows;
  d.data.resize(static_cast<size_t>(depth_m.total()));
  for (int v = 0; v < depth_m.rows; ++v) {
    for (int u = 0; u < depth_m.cols; ++u) {
      const float z = depth_m.at<float>(v, u);
      d.data[static_cast<size_t>(v) * depth_m.cols + u] =
          z > 0 ? z : std::numeric_limits<float>::quiet_NaN();
    }
  }
  return d;
}

json ToJson(const RelationCounts& c) {
  return {{"precision", c.Precision()},  {"recall", c.Recall()},
          {"recall_all", c.RecallAll()}, {"tp", c.tp},
          {"predicted", c.predicted},    {"truth", c.truth},
          {"truth_all", c.truth_all}};
}

json ToJson(const AlignmentCounts& a) {
  return {{"accuracy", a.Accuracy()},
          {"nodes", a.nodes},
          {"consistent", a.consistent},
          {"truth_unique_fraction", a.UniqueFraction()},
          {"truth_objects", a.truth_objects},
          {"truth_unique", a.truth_unique},
          {"inconsistent_episodes", a.inconsistent_episodes}};
}

}  // namespace

double RelationCounts::Precision() const { return Ratio(tp, predicted); }
double RelationCounts::Recall() const { return Ratio(tp, truth); }
double RelationCounts::RecallAll() const { return Ratio(tp, truth_all); }
RelationCounts& RelationCounts::operator+=(const RelationCounts& o) {
  tp += o.tp;
  predicted += o.predicted;
  truth += o.truth;
  truth_all += o.truth_all;
  return *this;
}

double AlignmentCounts::Accuracy() const {
  return nodes > 0 ? static_cast<double>(consistent) / nodes : 1.0;
}
double AlignmentCounts::UniqueFraction() const {
  return truth_objects > 0 ? static_cast<double>(truth_unique) / truth_objects : 1.0;
}
AlignmentCounts& AlignmentCounts::operator+=(const AlignmentCounts& o) {
  nodes += o.nodes;
  consistent += o.consistent;
  truth_objects += o.truth_objects;
  truth_unique += o.truth_unique;
  inconsistent_episodes += o.inconsistent_episodes;
  return *this;
}

FrameRelationScore ScoreFrameRelations(const graph::SceneGraph& graph,
                                       const std::map<int, int>& node_to_truth,
                                       const std::vector<TruthRelation>& truth,
                                       const std::set<int>& detected) {
  using Pair = std::pair<int, int>;
  // Predicted pairs in truth ids; an unmapped end gets a negative id (never in the truth).
  std::map<int, int> unmapped;  // persistent id -> its own negative id
  const auto to_truth = [&](int node) {
    auto it = node_to_truth.find(node);
    if (it != node_to_truth.end()) return it->second;
    return unmapped.emplace(node, -1 - static_cast<int>(unmapped.size())).first->second;
  };
  std::set<Pair> pred_stacked, pred_nearby;
  for (const graph::Edge& e : graph.edges) {
    if (e.source != graph::EdgeSource::kObservedNow || e.step != graph.step) continue;
    const int s = to_truth(e.src), d = to_truth(e.dst);
    switch (e.relation) {
      case graph::Relation::kAbove:
        pred_stacked.insert({s, d});
        break;
      case graph::Relation::kBelow:
        pred_stacked.insert({d, s});
        break;
      case graph::Relation::kNearby:
        pred_nearby.insert({std::min(s, d), std::max(s, d)});
        break;
    }
  }
  std::set<Pair> truth_stacked, truth_nearby, all_stacked, all_nearby;
  for (const TruthRelation& r : truth) {
    const bool seen = detected.count(r.src) > 0 && detected.count(r.dst) > 0;
    Pair p;
    std::set<Pair>*in_view, *all;
    switch (r.relation) {
      case graph::Relation::kAbove:
        p = {r.src, r.dst};
        in_view = &truth_stacked;
        all = &all_stacked;
        break;
      case graph::Relation::kBelow:
        p = {r.dst, r.src};
        in_view = &truth_stacked;
        all = &all_stacked;
        break;
      default:
        p = {std::min(r.src, r.dst), std::max(r.src, r.dst)};
        in_view = &truth_nearby;
        all = &all_nearby;
        break;
    }
    all->insert(p);
    if (seen) in_view->insert(p);
  }
  const auto count = [](const std::set<Pair>& pred, const std::set<Pair>& in_view,
                        const std::set<Pair>& all) {
    RelationCounts c;
    c.predicted = static_cast<int>(pred.size());
    c.truth = static_cast<int>(in_view.size());
    c.truth_all = static_cast<int>(all.size());
    for (const Pair& p : pred) c.tp += all.count(p) > 0;
    return c;
  };
  FrameRelationScore out;
  out.above_below = count(pred_stacked, truth_stacked, all_stacked);
  out.nearby = count(pred_nearby, truth_nearby, all_nearby);
  return out;
}

std::map<int, int> NodeToTruth(const std::map<int, int>& detection_to_node,
                               const std::map<int, int>& detection_to_truth) {
  std::map<int, int> out;
  for (const auto& [det, node] : detection_to_node) {
    int truth = det;
    if (!detection_to_truth.empty()) {
      auto it = detection_to_truth.find(det);
      if (it == detection_to_truth.end()) continue;  // matched no truth object
      truth = it->second;
    }
    if (!out.emplace(node, truth).second) {
      throw std::invalid_argument("assignment: persistent id " + std::to_string(node) +
                                  " given to two detections");
    }
  }
  return out;
}

AlignmentCounts ScoreAlignment(const std::vector<std::map<int, int>>& steps) {
  std::map<int, std::set<int>> truths_of_node, nodes_of_truth;
  for (const auto& step : steps) {
    for (const auto& [node, truth] : step) {
      truths_of_node[node].insert(truth);
      nodes_of_truth[truth].insert(node);
    }
  }
  AlignmentCounts a;
  a.nodes = static_cast<int>(truths_of_node.size());
  for (const auto& [node, truths] : truths_of_node) a.consistent += truths.size() == 1;
  a.truth_objects = static_cast<int>(nodes_of_truth.size());
  for (const auto& [truth, nodes] : nodes_of_truth) a.truth_unique += nodes.size() == 1;
  a.inconsistent_episodes = a.consistent < a.nodes ? 1 : 0;
  return a;
}

GraphEvalReport RunGraphEval(const std::string& data_dir, const GraphEvalOptions& options,
                             const GraphProgress& progress) {
  if (options.perception != "ground-truth") {
    throw std::invalid_argument("--perception: '" + options.perception +
                                "' is not available (this release ships ground-truth only)");
  }
  if (options.limit < 0) throw std::invalid_argument("--limit must be >= 0");
  const dataset::Manifest manifest = dataset::ReadManifest(data_dir);
  if (!manifest.complete) {
    throw std::invalid_argument("--data: " + data_dir + ": the dataset is not complete (manifest)");
  }
  GraphEvalReport report;
  report.options = options;
  report.data_dir = data_dir;
  report.difficulty = std::string(dataset::DifficultyName(manifest.config.difficulty));

  perception::GroundTruthDetector detector;
  std::optional<graph_store::GraphDb> db;
  if (!options.db_path.empty()) db.emplace(options.db_path);
  int64_t writes = 0;
  std::vector<std::string> ids = manifest.episodes;
  if (options.limit > 0 && static_cast<int>(ids.size()) > options.limit) ids.resize(options.limit);
  int done = 0;
  for (const std::string& id : ids) {
    const std::string dir = data_dir + "/episodes/" + id + "/";
    const json ep = dataset::ReadJsonFile(dir + "episode.json");
    const json& frames = ep.at("frames");
    const json& actions = ep.at("actions");
    GraphEpisodeResult r;
    r.id = id;
    graph_store::DynamicGraph graph(options.graph);
    std::vector<std::map<int, int>> steps;
    for (size_t k = 0; k < frames.size(); ++k) {
      const json& f = frames[k];
      const int step = f.at("step").get<int>();
      const cv::Mat ids_img =
          ReadPng(dir + f.at("ids").get<std::string>(), cv::IMREAD_UNCHANGED, CV_16UC1);
      const cv::Mat depth_mm =
          ReadPng(dir + f.at("depth").get<std::string>(), cv::IMREAD_UNCHANGED, CV_16UC1);
      const cv::Mat depth_m = dataset::DepthFromMillimetres(depth_mm);

      perception::RgbdFrame frame;
      frame.episode_id = id;
      frame.step = step;
      frame.color_width = ids_img.cols;
      frame.color_height = ids_img.rows;
      frame.rgb.assign(static_cast<size_t>(ids_img.total()) * 3, 0);  // unused by this backend
      frame.depth = ToDepthMap(depth_m);
      perception::SimTruth truth;
      truth.episode_id = id;
      truth.step = step;
      truth.width = ids_img.cols;
      truth.height = ids_img.rows;
      const cv::Mat ids_cont = ids_img.isContinuous() ? ids_img : ids_img.clone();
      truth.ids.assign(reinterpret_cast<const uint16_t*>(ids_cont.datastart),
                       reinterpret_cast<const uint16_t*>(ids_cont.dataend));
      const json& t = f.at("truth");
      for (const json& o : t.at("objects")) {
        truth.objects.push_back({o.at("id").get<int>(), o.at("category").get<std::string>(),
                                 o.at("visible_fraction").get<double>()});
      }
      std::vector<TruthRelation> relations;
      for (const json& rel : t.at("relations")) {
        relations.push_back({rel.at(0).get<int>(), rel.at(1).get<int>(),
                             graph::ParseRelation(rel.at(2).get<std::string>())});
      }

      graph::FrameDetections d = detector.Detect(frame, &truth);
      d.episode_id = id;
      std::set<int> detected;
      for (const auto& det : d.detections) detected.insert(det.id);

      std::optional<graph_store::PushCore> push;
      if (k > 0) {
        const json& a = actions.at(k - 1);
        if (a.value("stop", false)) {
          throw std::invalid_argument(dir + "episode.json: actions[" + std::to_string(k - 1) +
                                      "]: a stop before a frame");
        }
        push = graph_store::PushCore{a.at("grid_x").get<int>(), a.at("grid_y").get<int>(),
                                     a.at("direction").get<int>(), a.value("accepted", true)};
        r.pushes += push->accepted;
      }
      const graph::SceneGraph& g = graph.Update(d, frame.depth, push);
      if (db) db->WriteStep(g, ++writes);
      const std::map<int, int> node_to_truth = NodeToTruth(graph.last_assignment());
      const FrameRelationScore s = ScoreFrameRelations(g, node_to_truth, relations, detected);
      r.relations.above_below += s.above_below;
      r.relations.nearby += s.nearby;
      steps.push_back(node_to_truth);
      ++r.frames;
    }
    r.alignment = ScoreAlignment(steps);
    report.frames += r.frames;
    report.relations.above_below += r.relations.above_below;
    report.relations.nearby += r.relations.nearby;
    report.alignment += r.alignment;
    if (r.pushes > 0) {
      ++report.episodes_with_pushes;
      report.alignment_with_pushes += r.alignment;
    }
    report.episodes.push_back(std::move(r));
    if (progress) progress(++done, static_cast<int>(ids.size()));
  }
  return report;
}

std::string GraphEvalToJson(const std::vector<GraphEvalReport>& reports) {
  json j;
  if (!reports.empty()) {
    const GraphEvalOptions& o = reports.front().options;
    j["perception"] = o.perception;
    j["relations"] = std::string(graph::RelationModeName(o.graph.relations.mode));
    j["alignment"] = std::string(graph_store::AlignmentModeName(o.graph.alignment));
  }
  json splits = json::array();
  for (const GraphEvalReport& r : reports) {
    json s;
    s["data"] = r.data_dir;
    s["difficulty"] = r.difficulty;
    s["episodes"] = r.episodes.size();
    s["frames"] = r.frames;
    s["episodes_with_pushes"] = r.episodes_with_pushes;
    s["relations"]["above_below"] = ToJson(r.relations.above_below);
    s["relations"]["nearby"] = ToJson(r.relations.nearby);
    s["alignment"] = ToJson(r.alignment);
    s["alignment_with_pushes"] = ToJson(r.alignment_with_pushes);
    json eps = json::array();
    for (const GraphEpisodeResult& e : r.episodes) {
      eps.push_back({{"id", e.id},
                     {"frames", e.frames},
                     {"pushes", e.pushes},
                     {"alignment_accuracy", e.alignment.Accuracy()},
                     {"nodes", e.alignment.nodes},
                     {"consistent", e.alignment.consistent}});
    }
    s["per_episode"] = eps;
    splits.push_back(s);
  }
  j["splits"] = splits;
  return j.dump(2);
}

std::string GraphEvalToMarkdown(const std::vector<GraphEvalReport>& reports) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(3);
  if (!reports.empty()) {
    const GraphEvalOptions& o = reports.front().options;
    out << "mqa eval graph: perception " << o.perception << ", relations "
        << graph::RelationModeName(o.graph.relations.mode) << ", alignment "
        << graph_store::AlignmentModeName(o.graph.alignment) << "\n\n";
  }
  out << "| split | episodes | frames | above/below P | above/below R | nearby P | nearby R "
         "| align acc | align acc (pushed) | nodes (pushed) | truth unique (pushed) |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const GraphEvalReport& r : reports) {
    out << "| " << r.difficulty << " | " << r.episodes.size() << " | " << r.frames << " | "
        << r.relations.above_below.Precision() << " | " << r.relations.above_below.Recall() << " | "
        << r.relations.nearby.Precision() << " | " << r.relations.nearby.Recall() << " | "
        << r.alignment.Accuracy() << " | " << r.alignment_with_pushes.Accuracy() << " | "
        << r.alignment_with_pushes.nodes << " (" << r.episodes_with_pushes << " ep) | "
        << r.alignment_with_pushes.UniqueFraction() << " |\n";
  }
  return out.str();
}

}  // namespace mqa::eval
