#include "components/eval/graph_eval.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "components/common/config/deploy_path.h"
#include "components/common/scene_graph/relations.h"
#include "components/graph_store/core/graph_db.h"
#include "components/perception/backends/backend_registry.h"
#include "components/perception/core/instance_matching.h"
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
  return {{"precision", c.Precision()},
          {"recall", c.Recall()},
          {"recall_all", c.RecallAll()},
          {"recall_touching", c.RecallTouching()},
          {"tp", c.tp},
          {"predicted", c.predicted},
          {"truth", c.truth},
          {"truth_all", c.truth_all},
          {"truth_touching", c.truth_touching},
          {"tp_touching", c.tp_touching}};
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

// Median of `v` (reordered); NaN when empty.
double MedianOf(std::vector<float>& v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  return v[mid];
}

double MaskMedianDepth(const graph::Detection& d, const graph::DepthMap& depth) {
  std::vector<float> z;
  for (int v = 0; v < d.mask.height; ++v) {
    for (int u = 0; u < d.mask.width; ++u) {
      if (d.mask.At(u, v) && std::isfinite(depth.At(u, v))) z.push_back(depth.At(u, v));
    }
  }
  return MedianOf(z);
}

// The image evidence of the pair (upper, lower) for a RelationError.
void FillEvidence(const graph::Detection& up, const graph::Detection& lo,
                  const graph::DepthMap& depth, RelationError* e) {
  constexpr int kRadius = 2;
  std::vector<float> steps;
  const int w = up.mask.width, h = up.mask.height;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      if (!up.mask.At(u, v)) continue;
      bool touches = false;
      std::vector<float> here;
      for (int dv = -kRadius; dv <= kRadius; ++dv) {
        for (int du = -kRadius; du <= kRadius; ++du) {
          const int uu = u + du, vv = v + dv;
          if (uu < 0 || vv < 0 || uu >= w || vv >= h || !lo.mask.At(uu, vv)) continue;
          touches = true;
          const float zu = depth.At(u, v), zl = depth.At(uu, vv);
          if (std::isfinite(zu) && std::isfinite(zl)) here.push_back(zl - zu);
        }
      }
      e->contact_px += touches ? 1 : 0;
      steps.insert(steps.end(), here.begin(), here.end());
    }
  }
  e->contact_step_m = MedianOf(steps);
  e->upper_depth_m = MaskMedianDepth(up, depth);
  e->lower_depth_m = MaskMedianDepth(lo, depth);
  e->iou = graph::BoxIou(up.bbox, lo.bbox);
  e->l = graph::NormalisedCentreDistance(up.bbox, lo.bbox);
  e->upper_visible = up.visible_fraction;
  e->lower_visible = lo.visible_fraction;
  e->upper_area_px = up.mask.Area();
  e->lower_area_px = lo.mask.Area();
  e->upper_category = up.category;
  e->lower_category = lo.category;
}

// Every candidate pair of a frame with its evidence, one TSV line each (collect_pairs).
void AppendPairs(const std::string& episode, int step, const graph::FrameDetections& frame,
                 const graph::DepthMap& depth, const std::vector<TruthRelation>& truth,
                 const std::map<int, std::set<int>>& occluders, std::string* out) {
  constexpr int kRadius = 2;
  constexpr float kStep = 0.002f;
  const int w = frame.width, h = frame.height;
  const auto& dets = frame.detections;
  const int n = static_cast<int>(dets.size());
  std::vector<int> label(static_cast<size_t>(w) * h, -1);
  for (int i = 0; i < n; ++i) {
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        if (dets[i].mask.width > 0 && dets[i].mask.At(u, v)) label[v * w + u] = i;
      }
    }
  }
  struct Acc {
    std::vector<float> steps;  // depth(j) - depth(i) per contact, i < j
    std::set<int> pix_i, pix_j;
    double su = 0, sv = 0;
    double out = 0;  // sum over contacts of (j's pixel - i's pixel) . radial direction
    int n = 0;
  };
  const double cx = 0.5 * (w - 1), cy = 0.5 * (h - 1);
  std::map<std::pair<int, int>, Acc> acc;
  // Occluded boundary of each detection: its pixels next to a nearer (by kStep) other mask.
  std::vector<std::set<int>> occluded(n);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const int a = label[v * w + u];
      if (a < 0) continue;
      for (int dv = -kRadius; dv <= kRadius; ++dv) {
        for (int du = -kRadius; du <= kRadius; ++du) {
          const int uu = u + du, vv = v + dv;
          if (uu < 0 || vv < 0 || uu >= w || vv >= h) continue;
          const int b = label[vv * w + uu];
          if (b < 0 || b == a) continue;
          const float za = depth.At(u, v), zb = depth.At(uu, vv);
          if (std::isfinite(za) && std::isfinite(zb) && zb < za - kStep)
            occluded[a].insert(v * w + u);
          if (b < a) continue;
          Acc& c = acc[{a, b}];
          c.pix_i.insert(v * w + u);
          c.pix_j.insert(vv * w + uu);
          c.su += 0.5 * (u + uu);
          c.sv += 0.5 * (v + vv);
          {
            const double ru = u - cx, rv = v - cy, rn = std::hypot(ru, rv);
            const double dn = std::hypot(du, dv);
            if (rn > 0 && dn > 0) c.out += (du * ru + dv * rv) / (rn * dn);
          }
          ++c.n;
          if (std::isfinite(za) && std::isfinite(zb)) c.steps.push_back(zb - za);
        }
      }
    }
  }
  std::map<std::pair<int, int>, std::string> word;  // (lo id, hi id) -> truth
  for (const TruthRelation& r : truth) {
    const int lo = std::min(r.src, r.dst), hi = std::max(r.src, r.dst);
    if (r.relation == graph::Relation::kNearby) {
      word.emplace(std::make_pair(lo, hi), "nearby");
    } else {
      const int up = r.relation == graph::Relation::kAbove ? r.src : r.dst;
      word[{lo, hi}] = up == lo ? "lo_above_hi" : "hi_above_lo";
    }
  }
  std::vector<double> med(n), top(n), bottom(n);
  for (int i = 0; i < n; ++i) {
    std::vector<float> z;
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        if (label[v * w + u] == i && std::isfinite(depth.At(u, v))) z.push_back(depth.At(u, v));
      }
    }
    std::sort(z.begin(), z.end());
    med[i] = z.empty() ? NAN : z[z.size() / 2];
    top[i] = z.empty() ? NAN : z[z.size() / 20];
    bottom[i] = z.empty() ? NAN : z[z.size() - 1 - z.size() / 20];
  }
  std::ostringstream o;
  o.precision(5);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const auto it = acc.find({i, j});
      const double iou = graph::BoxIou(dets[i].bbox, dets[j].bbox);
      const auto wt =
          word.find({std::min(dets[i].id, dets[j].id), std::max(dets[i].id, dets[j].id)});
      const std::string tw = wt == word.end() ? "none" : wt->second;
      const bool stacked_truth = tw == "lo_above_hi" || tw == "hi_above_lo";
      const bool boxes_meet = iou > 0;
      if (it == acc.end() && !boxes_meet && !stacked_truth) continue;
      std::vector<float> st = it == acc.end() ? std::vector<float>{} : it->second.steps;
      std::sort(st.begin(), st.end());
      const auto q = [&](double f) {
        return st.empty() ? NAN : st[std::min(st.size() - 1, static_cast<size_t>(f * st.size()))];
      };
      int pos = 0, neg = 0;
      for (float x : st) {
        pos += x > kStep;
        neg += x < -kStep;
      }
      const Acc* c = it == acc.end() ? nullptr : &it->second;
      // Ids are ascending in the frame (i < j means dets[i].id < dets[j].id): lo = i.
      const std::string truth_word = tw == "lo_above_hi"   ? "i_above_j"
                                     : tw == "hi_above_lo" ? "j_above_i"
                                                           : tw;
      const auto occl = [&](int x, int y) {  // truth: x occludes y
        const auto f = occluders.find(dets[y].id);
        return f != occluders.end() && f->second.count(dets[x].id) > 0 ? 1 : 0;
      };
      o << episode << '\t' << step << '\t' << dets[i].id << '\t' << dets[j].id << '\t'
        << dets[i].category << '\t' << dets[j].category << '\t' << truth_word << '\t' << occl(i, j)
        << '\t' << occl(j, i) << '\t' << (c ? c->n : 0) << '\t' << (c ? c->pix_i.size() : 0) << '\t'
        << (c ? c->pix_j.size() : 0) << '\t' << q(0.5) << '\t' << q(0.25) << '\t' << q(0.75) << '\t'
        << pos << '\t' << neg << '\t' << (c ? c->su / c->n : NAN) << '\t'
        << (c ? c->sv / c->n : NAN) << '\t' << dets[i].mask.Area() << '\t' << dets[j].mask.Area()
        << '\t' << dets[i].visible_fraction << '\t' << dets[j].visible_fraction << '\t' << med[i]
        << '\t' << med[j] << '\t' << top[i] << '\t' << top[j] << '\t' << bottom[i] << '\t'
        << bottom[j] << '\t' << iou << '\t'
        << graph::NormalisedCentreDistance(dets[i].bbox, dets[j].bbox) << '\t' << occluded[i].size()
        << '\t' << occluded[j].size() << '\t' << (c ? c->out / c->n : NAN) << '\n';
    }
  }
  *out += o.str();
}

// The candidate pairs of one frame as training rows (collect_relation_samples).
void AppendRelationSamples(const graph::FrameDetections& d, const graph::DepthMap& depth,
                           const std::vector<TruthRelation>& truth, const std::set<int>& detected,
                           const graph::RelationOptions& options, graph::RelationScratch* scratch,
                           graph::RelationSamples* out, int* truth_outside) {
  std::set<std::pair<int, int>> stacked;  // (upper, lower), truth ids
  for (const TruthRelation& r : truth) {
    if (r.relation == graph::Relation::kAbove) stacked.insert({r.src, r.dst});
    if (r.relation == graph::Relation::kBelow) stacked.insert({r.dst, r.src});
  }
  graph::CalcPairFeatures(d, depth, options, out->categories, scratch);
  out->features.insert(out->features.end(), scratch->pair_features.begin(),
                       scratch->pair_features.end());
  std::set<std::pair<int, int>> candidates;
  for (size_t r = 0; r < scratch->pair_first.size(); ++r) {
    const int a = d.detections[static_cast<size_t>(scratch->pair_first[r])].id;
    const int b = d.detections[static_cast<size_t>(scratch->pair_second[r])].id;
    out->labels.push_back(stacked.count({a, b}) > 0 ? 1.0f : 0.0f);
    candidates.insert({a, b});
  }
  for (const auto& [up, lo] : stacked) {
    if (detected.count(up) && detected.count(lo) && !candidates.count({up, lo})) ++*truth_outside;
  }
}

constexpr const char* kPairsHeader =
    "episode\tstep\ti\tj\tcat_i\tcat_j\ttruth\ti_occl_j\tj_occl_i\tcontacts\tpix_i\tpix_j"
    "\tstep_med\tstep_q25\tstep_q75\tpos\tneg\tcu\tcv\tarea_i\tarea_j\tvis_i\tvis_j\tmed_i"
    "\tmed_j\ttop_i\ttop_j\tbot_i\tbot_j\tiou\tl\toccb_i\toccb_j\tout_ij\n";

}  // namespace

double RelationCounts::Precision() const { return Ratio(tp, predicted); }
double RelationCounts::Recall() const { return Ratio(tp, truth); }
double RelationCounts::RecallAll() const { return Ratio(tp, truth_all); }
double RelationCounts::RecallTouching() const { return Ratio(tp_touching, truth_touching); }
RelationCounts& RelationCounts::operator+=(const RelationCounts& o) {
  tp += o.tp;
  predicted += o.predicted;
  truth += o.truth;
  truth_all += o.truth_all;
  truth_touching += o.truth_touching;
  tp_touching += o.tp_touching;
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
                                       const std::set<int>& detected,
                                       FrameRelationMistakes* mistakes,
                                       const std::set<std::pair<int, int>>* touching) {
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
  if (mistakes != nullptr) {
    const auto other = [](const Pair& p, const std::set<Pair>& stacked,
                          const std::set<Pair>& nearby) -> std::string {
      if (stacked.count({p.second, p.first}) > 0) return "reversed";
      if (nearby.count({std::min(p.first, p.second), std::max(p.first, p.second)}) > 0) {
        return "nearby";
      }
      return "none";
    };
    mistakes->false_positives.clear();
    mistakes->false_negatives.clear();
    for (const Pair& p : pred_stacked) {
      if (all_stacked.count(p) == 0) {
        mistakes->false_positives.push_back({p.first, p.second, other(p, all_stacked, all_nearby)});
      }
    }
    for (const Pair& p : truth_stacked) {
      if (pred_stacked.count(p) == 0) {
        mistakes->false_negatives.push_back(
            {p.first, p.second, other(p, pred_stacked, pred_nearby)});
      }
    }
  }
  FrameRelationScore out;
  out.above_below = count(pred_stacked, truth_stacked, all_stacked);
  out.nearby = count(pred_nearby, truth_nearby, all_nearby);
  if (touching != nullptr) {
    const auto touch = [&](const Pair& p) {
      return touching->count({std::min(p.first, p.second), std::max(p.first, p.second)}) > 0;
    };
    for (const Pair& p : truth_stacked) {
      if (!touch(p)) continue;
      ++out.above_below.truth_touching;
      out.above_below.tp_touching += pred_stacked.count(p) > 0;
    }
    for (const Pair& p : truth_nearby) {
      if (!touch(p)) continue;
      ++out.nearby.truth_touching;
      out.nearby.tp_touching += pred_nearby.count(p) > 0;
    }
  }
  return out;
}

std::set<std::pair<int, int>> TouchingPairs(const graph::FrameDetections& frame, int radius_px) {
  const int w = frame.width, h = frame.height;
  std::vector<int> label(static_cast<size_t>(w) * h, -1);
  for (size_t i = 0; i < frame.detections.size(); ++i) {
    const graph::Mask& m = frame.detections[i].mask;
    if (m.width != w || m.height != h) continue;
    for (size_t k = 0; k < m.data.size(); ++k) {
      if (m.data[k]) label[k] = static_cast<int>(i);
    }
  }
  std::set<std::pair<int, int>> out;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const int a = label[static_cast<size_t>(v) * w + u];
      if (a < 0) continue;
      for (int dv = -radius_px; dv <= radius_px; ++dv) {
        for (int du = -radius_px; du <= radius_px; ++du) {
          const int uu = u + du, vv = v + dv;
          if (uu < 0 || vv < 0 || uu >= w || vv >= h) continue;
          const int b = label[static_cast<size_t>(vv) * w + uu];
          if (b < 0 || b == a) continue;
          const int ia = frame.detections[a].id, ib = frame.detections[b].id;
          out.insert({std::min(ia, ib), std::max(ia, ib)});
        }
      }
    }
  }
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

// Scoring a learned detector: each detection takes the id of the truth instance its mask
// matches (IoU >= 0.5, one-to-one), an unmatched one an id above every truth id, so that the
// scores below compare node and truth ids as they do for the ground-truth backend. The graph
// never sees the truth: detection ids are only per-frame keys to it.
// (Truth ids are uint16 instance ids: 1 << 16 is above every one.)
namespace {
void RelabelByTruth(const perception::SimTruth& truth, graph::FrameDetections* d) {
  std::vector<const graph::Mask*> masks;
  for (const auto& det : d->detections) masks.push_back(&det.mask);
  std::vector<int> truth_ids;
  for (const auto& o : truth.objects) truth_ids.push_back(o.id);
  const perception::InstanceMatch m =
      perception::MatchInstances(masks, truth.ids.data(), truth.width, truth.height, truth_ids);
  int unmatched = 1 << 16;
  for (size_t k = 0; k < d->detections.size(); ++k) {
    const int t = m.truth_of_detection[k];
    d->detections[k].id = t >= 0 ? truth_ids[t] : unmatched++;
  }
}
}  // namespace

GraphEvalReport RunGraphEval(const std::string& data_dir, const GraphEvalOptions& options,
                             const GraphProgress& progress) {
  if (options.limit < 0) throw std::invalid_argument("--limit must be >= 0");
  // The detector: the truth's instances, or the learned model on the recorded frames.
  const std::unique_ptr<perception::Detector> detector = perception::MakeDetector(
      options.perception,
      {options.model.empty() ? DeployPath("models/perception.pt") : options.model,
       options.threads});
  const dataset::Manifest manifest = dataset::ReadManifest(data_dir);
  if (!manifest.complete) {
    throw std::invalid_argument("--data: " + data_dir + ": the dataset is not complete (manifest)");
  }
  GraphEvalReport report;
  report.options = options;
  report.data_dir = data_dir;
  report.difficulty = std::string(dataset::DifficultyName(manifest.config.difficulty));

  std::optional<graph_store::GraphDb> db;
  if (!options.db_path.empty()) db.emplace(options.db_path);
  report.relation_samples.categories = options.relation_categories;
  graph::RelationScratch sample_scratch;
  int64_t writes = 0;
  std::vector<std::string> ids = manifest.episodes;
  if (options.limit > 0 && static_cast<int>(ids.size()) > options.limit) ids.resize(options.limit);
  int done = 0;
  for (const std::string& id : ids) {
    const std::string dir = data_dir + "/episodes/" + id + "/";
    const json ep = dataset::ReadJsonFile(dir + "episode.json");
    if (options.scene_parity >= 0 && ep.at("scene_index").get<int>() % 2 != options.scene_parity) {
      if (progress) progress(++done, static_cast<int>(ids.size()));
      continue;
    }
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
      if (detector->needs_truth()) {
        frame.rgb.assign(static_cast<size_t>(ids_img.total()) * 3, 0);  // unused by the backend
      } else {
        const cv::Mat bgr =
            ReadPng(dir + f.at("rgb").get<std::string>(), cv::IMREAD_COLOR, CV_8UC3);
        cv::Mat rgb;
        cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
        frame.rgb.assign(rgb.datastart, rgb.dataend);
      }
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
      std::map<int, std::set<int>> occluders;  // diagnostics only
      for (const json& o : t.at("objects")) {
        truth.objects.push_back({o.at("id").get<int>(), o.at("category").get<std::string>(),
                                 o.at("visible_fraction").get<double>()});
        if (options.collect_errors || options.collect_pairs) {
          for (const json& oc : o.at("occluders")) {
            occluders[o.at("id").get<int>()].insert(oc.get<int>());
          }
        }
      }
      std::vector<TruthRelation> relations;
      for (const json& rel : t.at("relations")) {
        relations.push_back({rel.at(0).get<int>(), rel.at(1).get<int>(),
                             graph::ParseRelation(rel.at(2).get<std::string>())});
      }

      graph::FrameDetections d =
          detector->Detect(frame, detector->needs_truth() ? &truth : nullptr);
      d.episode_id = id;
      if (!detector->needs_truth()) RelabelByTruth(truth, &d);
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
      const auto update_start = std::chrono::steady_clock::now();
      const graph::SceneGraph& g = graph.Update(d, frame.depth, push);
      report.update_ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - update_start)
              .count());
      report.update_detections.push_back(static_cast<int>(d.detections.size()));
      if (db) db->WriteStep(g, ++writes);
      const std::map<int, int> node_to_truth = NodeToTruth(graph.last_assignment());
      FrameRelationMistakes mistakes;
      const std::set<std::pair<int, int>> touching = TouchingPairs(d);
      const FrameRelationScore s =
          ScoreFrameRelations(g, node_to_truth, relations, detected,
                              options.collect_errors ? &mistakes : nullptr, &touching);
      if (options.collect_relation_samples) {
        AppendRelationSamples(d, frame.depth, relations, detected, options.graph.relations,
                              &sample_scratch, &report.relation_samples,
                              &report.relation_truth_outside);
      }
      if (options.collect_pairs) {
        if (report.pairs_tsv.empty()) report.pairs_tsv = kPairsHeader;
        AppendPairs(id, step, d, frame.depth, relations, occluders, &report.pairs_tsv);
      }
      if (options.collect_errors) {
        std::map<int, const graph::Detection*> by_id;
        for (const auto& det : d.detections) by_id[det.id] = &det;
        for (int fp = 1; fp >= 0; --fp) {
          for (const RelationMistake& m :
               fp ? mistakes.false_positives : mistakes.false_negatives) {
            RelationError e;
            e.episode = id;
            e.step = step;
            e.false_positive = fp == 1;
            e.upper = m.upper;
            e.lower = m.lower;
            e.other = m.other;
            const auto up = by_id.find(m.upper), lo = by_id.find(m.lower);
            if (up != by_id.end() && lo != by_id.end()) {
              FillEvidence(*up->second, *lo->second, frame.depth, &e);
            }
            e.upper_occludes_lower = occluders[m.lower].count(m.upper) > 0;
            e.lower_occludes_upper = occluders[m.upper].count(m.lower) > 0;
            report.errors.push_back(std::move(e));
          }
        }
      }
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
  out << "| split | episodes | frames | above/below P | above/below R | R all | R touching "
         "| nearby P | nearby R | align acc | align acc (pushed) | nodes (pushed) "
         "| truth unique (pushed) |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const GraphEvalReport& r : reports) {
    out << "| " << r.difficulty << " | " << r.episodes.size() << " | " << r.frames << " | "
        << r.relations.above_below.Precision() << " | " << r.relations.above_below.Recall() << " | "
        << r.relations.above_below.RecallAll() << " | " << r.relations.above_below.RecallTouching()
        << " | " << r.relations.nearby.Precision() << " | " << r.relations.nearby.Recall() << " | "
        << r.alignment.Accuracy() << " | " << r.alignment_with_pushes.Accuracy() << " | "
        << r.alignment_with_pushes.nodes << " (" << r.episodes_with_pushes << " ep) | "
        << r.alignment_with_pushes.UniqueFraction() << " |\n";
  }
  return out.str();
}

std::string RelationErrorsToTsv(const std::vector<RelationError>& errors) {
  std::ostringstream out;
  out << "episode\tstep\tkind\tupper\tlower\tupper_category\tlower_category\tother"
         "\tcontact_px\tcontact_step_m\tupper_depth_m\tlower_depth_m\tiou\tl"
         "\tupper_visible\tlower_visible\tupper_area_px\tlower_area_px"
         "\tupper_occludes_lower\tlower_occludes_upper\n";
  for (const RelationError& e : errors) {
    out << e.episode << '\t' << e.step << '\t' << (e.false_positive ? "fp" : "fn") << '\t'
        << e.upper << '\t' << e.lower << '\t' << e.upper_category << '\t' << e.lower_category
        << '\t' << e.other << '\t' << e.contact_px << '\t' << e.contact_step_m << '\t'
        << e.upper_depth_m << '\t' << e.lower_depth_m << '\t' << e.iou << '\t' << e.l << '\t'
        << e.upper_visible << '\t' << e.lower_visible << '\t' << e.upper_area_px << '\t'
        << e.lower_area_px << '\t' << e.upper_occludes_lower << '\t' << e.lower_occludes_upper
        << '\n';
  }
  return out.str();
}

std::string RelationErrorsSummary(const std::vector<RelationError>& errors, int n) {
  std::map<std::string, int> counts;
  for (const RelationError& e : errors) {
    const std::string kind = e.false_positive ? "fp" : "fn";
    const std::string contact = e.contact_px > 0 ? "touching" : "apart";
    const std::string occl = e.upper_occludes_lower ? "upper-occludes-lower" : "no-occlusion";
    ++counts[kind + " total"];
    ++counts[kind + " other=" + e.other];
    ++counts[kind + " " + contact + ", " + occl];
  }
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(3);
  out << "above/below errors: " << errors.size() << "\n";
  for (const auto& [key, count] : counts) out << "  " << key << ": " << count << "\n";
  const int shown = std::min<int>(n, static_cast<int>(errors.size()));
  if (shown > 0) {
    out << "\n| episode | step | kind | upper | lower | other | contact px | step m | depth up / "
           "low"
           " m | IoU | l | visible up / low | area up / low | truth: up occludes low |\n"
        << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  }
  for (int i = 0; i < shown; ++i) {
    const RelationError& e = errors[static_cast<size_t>(i)];
    out << "| " << e.episode << " | " << e.step << " | " << (e.false_positive ? "fp" : "fn")
        << " | " << e.upper << " " << e.upper_category << " | " << e.lower << " "
        << e.lower_category << " | " << e.other << " | " << e.contact_px << " | "
        << e.contact_step_m << " | " << e.upper_depth_m << " / " << e.lower_depth_m << " | "
        << e.iou << " | " << e.l << " | " << e.upper_visible << " / " << e.lower_visible << " | "
        << e.upper_area_px << " / " << e.lower_area_px << " | "
        << (e.upper_occludes_lower ? "yes" : "no") << " |\n";
  }
  return out.str();
}

}  // namespace mqa::eval
