#include "components/graph_store/core/dynamic_graph.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <set>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "components/common/demand.h"
#include "components/graph_store/core/assignment.h"

namespace mqa::graph_store {

using graph::BoxPx;
using graph::Detection;
using graph::Edge;
using graph::EdgeSource;
using graph::Node;
using graph::Relation;
using graph::SceneGraph;

std::string_view AlignmentModeName(AlignmentMode mode) {
  return mode == AlignmentMode::kPaper ? "paper" : "tracked";
}

AlignmentMode ParseAlignmentMode(std::string_view name) {
  if (name == "paper") return AlignmentMode::kPaper;
  if (name == "tracked") return AlignmentMode::kTracked;
  throw std::invalid_argument("alignment: expected paper|tracked, got '" + std::string(name) + "'");
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kGridCells = 28;
constexpr double kGridPx = 8;

// ---- validation -----------------------------------------------------------------

bool Finite(const BoxPx& b) {
  return std::isfinite(b.x) && std::isfinite(b.y) && std::isfinite(b.w) && std::isfinite(b.h);
}

void ValidateInput(const graph::FrameDetections& f, const graph::DepthMap& depth,
                   const std::optional<PushCore>& push, const SceneGraph& g) {
  if (f.episode_id.empty()) throw std::invalid_argument("episode_id: empty");
  if (!g.episode_id.empty() && f.episode_id != g.episode_id) {
    throw std::invalid_argument("episode_id: '" + f.episode_id + "' is not this graph's episode '" +
                                g.episode_id + "'");
  }
  if (f.step < 0) throw std::invalid_argument("step: negative");
  if (!g.episode_id.empty() && f.step <= g.step) {
    throw std::invalid_argument("step: " + std::to_string(f.step) + " is not after the last step " +
                                std::to_string(g.step));
  }
  if (f.width <= 0 || f.height <= 0) {
    throw std::invalid_argument("width/height: the image size must be positive");
  }
  if (depth.width != 0 && (depth.width != f.width || depth.height != f.height ||
                           depth.data.size() != static_cast<size_t>(depth.width) * depth.height)) {
    throw std::invalid_argument("depth: size does not match the detections' width x height");
  }
  std::set<int> ids;
  for (size_t i = 0; i < f.detections.size(); ++i) {
    const Detection& d = f.detections[i];
    const std::string where = "detections[" + std::to_string(i) + "].";
    if (!ids.insert(d.id).second) {
      throw std::invalid_argument(where + "id: duplicate id " + std::to_string(d.id));
    }
    if (d.category.empty()) throw std::invalid_argument(where + "category: empty");
    if (!Finite(d.bbox) || d.bbox.w < 0 || d.bbox.h < 0) {
      throw std::invalid_argument(where + "bbox: not finite or negative size");
    }
    if (!std::isfinite(d.score) || d.score < 0 || d.score > 1) {
      throw std::invalid_argument(where + "score: outside [0, 1]");
    }
    if (!std::isfinite(d.visible_fraction) || d.visible_fraction < 0 || d.visible_fraction > 1) {
      throw std::invalid_argument(where + "visible_fraction: outside [0, 1]");
    }
    if (!std::isfinite(d.p_W.x) || !std::isfinite(d.p_W.y) || !std::isfinite(d.p_W.z)) {
      throw std::invalid_argument(where + "p_W: not finite");
    }
    const bool no_mask = d.mask.width == 0 && d.mask.height == 0 && d.mask.data.empty();
    if (!no_mask && (d.mask.width != f.width || d.mask.height != f.height ||
                     d.mask.data.size() != static_cast<size_t>(f.width) * f.height)) {
      throw std::invalid_argument(where + "mask: size does not match width x height");
    }
  }
  if (push) {
    if (push->grid_x < 0 || push->grid_x >= kGridCells || push->grid_y < 0 ||
        push->grid_y >= kGridCells) {
      throw std::invalid_argument("push: grid cell outside 0..27");
    }
    if (push->direction < 0 || push->direction > 7) {
      throw std::invalid_argument("push: direction outside 0..7");
    }
  }
}

// ---- push geometry -----------------------------------------------------------------

struct PushPath {
  double su = 0, sv = 0;  // start pixel
  double du = 0, dv = 0;  // unit direction
  double length = 0, half_width = 0;
};

PushPath MakePath(const PushCore& p, const DynamicGraphOptions& o) {
  PushPath path;
  path.su = kGridPx * p.grid_x + 0.5 * kGridPx;
  path.sv = kGridPx * p.grid_y + 0.5 * kGridPx;
  const double a = p.direction * M_PI / 4.0;
  path.du = std::cos(a);
  path.dv = std::sin(a);
  path.length = o.push_length_px;
  path.half_width = o.push_half_width_px;
  return path;
}

// True when the box meets the swept corridor (the box projected on the push's
// axes overlaps [-w, L] along it and [-w, w] across it).
bool InCorridor(const BoxPx& b, const PushPath& p) {
  double t0 = kInf, t1 = -kInf, n0 = kInf, n1 = -kInf;
  for (double u : {b.x, b.x + b.w}) {
    for (double v : {b.y, b.y + b.h}) {
      const double t = (u - p.su) * p.du + (v - p.sv) * p.dv;
      const double n = -(u - p.su) * p.dv + (v - p.sv) * p.du;
      t0 = std::min(t0, t);
      t1 = std::max(t1, t);
      n0 = std::min(n0, n);
      n1 = std::max(n1, n);
    }
  }
  return t1 >= -p.half_width && t0 <= p.length && n1 >= -p.half_width && n0 <= p.half_width;
}

// Where an old node may be now: from its centre along `dir` for `travel` px.
struct Prediction {
  double cu = 0, cv = 0;  // old centre
  double du = 0, dv = 0;  // unit direction (0 when it stays)
  double travel = 0;      // px
};

// Distance of (u, v) to the predicted segment, and the travel at the closest point.
std::pair<double, double> DistanceToPath(const Prediction& p, double u, double v) {
  const double t = std::clamp((u - p.cu) * p.du + (v - p.cv) * p.dv, 0.0, p.travel);
  return {std::hypot(u - (p.cu + t * p.du), v - (p.cv + t * p.dv)), t};
}

BoxPx Shifted(const BoxPx& b, double du, double dv) { return BoxPx{b.x + du, b.y + dv, b.w, b.h}; }

double Area(const BoxPx& b) { return std::max(b.w, 0.0) * std::max(b.h, 0.0); }

double IntersectionArea(const BoxPx& a, const BoxPx& b) {
  const double iw = std::min(a.x + a.w, b.x + b.w) - std::max(a.x, b.x);
  const double ih = std::min(a.y + a.h, b.y + b.h) - std::max(a.y, b.y);
  return (iw > 0 && ih > 0) ? iw * ih : 0.0;
}

// The mask's pixels inside the detection's box (the box is the mask's), as row-major indices,
// ascending.
std::vector<int> MaskPixels(const Detection& d) {
  std::vector<int> pixels;
  if (d.mask.data.empty()) return pixels;
  const int u0 = std::max(static_cast<int>(std::floor(d.bbox.x)), 0);
  const int v0 = std::max(static_cast<int>(std::floor(d.bbox.y)), 0);
  const int u1 = std::min(static_cast<int>(std::ceil(d.bbox.x + d.bbox.w)), d.mask.width);
  const int v1 = std::min(static_cast<int>(std::ceil(d.bbox.y + d.bbox.h)), d.mask.height);
  for (int v = v0; v < v1; ++v) {
    for (int u = u0; u < u1; ++u) {
      if (d.mask.At(u, v)) pixels.push_back(v * d.mask.width + u);
    }
  }
  return pixels;
}

std::pair<int, int> PairOf(const Edge& e) {
  return {std::min(e.src, e.dst), std::max(e.src, e.dst)};
}

// The pixels in both of two ascending lists.
std::vector<int> SortedIntersection(const std::vector<int>& a, const std::vector<int>& b) {
  std::vector<int> out;
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

// How many pixels two ascending lists share (SortedIntersection's size, without the list).
size_t CountShared(const std::vector<int>& a, const std::vector<int>& b) {
  size_t n = 0;
  for (auto i = a.begin(), j = b.begin(); i != a.end() && j != b.end();) {
    if (*i < *j) {
      ++i;
    } else if (*j < *i) {
      ++j;
    } else {
      ++n, ++i, ++j;
    }
  }
  return n;
}

// Median depth (m) over the pixels with a finite depth; NaN when none (or no depth).
float MedianDepthOver(const std::vector<int>& pixels, const graph::DepthMap& depth) {
  std::vector<float> z;
  for (const int i : pixels) {
    if (i < static_cast<int>(depth.data.size()) && std::isfinite(depth.data[i])) {
      z.push_back(depth.data[i]);
    }
  }
  if (z.empty()) return NAN;
  std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
  return z[z.size() / 2];
}

}  // namespace

// ---- the graph ------------------------------------------------------------------

DynamicGraph::DynamicGraph(DynamicGraphOptions options) : options_(std::move(options)) {}

void DynamicGraph::Restore(SceneGraph g) {
  if (g.episode_id.empty()) throw std::invalid_argument("restore: empty episode_id");
  std::set<int> ids;
  int max_id = 0;
  for (const Node& n : g.nodes) {
    if (!ids.insert(n.id).second) {
      throw std::invalid_argument("restore: duplicate node id " + std::to_string(n.id));
    }
    max_id = std::max(max_id, n.id);
  }
  for (const Edge& e : g.edges) {
    if (!ids.count(e.src) || !ids.count(e.dst)) {
      throw std::invalid_argument("restore: edge " + std::to_string(e.src) + " -> " +
                                  std::to_string(e.dst) + " names a missing node");
    }
  }
  std::sort(g.nodes.begin(), g.nodes.end(),
            [](const Node& a, const Node& b) { return a.id < b.id; });
  // Which nodes moved when is not stored: edges already in history stay there.
  restored_history_.clear();
  for (const Edge& e : g.edges) {
    if (e.source == EdgeSource::kObservedEarlier) restored_history_.insert({e.src, e.dst, e.step});
  }
  graph_ = std::move(g);
  next_id_ = max_id + 1;
  last_assignment_.clear();
  last_moved_step_.clear();
  last_sight_.clear();      // the stored graph has no masks
  category_votes_.clear();  // nor votes: a node's next detection starts from its category
}

const SceneGraph& DynamicGraph::Update(const graph::FrameDetections& frame,
                                       const graph::DepthMap& depth,
                                       const std::optional<PushCore>& push) {
  ValidateInput(frame, depth, push, graph_);
  const std::vector<Detection>& dets = frame.detections;
  const std::vector<Node>& old_nodes = graph_.nodes;
  // The frame's own relations (in detection ids).
  const std::vector<Edge> frame_edges =
      graph::CalcFrameRelations(frame, depth, options_.relations, &relation_scratch_);

  // Predicted paths of the old nodes under the accepted push.
  const bool pushed = push && push->accepted;
  std::vector<Prediction> predicted(old_nodes.size());
  std::vector<bool> in_corridor(old_nodes.size(), false);
  for (size_t i = 0; i < old_nodes.size(); ++i) {
    Prediction& p = predicted[i];
    p.cu = old_nodes[i].bbox.CentreX();
    p.cv = old_nodes[i].bbox.CentreY();
    if (pushed) {
      const PushPath path = MakePath(*push, options_);
      if (InCorridor(old_nodes[i].bbox, path)) {
        in_corridor[i] = true;
        p.du = path.du;
        p.dv = path.dv;
        p.travel = path.length;
      }
    }
  }

  // Align: det_to_old[j] is the index of the old node detection j continues, or -1.
  std::vector<int> det_to_old(dets.size(), -1);
  if (!old_nodes.empty() && !dets.empty()) {
    if (options_.alignment == AlignmentMode::kTracked) {
      // Cost of each (old node, detection) pair; category must match.
      const int rows = static_cast<int>(old_nodes.size()), cols = static_cast<int>(dets.size());
      std::vector<double> cost(static_cast<size_t>(rows) * cols, kInf);
      for (int i = 0; i < rows; ++i) {
        const Node& o = old_nodes[i];
        for (int j = 0; j < cols; ++j) {
          const Detection& d = dets[j];
          const bool same_category = d.category == o.category;
          if (!same_category && options_.category_switch_min_iou > 1) continue;
          const auto [dist, travel] =
              DistanceToPath(predicted[i], d.bbox.CentreX(), d.bbox.CentreY());
          if (dist > options_.max_match_distance_px) continue;
          const BoxPx at = Shifted(o.bbox, travel * predicted[i].du, travel * predicted[i].dv);
          const double iou = graph::BoxIou(at, d.bbox);
          // Another category: only in (nearly) the same place, at a price.
          if (!same_category && iou < options_.category_switch_min_iou) continue;
          const double size = std::abs(std::log((Area(d.bbox) + 1.0) / (Area(o.bbox) + 1.0)));
          const double t = options_.push_length_px > 0 ? travel / options_.push_length_px : 0.0;
          cost[static_cast<size_t>(i) * cols + j] =
              dist / options_.position_scale_px + options_.iou_weight * (1.0 - iou) +
              options_.size_weight * size + 0.25 * t * t +
              (same_category ? 0.0 : options_.category_switch_cost);
        }
      }
      const Assignment a = SolveAssignment(cost, rows, cols, options_.unassigned_cost);
      for (int j = 0; j < cols; ++j) det_to_old[j] = a.col_to_row[j];
    } else {
      // Paper: the key node (most edges in this frame; ties to the smaller id).
      std::map<int, int> degree;
      for (const Edge& e : frame_edges) {
        ++degree[e.src];
        if (e.relation == Relation::kNearby) ++degree[e.dst];
      }
      size_t key = 0;
      for (size_t j = 1; j < dets.size(); ++j) {
        const int dj = degree[dets[j].id], dk = degree[dets[key].id];
        if (dj > dk || (dj == dk && dets[j].id < dets[key].id)) key = j;
      }
      // Its match: the nearest old node of its category; its displacement shifts the rest.
      double shift_u = 0, shift_v = 0;
      int key_old = -1;
      double best = kInf;
      for (size_t i = 0; i < old_nodes.size(); ++i) {
        if (old_nodes[i].category != dets[key].category) continue;
        const double dist = std::hypot(dets[key].bbox.CentreX() - predicted[i].cu,
                                       dets[key].bbox.CentreY() - predicted[i].cv);
        if (dist < best) {
          best = dist;
          key_old = static_cast<int>(i);
        }
      }
      std::vector<bool> old_used(old_nodes.size(), false);
      if (key_old >= 0) {
        det_to_old[key] = key_old;
        old_used[key_old] = true;
        shift_u = dets[key].bbox.CentreX() - predicted[key_old].cu;
        shift_v = dets[key].bbox.CentreY() - predicted[key_old].cv;
      }
      // The others: nearest pairs first around the shifted old positions.
      std::vector<std::tuple<double, size_t, size_t>> pairs;
      for (size_t j = 0; j < dets.size(); ++j) {
        if (det_to_old[j] >= 0) continue;
        for (size_t i = 0; i < old_nodes.size(); ++i) {
          if (old_used[i] || old_nodes[i].category != dets[j].category) continue;
          const double dist = std::hypot(dets[j].bbox.CentreX() - (predicted[i].cu + shift_u),
                                         dets[j].bbox.CentreY() - (predicted[i].cv + shift_v));
          if (dist <= options_.max_match_distance_px) pairs.emplace_back(dist, j, i);
        }
      }
      std::sort(pairs.begin(), pairs.end());
      for (const auto& [dist, j, i] : pairs) {
        if (det_to_old[j] >= 0 || old_used[i]) continue;
        det_to_old[j] = static_cast<int>(i);
        old_used[i] = true;
      }
    }
  }

  // Build the next graph aside, so a failure leaves this one untouched.
  SceneGraph next;
  next.episode_id = frame.episode_id;
  next.step = frame.step;
  std::map<int, Node> nodes;
  for (const Node& n : old_nodes) {
    Node kept = n;
    kept.visible_now = false;
    nodes[n.id] = kept;
  }
  std::map<int, int> det_to_id;
  std::map<int, int> moved_step = last_moved_step_;
  std::set<int> new_ids;
  int next_id = next_id_;
  // Each detection's mask pixels (ascending), by persistent id: its area, the reveal rule below
  // and the sightings kept for the next frame.
  std::map<int, std::vector<int>> pixels_now;
  std::map<int, std::map<std::string, double>> votes_now;  // of the nodes detected now
  for (size_t j = 0; j < dets.size(); ++j) {
    const Detection& d = dets[j];
    Node n;
    bool relocated = false;
    if (det_to_old[j] >= 0) {
      const Node& o = old_nodes[det_to_old[j]];
      n = o;
      if (std::hypot(d.bbox.CentreX() - o.bbox.CentreX(), d.bbox.CentreY() - o.bbox.CentreY()) >=
          options_.moved_px) {
        moved_step[o.id] = frame.step;
        relocated = true;
      }
    } else {
      n.id = next_id++;
      n.first_step = frame.step;
      new_ids.insert(n.id);
    }
    // Position history: where it was first detected, then each relocation (a node restored
    // from a version-1 graph starts its history at its next detection).
    if (relocated || n.placements.empty()) {
      n.placements.push_back(graph::Placement{frame.step, d.bbox, d.p_W});
    }
    // Category: the highest summed score over the node's detections (a restored node starts
    // from its stored category and score).
    std::map<std::string, double>& votes = votes_now[n.id];
    if (votes.empty()) {
      if (const auto it = category_votes_.find(n.id); it != category_votes_.end()) {
        votes = it->second;
      } else if (det_to_old[j] >= 0) {
        votes[n.category] = n.score;
      }
    }
    votes[d.category] += d.score;
    std::string best = votes.count(n.category) ? n.category : d.category;
    for (const auto& [category, total] : votes) {
      if (total > votes.at(best)) best = category;  // ties keep the node's category
    }
    n.category = best;
    n.score = d.score;
    n.bbox = d.bbox;
    std::vector<int>& pixels = pixels_now[n.id];
    pixels = MaskPixels(d);
    n.mask_area_px = static_cast<int>(pixels.size());
    n.visible_fraction = d.visible_fraction;
    n.max_visible_fraction = std::max(n.max_visible_fraction, d.visible_fraction);
    n.p_W = d.p_W;
    n.last_step = frame.step;
    n.seen = n.seen || d.visible_fraction >= options_.seen_threshold;
    n.visible_now = true;
    det_to_id[d.id] = n.id;
    nodes[n.id] = n;
  }
  MQA_DEMAND(det_to_id.size() == dets.size());

  // Refuted: detected at one step only, missed now where the frame shows the same surface.
  std::set<int> refuted;
  if (options_.drop_refuted && depth.width > 0) {
    for (size_t i = 0; i < old_nodes.size(); ++i) {
      const Node& n = nodes.at(old_nodes[i].id);
      const auto sight = last_sight_.find(n.id);
      if (n.visible_now || n.first_step != n.last_step || in_corridor[i] ||
          sight == last_sight_.end()) {
        continue;
      }
      const float now = MedianDepthOver(sight->second.pixels, depth);
      if (std::isfinite(now) && std::isfinite(sight->second.depth_m) &&
          std::abs(now - sight->second.depth_m) <= options_.refute_depth_m) {
        refuted.insert(n.id);
      }
    }
    for (const int id : refuted) nodes.erase(id);
  }

  // Edges of this frame, in persistent ids.
  std::vector<Edge> edges;
  std::set<std::pair<int, int>> related, stacked_now;
  for (Edge e : frame_edges) {
    e.src = det_to_id.at(e.src);
    e.dst = det_to_id.at(e.dst);
    if (e.relation == Relation::kNearby && e.src > e.dst) std::swap(e.src, e.dst);
    related.insert(PairOf(e));
    if (e.relation != Relation::kNearby) stacked_now.insert(PairOf(e));
    edges.push_back(e);
  }
  // Older edges: kept as history unless this frame contradicts them.
  auto moved_since = [&](int id, int step) {
    const auto it = moved_step.find(id);
    return it != moved_step.end() && it->second > step;
  };
  std::set<std::pair<int, int>> kept_stacked;  // pairs with an older above/below kept
  for (const Edge& e : graph_.edges) {
    const std::pair<int, int> pair = PairOf(e);
    if (refuted.count(e.src) || refuted.count(e.dst)) continue;
    const bool both_visible = nodes.at(e.src).visible_now && nodes.at(e.dst).visible_now;
    // (An inferred edge describes the state before its push: only an observation replaces it.)
    const bool history =
        e.source == EdgeSource::kInferred || restored_history_.count({e.src, e.dst, e.step}) > 0;
    const bool moved = moved_since(e.src, e.step) || moved_since(e.dst, e.step);
    if (related.count(pair)) {
      // This frame relates the pair. It replaces the older edge, except that "A lay under B"
      // stays history beside "nearby" once a push has moved one of them (B pushed off A and
      // left beside it).
      const bool separated =
          e.relation != Relation::kNearby && !stacked_now.count(pair) && (history || moved);
      if (!separated) continue;
    } else if (!history && both_visible && !moved) {
      continue;
    }
    Edge kept = e;
    if (kept.source == EdgeSource::kObservedNow) kept.source = EdgeSource::kObservedEarlier;
    if (kept.relation != Relation::kNearby) kept_stacked.insert(pair);
    edges.push_back(kept);
  }
  // Inferred: a push moved B away and A shows where B lay.
  if (pushed) {
    std::set<std::pair<int, int>> inferred;
    for (size_t i = 0; i < old_nodes.size(); ++i) {
      const Node& b_old = old_nodes[i];
      if (refuted.count(b_old.id)) continue;
      const Node& b_now = nodes.at(b_old.id);
      const bool moved =
          b_now.visible_now && moved_step.count(b_old.id) && moved_step.at(b_old.id) == frame.step;
      const bool gone = !b_now.visible_now && b_old.visible_now && in_corridor[i];
      if (!moved && !gone) continue;
      for (const auto& [a_id, a] : nodes) {
        if (a_id == b_old.id || !a.visible_now) continue;
        const Node* a_old = graph_.FindNode(a_id);
        const std::pair<int, int> pair{std::min(a_id, b_old.id), std::max(a_id, b_old.id)};
        if (stacked_now.count(pair) || kept_stacked.count(pair)) continue;
        // By boxes: A is new, was hidden, or grew by a fifth, inside B's previous box.
        const bool revealed = new_ids.count(a_id) || (a_old && !a_old->visible_now) ||
                              (a_old && a.mask_area_px >= 1.2 * a_old->mask_area_px &&
                               a.mask_area_px > a_old->mask_area_px);
        const double a_area = Area(a.bbox);
        const bool by_box =
            revealed && a_area > 0 &&
            IntersectionArea(a.bbox, b_old.bbox) >= options_.min_reveal_overlap * a_area;
        // By pixels: A stayed put and now shows on pixels where B was seen at the last frame,
        // no nearer to the camera than B was. This catches a small B on a large A (a key on a
        // clock), whose removal grows A by little.
        bool by_pixels = false;
        if (!by_box && options_.reveal_min_px > 0 && a_old && a_old->visible_now &&
            b_old.visible_now) {
          const auto b_sight = last_sight_.find(b_old.id);
          const auto a_sight = last_sight_.find(a_id);
          if (b_sight != last_sight_.end() && a_sight != last_sight_.end()) {
            const std::vector<int>& a_pixels = pixels_now.at(a_id);
            const std::vector<int> shown = SortedIntersection(a_pixels, b_sight->second.pixels);
            const size_t kept = CountShared(a_pixels, a_sight->second.pixels);
            const bool stayed = 2 * kept >= a_sight->second.pixels.size();
            if (stayed && static_cast<int>(shown.size()) >= options_.reveal_min_px) {
              const float z_shown = MedianDepthOver(shown, depth);
              const float z_b = b_sight->second.depth_m;
              by_pixels = !std::isfinite(z_shown) || !std::isfinite(z_b) ||
                          z_shown >= z_b - options_.reveal_depth_tolerance_m;
            }
          }
        }
        if (!by_box && !by_pixels) continue;
        kept_stacked.insert(pair);
        inferred.insert(pair);
        edges.push_back(Edge{a_id, b_old.id, Relation::kBelow, frame.step, EdgeSource::kInferred});
        edges.push_back(Edge{b_old.id, a_id, Relation::kAbove, frame.step, EdgeSource::kInferred});
      }
    }
    // An inference replaces the pair's older "nearby" (a depth step too small to see at the time).
    std::erase_if(edges, [&](const Edge& e) {
      return e.relation == Relation::kNearby && e.source != EdgeSource::kObservedNow &&
             inferred.count(PairOf(e)) > 0;
    });
  }
  std::sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) {
    return std::tie(a.src, a.dst, a.relation) < std::tie(b.src, b.dst, b.relation);
  });
  for (auto& [id, n] : nodes) next.nodes.push_back(std::move(n));
  next.edges = std::move(edges);

  // Where each detected node was seen (for refutation and the reveal rule at later frames).
  std::map<int, LastSight> sight = last_sight_;
  for (const int id : refuted) sight.erase(id);
  for (auto& [id, pixels] : pixels_now) {
    const float z = MedianDepthOver(pixels, depth);
    sight[id] = LastSight{std::move(pixels), z};
  }

  std::map<int, std::map<std::string, double>> category_votes = category_votes_;
  for (const int id : refuted) category_votes.erase(id);
  for (auto& [id, votes] : votes_now) category_votes[id] = std::move(votes);

  // Commit (nothing below throws).
  last_sight_ = std::move(sight);
  category_votes_ = std::move(category_votes);
  graph_ = std::move(next);
  last_assignment_ = std::move(det_to_id);
  last_moved_step_ = std::move(moved_step);
  next_id_ = next_id;
  return graph_;
}

}  // namespace mqa::graph_store
