#include "components/planner/core/graph_planner.h"

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <vector>

namespace mqa::planner {
namespace {

using graph::Node;
using graph::Relation;
using graph::SceneGraph;
using questions::QuestionType;

bool IsSeen(const Node& n, const GraphPlannerOptions& o) {
  return n.seen || n.max_visible_fraction >= o.seen_threshold;
}

// Visible nodes lying on `id` (by an edge observed in this frame), topmost first: the one
// with the most nodes under it comes first.
std::vector<int> VisibleOccluders(const SceneGraph& g, int id) {
  std::vector<int> out;
  for (const auto& e : g.edges) {
    if (e.source != graph::EdgeSource::kObservedNow) continue;
    int upper = 0;
    if (e.relation == Relation::kAbove && e.dst == id) upper = e.src;
    if (e.relation == Relation::kBelow && e.src == id) upper = e.dst;
    const Node* n = upper != 0 ? g.FindNode(upper) : nullptr;
    if (n != nullptr && n->visible_now && std::find(out.begin(), out.end(), upper) == out.end()) {
      out.push_back(upper);
    }
  }
  std::stable_sort(out.begin(), out.end(),
                   [&](int a, int b) { return g.NodesUnder(a).size() > g.NodesUnder(b).size(); });
  return out;
}

// The best admissible push of node `id` off `keep_clear`, skipping failed directions.
std::optional<GridPush> PushOff(const SceneGraph& g, int id, const graph::BoxPx& keep_clear,
                                const PlannerMemory& memory) {
  const Node* n = g.FindNode(id);
  if (n == nullptr || !n->visible_now) return std::nullopt;
  std::vector<graph::BoxPx> others;
  for (const auto& o : g.nodes) {
    if (o.id != id && o.visible_now) others.push_back(o.bbox);
  }
  for (const auto& c : CandidatePushes(n->bbox, keep_clear, others)) {
    if (memory.failed.count({id, c.push.direction}) == 0) return c.push;
  }
  return std::nullopt;
}

// Uncover `target`: push its topmost visible occluder off the target's box.
std::optional<PlanStep> Uncover(const SceneGraph& g, int target, const PlannerMemory& memory,
                                const std::string& why) {
  const Node* t = g.FindNode(target);
  if (t == nullptr) return std::nullopt;
  for (int occluder : VisibleOccluders(g, target)) {
    if (auto push = PushOff(g, occluder, t->bbox, memory)) {
      PlanStep s;
      s.push = *push;
      s.pushed_node = occluder;
      s.target_node = target;
      s.reason =
          why + ": push node " + std::to_string(occluder) + " off node " + std::to_string(target);
      return s;
    }
  }
  return std::nullopt;
}

// Push `id` off its own box (to see what lies under it), once.
std::optional<PlanStep> PushAway(const SceneGraph& g, int id, const PlannerMemory& memory,
                                 const std::string& why) {
  if (memory.pushed.count(id) != 0) return std::nullopt;
  const Node* n = g.FindNode(id);
  if (n == nullptr) return std::nullopt;
  if (auto push = PushOff(g, id, n->bbox, memory)) {
    PlanStep s;
    s.push = *push;
    s.pushed_node = id;
    s.reason = why + ": push node " + std::to_string(id) + " away to uncover what lies under it";
    return s;
  }
  return std::nullopt;
}

// Explore: the largest unexplored pile, then the largest unexplored object.
std::optional<PlanStep> Explore(const SceneGraph& g, const PlannerMemory& memory,
                                const GraphPlannerOptions& o, const std::string& why) {
  std::vector<const Node*> piles, objects;
  for (const auto& n : g.nodes) {
    if (!n.visible_now || memory.pushed.count(n.id) != 0) continue;
    if (!g.NodesUnder(n.id).empty()) piles.push_back(&n);
    if (n.bbox.Area() >= o.min_explore_area_px) objects.push_back(&n);
  }
  const auto larger_pile = [&](const Node* a, const Node* b) {
    const size_t ua = g.NodesUnder(a->id).size(), ub = g.NodesUnder(b->id).size();
    if (ua != ub) return ua > ub;
    if (a->bbox.Area() != b->bbox.Area()) return a->bbox.Area() > b->bbox.Area();
    return a->id < b->id;
  };
  const auto larger = [](const Node* a, const Node* b) {
    if (a->bbox.Area() != b->bbox.Area()) return a->bbox.Area() > b->bbox.Area();
    return a->id < b->id;
  };
  std::sort(piles.begin(), piles.end(), larger_pile);
  std::sort(objects.begin(), objects.end(), larger);
  for (const auto* list : {&piles, &objects}) {
    for (const Node* n : *list) {
      if (auto s = PushAway(g, n->id, memory, why)) return s;
    }
  }
  return std::nullopt;
}

PlanStep Stop(std::string reason) {
  PlanStep s;
  s.stop = true;
  s.reason = std::move(reason);
  return s;
}

// The most visible node of a list first.
std::vector<int> ByVisibility(const SceneGraph& g, std::vector<int> ids) {
  std::stable_sort(ids.begin(), ids.end(), [&](int a, int b) {
    return g.FindNode(a)->max_visible_fraction > g.FindNode(b)->max_visible_fraction;
  });
  return ids;
}

// SPATIAL: the reference node `ref` must be seen and the area under it uncovered.
PlanStep PlanSpatial(const SceneGraph& g, const std::string& ref_category,
                     const std::string& lower_category, const PlannerMemory& memory,
                     const GraphPlannerOptions& o) {
  const std::vector<int> refs = ByVisibility(g, g.NodesOf(ref_category));
  if (refs.empty()) {
    if (auto s = Explore(g, memory, o, "looking for the " + ref_category)) return *s;
    return Stop("no " + ref_category + " found and nothing left to uncover");
  }
  const int ref = refs.front();
  const Node& r = *g.FindNode(ref);
  if (!IsSeen(r, o)) {
    if (auto s = Uncover(g, ref, memory, "the " + ref_category + " is partly hidden")) return *s;
  }
  for (int under : g.NodesUnder(ref)) {
    const Node* u = g.FindNode(under);
    if (lower_category.empty() || (u != nullptr && u->category == lower_category)) {
      return Stop("node " + std::to_string(under) + " (" + (u ? u->category : "?") +
                  ") is under the " + ref_category);
    }
  }
  if (auto s = PushAway(g, ref, memory, "what is under the " + ref_category)) return *s;
  return Stop(memory.pushed.count(ref) != 0
                  ? "the area under the " + ref_category + " is uncovered"
                  : "the " + ref_category + " cannot be pushed; answering from what is seen");
}

}  // namespace

std::vector<int> MovedAt(const SceneGraph& g, int step) {
  std::vector<int> out;
  for (const graph::Node& n : g.nodes) {
    if (n.placements.size() > 1 && n.placements.back().step == step) out.push_back(n.id);
  }
  return out;
}

PlanStep PlanGraphStep(const questions::Program& program, const SceneGraph& g,
                       const PlannerMemory& memory, const GraphPlannerOptions& o) {
  if (program.a.empty()) throw std::invalid_argument("planner: program has no object category");
  switch (program.type) {
    case QuestionType::kExist:
    case QuestionType::kCount: {
      const std::vector<int> nodes = ByVisibility(g, g.NodesOf(program.a));
      std::vector<int> unseen;
      for (int id : nodes) {
        if (!IsSeen(*g.FindNode(id), o)) unseen.push_back(id);
      }
      if (program.type == QuestionType::kExist && unseen.size() < nodes.size()) {
        return Stop("a " + program.a + " is seen");
      }
      for (int id : unseen) {
        if (auto s = Uncover(g, id, memory, "node " + std::to_string(id) + " is partly hidden")) {
          return *s;
        }
      }
      if (auto s = Explore(g, memory, o, "looking for more " + program.a)) return *s;
      return Stop("nothing left to uncover");
    }
    case QuestionType::kSpatialYesNo:
      if (program.b.empty()) throw std::invalid_argument("planner: SPATIAL_YESNO without B");
      return PlanSpatial(g, program.b, program.a, memory, o);
    case QuestionType::kSpatialWhat:
      return PlanSpatial(g, program.a, "", memory, o);
  }
  throw std::invalid_argument("planner: unknown question type");
}

}  // namespace mqa::planner
