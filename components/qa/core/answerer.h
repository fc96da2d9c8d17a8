#pragma once
// Answering a question program from the final dynamic scene graph (pure C++,
// no DDS). The dynamic graph remembers every object seen at any step, so
// every node counts, hidden now or not.
//
//   COUNT(A)            the number of nodes of A.
//   EXIST(A)            two ways, both reported: breadth-first search from the
//                       key node (the node with the most edges, ties to the
//                       lowest id) over edges of any relation, as in the paper
//                       (Deng et al., "Answer Prediction"), and a direct lookup
//                       of the nodes of A. The answer is the LOOKUP's: BFS
//                       cannot reach a node with no edge path to the key node
//                       (an isolated object, a second cluster), and such a node
//                       was still seen. `bfs_differs` flags where they disagree.
//   SPATIAL_YESNO(A,B)  "yes" iff some A node is under some B node by an edge
//                       (any source: observed now, earlier, or inferred).
//   SPATIAL_WHAT(A)     the category of the nodes under the A node(s);
//                       "nothing" when none; with several categories the one
//                       with the most nodes, ties to the lowest node id.
// A missing reference object (B of SPATIAL_YESNO, A of SPATIAL_WHAT) answers
// "no" / "nothing" and says so in `note`.
//
// Evidence (persistent node ids, ascending, unique):
//   COUNT / EXIST       the nodes of A (empty when none).
//   SPATIAL_YESNO       yes: every A node under a B node and those B nodes;
//                       no: the B nodes that were examined.
//   SPATIAL_WHAT        the A node(s) and the nodes of the answered category under them.

#include <optional>
#include <string>
#include <vector>

#include "components/common/questions/program.h"
#include "components/common/scene_graph/scene_graph.h"

namespace mqa::qa {

struct AnswerResult {
  questions::Program program;
  std::string answer;             // "yes", "no", "3", "pen", "nothing"
  std::vector<int> evidence_ids;  // persistent node ids, ascending
  int graph_step = 0;             // the step of the graph answered from
  std::string episode_id;         // the graph's
  std::string note;               // "" or why the answer is what it is

  // EXIST only: both methods and where they differ.
  std::optional<bool> exist_by_bfs;
  std::optional<bool> exist_by_lookup;
  bool bfs_differs = false;
  int key_node_id = -1;  // -1: empty graph
};

// The node with the most edges (ties: lowest id); -1 for a graph without nodes.
int KeyNode(const graph::SceneGraph& graph);
// Ids reachable from `start` over edges of any relation and direction
// (including `start`), ascending. Empty when `start` is not a node.
std::vector<int> BreadthFirstFrom(const graph::SceneGraph& graph, int start);

// Throws std::invalid_argument for a program without its arguments.
AnswerResult AnswerQuestion(const questions::Program& program, const graph::SceneGraph& graph);

}  // namespace mqa::qa
