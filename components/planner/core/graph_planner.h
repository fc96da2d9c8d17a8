#pragma once
// The `graph` planner: no learning. It reads the estimated dynamic scene graph
// (never the simulator's truth) and the parsed question, and either stops (the
// question's evidence is in the graph) or pushes one object.
//
// Evidence, on the estimated graph (the oracle's rule, questions/answerability.h,
// applied to what perception found; a node is seen when its estimated visible
// fraction reached the seen threshold at some step):
//   EXIST(A)            some A node is seen
//   COUNT(A)            every A node is seen, and no pile is left unexplored
//   SPATIAL_YESNO(A, B) B is seen, and either an A node is under B by an edge, or B
//                       has been pushed off (the area under it uncovered)
//   SPATIAL_WHAT(A)     A is seen, and either a node is under A by an edge, or A has
//                       been pushed off
// When it is missing, in this order:
//   1. a reference object that is partly seen (B, resp. A, or an unseen A node for
//      EXIST/COUNT, the most visible first): push its topmost occluder off it;
//   2. a reference object not yet pushed (SPATIAL): push it off its own box;
//   3. no reference node at all, or COUNT/EXIST with nothing partly seen: explore the
//      largest unexplored pile (a visible node lying on others, most below it first,
//      then the largest box); then the largest unexplored visible object (it may hide one);
//   4. nothing left: stop ("nothing left to uncover").
// A push that the driver refused is recorded in the memory as (node, direction) and never
// proposed again; an accepted one marks its node pushed (the callers, `mqa eval qa` and the
// planner node, keep the memory). A push that was accepted but moved nothing is not told
// apart: its node counts as pushed.

#include <set>
#include <string>
#include <utility>
#include <vector>

#include "components/common/questions/program.h"
#include "components/common/scene_graph/scene_graph.h"
#include "components/planner/core/push_geometry.h"

namespace mqa::planner {

struct GraphPlannerOptions {
  double seen_threshold = 0.5;  // as questions::kDefaultSeenThreshold
  // Objects smaller than this (px^2 of box) are not explored as possible hiding places.
  double min_explore_area_px = 400.0;
};

// What the planner remembers over one exploration.
struct PlannerMemory {
  std::set<std::pair<int, int>> failed;  // (node id, direction) the driver refused
  std::set<int> pushed;                  // nodes pushed off already
};

struct PlanStep {
  bool stop = false;
  std::string reason;   // why it stops, or what the push is for
  GridPush push;        // when !stop
  int pushed_node = 0;  // the node the push moves
  int target_node = 0;  // the node it uncovers (0: exploring)
};

// The nodes a push moved, read off the estimated graph: those with a placement recorded at
// `step` after an earlier one (the dynamic graph records a relocation when a node's box centre
// moved). A planner that does not know which node its push moved (the learned one) records
// these as PlannerMemory::pushed, so the evidence rule below knows what was pushed off.
std::vector<int> MovedAt(const graph::SceneGraph& graph, int step);

// Throws std::invalid_argument for a program with an empty category.
PlanStep PlanGraphStep(const questions::Program& program, const graph::SceneGraph& graph,
                       const PlannerMemory& memory, const GraphPlannerOptions& options = {});

}  // namespace mqa::planner
