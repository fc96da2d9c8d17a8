#pragma once
// The scene graph: one type shared by perception's consumers (graph store,
// planner, QA service) and by evaluation, which builds the same type from the
// simulator's truth. Pure data plus JSON (versioned) and DOT codecs. No DDS.
//
// Nodes are objects with a persistent id (stable across the steps of an
// episode in the dynamic graph); edges are `src relation dst`:
//   kAbove:  src lies on top of dst (dst is under src)
//   kBelow:  src lies under dst
//   kNearby: close in the image, not stacked (listed once, src < dst)
// Above/below edges are stored once each way (a above b and b below a).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "components/common/scene_graph/relation.h"

namespace mqa::graph {

// An axis-aligned box in image pixels (x right, y down), [x, x + w) x [y, y + h).
struct BoxPx {
  double x = 0, y = 0, w = 0, h = 0;
  double Area() const { return w * h; }
  double CentreX() const { return x + 0.5 * w; }
  double CentreY() const { return y + 0.5 * h; }
  bool operator==(const BoxPx&) const = default;
};

struct Vec3 {
  double x = 0, y = 0, z = 0;
  bool operator==(const Vec3&) const = default;
};

// How an edge is known (idl EDGE_*).
enum class EdgeSource { kObservedNow, kObservedEarlier, kInferred };
std::string_view EdgeSourceName(EdgeSource source);  // "now", "earlier", "inferred"
EdgeSource ParseEdgeSource(std::string_view name);

// Where a node was seen at a step: its box and 3-D position then.
struct Placement {
  int step = 0;
  BoxPx bbox;
  Vec3 p_W;  // metres, world frame
  bool operator==(const Placement&) const = default;
};

struct Node {
  int id = 0;  // persistent id
  std::string category;
  double score = 0;
  BoxPx bbox;                       // at the last step it was detected
  int mask_area_px = 0;             // visible mask pixels at the last detection
  double visible_fraction = 0;      // estimated, at the last detection
  double max_visible_fraction = 0;  // over every step
  Vec3 p_W;                         // metres, world frame, at the last detection
  int first_step = 0;
  int last_step = 0;
  bool seen = false;         // visible fraction >= the seen threshold at some step
  bool visible_now = false;  // detected in the frame of the graph's step
  // Its relocations (position history), oldest first: where it was first detected, then one
  // entry for each step at which it was detected moved (the dynamic graph's moved_px) since its
  // previous detection. Empty for a node read from JSON version 1 (not recorded then).
  std::vector<Placement> placements;
  // Moves recorded: placements.size() - 1 (0 when none or not recorded).
  int Relocations() const {
    return placements.empty() ? 0 : static_cast<int>(placements.size()) - 1;
  }
  bool operator==(const Node&) const = default;
};

struct Edge {
  int src = 0;
  int dst = 0;
  Relation relation = Relation::kNearby;
  int step = 0;  // when it was (last) observed or inferred
  EdgeSource source = EdgeSource::kObservedNow;
  bool operator==(const Edge&) const = default;
};

struct SceneGraph {
  std::string episode_id;
  int step = 0;
  std::vector<Node> nodes;  // sorted by id
  std::vector<Edge> edges;

  const Node* FindNode(int id) const;  // nullptr when absent
  // Ids of nodes of `category`, ascending.
  std::vector<int> NodesOf(std::string_view category) const;
  // True when `lower` is under `upper` by an edge (either spelling).
  bool IsUnder(int lower, int upper) const;
  // Ids under `upper`, ascending, unique.
  std::vector<int> NodesUnder(int upper) const;
  // Edges touching `id` (either end).
  int Degree(int id) const;
  bool operator==(const SceneGraph&) const = default;
};

// Version 2 added the nodes' "placements"; version 1 is still read (placements empty).
inline constexpr int kSceneGraphJsonVersion = 2;

// {"version":2,"episode_id":..,"step":..,"nodes":[{"id",..,"bbox":[x,y,w,h],"p_W":[x,y,z],..,
//    "placements":[{"step","bbox":[x,y,w,h],"p_W":[x,y,z]}]}],
//  "edges":[{"src","dst","relation":"above","step","source":"now"}]}.
std::string ToJson(const SceneGraph& graph, int indent = -1);
// Reads version 1 or 2. Throws std::invalid_argument naming the bad field (or an unsupported
// version).
SceneGraph SceneGraphFromJson(std::string_view json);
// Graphviz: nodes labelled "id: category", edges labelled by relation; earlier
// edges dashed, inferred dotted, hidden nodes grey.
std::string ToDot(const SceneGraph& graph);

}  // namespace mqa::graph
