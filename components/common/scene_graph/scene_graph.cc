#include "components/common/scene_graph/scene_graph.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "components/common/scene_graph/detection.h"

namespace mqa::graph {

// ---- names -----------------------------------------------------------------------

std::string_view EdgeSourceName(EdgeSource source) {
  switch (source) {
    case EdgeSource::kObservedNow:
      return "now";
    case EdgeSource::kObservedEarlier:
      return "earlier";
    case EdgeSource::kInferred:
      return "inferred";
  }
  return "now";
}

EdgeSource ParseEdgeSource(std::string_view name) {
  if (name == "now") return EdgeSource::kObservedNow;
  if (name == "earlier") return EdgeSource::kObservedEarlier;
  if (name == "inferred") return EdgeSource::kInferred;
  throw std::invalid_argument("edge source: expected now|earlier|inferred, got '" +
                              std::string(name) + "'");
}

int Mask::Area() const {
  int n = 0;
  for (uint8_t value : data) n += value != 0 ? 1 : 0;
  return n;
}

// ---- queries ---------------------------------------------------------------------

const Node* SceneGraph::FindNode(int id) const {
  for (const Node& node : nodes) {
    if (node.id == id) return &node;
  }
  return nullptr;
}

std::vector<int> SceneGraph::NodesOf(std::string_view category) const {
  std::vector<int> ids;
  for (const Node& node : nodes) {
    if (node.category == category) ids.push_back(node.id);
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

bool SceneGraph::IsUnder(int lower, int upper) const {
  for (const Edge& e : edges) {
    if (e.relation == Relation::kBelow && e.src == lower && e.dst == upper) return true;
    if (e.relation == Relation::kAbove && e.src == upper && e.dst == lower) return true;
  }
  return false;
}

std::vector<int> SceneGraph::NodesUnder(int upper) const {
  std::vector<int> ids;
  for (const Edge& e : edges) {
    if (e.relation == Relation::kBelow && e.dst == upper) ids.push_back(e.src);
    if (e.relation == Relation::kAbove && e.src == upper) ids.push_back(e.dst);
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

int SceneGraph::Degree(int id) const {
  int n = 0;
  for (const Edge& e : edges) n += (e.src == id || e.dst == id) ? 1 : 0;
  return n;
}

// ---- JSON ------------------------------------------------------------------------

namespace {

using nlohmann::json;

// Reads a required member of `object`, naming `where.key` when absent or mistyped.
template <class T>
T Get(const json& object, const char* key, const std::string& where) {
  const auto it = object.find(key);
  if (it == object.end()) {
    throw std::invalid_argument("scene graph json: missing '" + where + "." + key + "'");
  }
  try {
    return it->get<T>();
  } catch (const json::exception&) {
    throw std::invalid_argument("scene graph json: bad type of '" + where + "." + key + "'");
  }
}

// A fixed-size array of numbers (bbox, p_W).
std::vector<double> GetNumbers(const json& object, const char* key, const std::string& where,
                               size_t size) {
  std::vector<double> v = Get<std::vector<double>>(object, key, where);
  if (v.size() != size) {
    throw std::invalid_argument("scene graph json: '" + where + "." + key + "' needs " +
                                std::to_string(size) + " numbers");
  }
  return v;
}

}  // namespace

std::string ToJson(const SceneGraph& graph, int indent) {
  json j;
  j["version"] = kSceneGraphJsonVersion;
  j["episode_id"] = graph.episode_id;
  j["step"] = graph.step;
  json nodes = json::array();
  for (const Node& n : graph.nodes) {
    json placements = json::array();
    for (const Placement& p : n.placements) {
      placements.push_back({{"step", p.step},
                            {"bbox", {p.bbox.x, p.bbox.y, p.bbox.w, p.bbox.h}},
                            {"p_W", {p.p_W.x, p.p_W.y, p.p_W.z}}});
    }
    nodes.push_back({{"id", n.id},
                     {"category", n.category},
                     {"score", n.score},
                     {"bbox", {n.bbox.x, n.bbox.y, n.bbox.w, n.bbox.h}},
                     {"mask_area_px", n.mask_area_px},
                     {"visible_fraction", n.visible_fraction},
                     {"max_visible_fraction", n.max_visible_fraction},
                     {"p_W", {n.p_W.x, n.p_W.y, n.p_W.z}},
                     {"first_step", n.first_step},
                     {"last_step", n.last_step},
                     {"seen", n.seen},
                     {"visible_now", n.visible_now},
                     {"placements", std::move(placements)}});
  }
  j["nodes"] = std::move(nodes);
  json edges = json::array();
  for (const Edge& e : graph.edges) {
    edges.push_back({{"src", e.src},
                     {"dst", e.dst},
                     {"relation", RelationName(e.relation)},
                     {"step", e.step},
                     {"source", EdgeSourceName(e.source)}});
  }
  j["edges"] = std::move(edges);
  return j.dump(indent);
}

SceneGraph SceneGraphFromJson(std::string_view text) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw std::invalid_argument(std::string("scene graph json: ") + e.what());
  }
  if (!j.is_object()) throw std::invalid_argument("scene graph json: not an object");
  const int version = Get<int>(j, "version", "graph");
  if (version != 1 && version != kSceneGraphJsonVersion) {
    throw std::invalid_argument("scene graph json: unsupported version " + std::to_string(version));
  }
  SceneGraph g;
  g.episode_id = Get<std::string>(j, "episode_id", "graph");
  g.step = Get<int>(j, "step", "graph");
  // Nodes.
  const json nodes = Get<json>(j, "nodes", "graph");
  if (!nodes.is_array()) throw std::invalid_argument("scene graph json: 'graph.nodes' not a list");
  for (size_t i = 0; i < nodes.size(); ++i) {
    const json& jn = nodes[i];
    const std::string where = "nodes[" + std::to_string(i) + "]";
    Node n;
    n.id = Get<int>(jn, "id", where);
    n.category = Get<std::string>(jn, "category", where);
    n.score = Get<double>(jn, "score", where);
    const std::vector<double> b = GetNumbers(jn, "bbox", where, 4);
    n.bbox = BoxPx{b[0], b[1], b[2], b[3]};
    n.mask_area_px = Get<int>(jn, "mask_area_px", where);
    n.visible_fraction = Get<double>(jn, "visible_fraction", where);
    n.max_visible_fraction = Get<double>(jn, "max_visible_fraction", where);
    const std::vector<double> p = GetNumbers(jn, "p_W", where, 3);
    n.p_W = Vec3{p[0], p[1], p[2]};
    n.first_step = Get<int>(jn, "first_step", where);
    n.last_step = Get<int>(jn, "last_step", where);
    n.seen = Get<bool>(jn, "seen", where);
    n.visible_now = Get<bool>(jn, "visible_now", where);
    if (version >= 2) {
      const json placements = Get<json>(jn, "placements", where);
      if (!placements.is_array()) {
        throw std::invalid_argument("scene graph json: '" + where + ".placements' not a list");
      }
      for (size_t k = 0; k < placements.size(); ++k) {
        const std::string at = where + ".placements[" + std::to_string(k) + "]";
        Placement pl;
        pl.step = Get<int>(placements[k], "step", at);
        const std::vector<double> pb = GetNumbers(placements[k], "bbox", at, 4);
        pl.bbox = BoxPx{pb[0], pb[1], pb[2], pb[3]};
        const std::vector<double> pp = GetNumbers(placements[k], "p_W", at, 3);
        pl.p_W = Vec3{pp[0], pp[1], pp[2]};
        n.placements.push_back(pl);
      }
    }
    g.nodes.push_back(std::move(n));
  }
  // Edges.
  const json edges = Get<json>(j, "edges", "graph");
  if (!edges.is_array()) throw std::invalid_argument("scene graph json: 'graph.edges' not a list");
  for (size_t i = 0; i < edges.size(); ++i) {
    const json& je = edges[i];
    const std::string where = "edges[" + std::to_string(i) + "]";
    Edge e;
    e.src = Get<int>(je, "src", where);
    e.dst = Get<int>(je, "dst", where);
    e.relation = ParseRelation(Get<std::string>(je, "relation", where));
    e.step = Get<int>(je, "step", where);
    e.source = ParseEdgeSource(Get<std::string>(je, "source", where));
    g.edges.push_back(e);
  }
  return g;
}

// ---- DOT -------------------------------------------------------------------------

namespace {

// Graphviz double-quoted string.
std::string Quote(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

std::string ToDot(const SceneGraph& graph) {
  std::ostringstream out;
  out << "digraph "
      << Quote("scene_graph " + graph.episode_id + " step " + std::to_string(graph.step)) << " {\n";
  for (const Node& n : graph.nodes) {
    out << "  n" << n.id << " [label=" << Quote(std::to_string(n.id) + ": " + n.category);
    if (!n.visible_now) out << ", color=grey, fontcolor=grey";
    out << "];\n";
  }
  for (const Edge& e : graph.edges) {
    out << "  n" << e.src << " -> n" << e.dst << " [label=" << Quote(RelationName(e.relation));
    if (e.source == EdgeSource::kObservedEarlier) out << ", style=dashed";
    if (e.source == EdgeSource::kInferred) out << ", style=dotted";
    if (e.relation == Relation::kNearby) out << ", dir=none";
    out << "];\n";
  }
  out << "}\n";
  return out.str();
}

}  // namespace mqa::graph
