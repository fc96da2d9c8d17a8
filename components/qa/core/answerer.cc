#include "components/qa/core/answerer.h"

#include <algorithm>
#include <deque>
#include <map>
#include <set>
#include <stdexcept>

namespace mqa::qa {

using questions::QuestionType;

namespace {

void SortUnique(std::vector<int>& ids) {
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
}

std::string Join(const std::vector<int>& ids) {
  std::string out;
  for (const int id : ids) out += (out.empty() ? "" : ", ") + std::to_string(id);
  return out;
}

}  // namespace

int KeyNode(const graph::SceneGraph& graph) {
  // Count edges per node once, instead of Degree() per node.
  std::map<int, int> degree;
  for (const graph::Node& n : graph.nodes) degree[n.id] = 0;
  for (const graph::Edge& e : graph.edges) {
    if (degree.count(e.src)) ++degree[e.src];
    if (degree.count(e.dst)) ++degree[e.dst];
  }
  int best = -1, best_degree = -1;
  for (const auto& [id, d] : degree) {  // ascending id: ties keep the lowest
    if (d > best_degree) {
      best = id;
      best_degree = d;
    }
  }
  return best;
}

std::vector<int> BreadthFirstFrom(const graph::SceneGraph& graph, int start) {
  if (graph.FindNode(start) == nullptr) return {};
  std::map<int, std::vector<int>> adjacent;
  for (const graph::Edge& e : graph.edges) {
    adjacent[e.src].push_back(e.dst);
    adjacent[e.dst].push_back(e.src);
  }
  std::set<int> visited = {start};
  std::deque<int> frontier = {start};
  while (!frontier.empty()) {
    const int id = frontier.front();
    frontier.pop_front();
    for (const int next : adjacent[id]) {
      if (graph.FindNode(next) != nullptr && visited.insert(next).second) {
        frontier.push_back(next);
      }
    }
  }
  return {visited.begin(), visited.end()};
}

AnswerResult AnswerQuestion(const questions::Program& program, const graph::SceneGraph& graph) {
  if (program.a.empty()) throw std::invalid_argument("answer: the program has no object A");
  if (program.type == QuestionType::kSpatialYesNo && program.b.empty()) {
    throw std::invalid_argument("answer: SPATIAL_YESNO needs an object B");
  }
  AnswerResult r;
  r.program = program;
  r.graph_step = graph.step;
  r.episode_id = graph.episode_id;
  const std::vector<int> a_nodes = graph.NodesOf(program.a);

  switch (program.type) {
    // COUNT: every node of A, hidden now or not.
    case QuestionType::kCount: {
      r.answer = std::to_string(a_nodes.size());
      r.evidence_ids = a_nodes;
      break;
    }
    // EXIST: BFS from the key node and a direct lookup; the lookup answers.
    case QuestionType::kExist: {
      r.key_node_id = KeyNode(graph);
      bool bfs = false;
      for (const int id : BreadthFirstFrom(graph, r.key_node_id)) {
        bfs = bfs || graph.FindNode(id)->category == program.a;
      }
      r.exist_by_bfs = bfs;
      r.exist_by_lookup = !a_nodes.empty();
      r.bfs_differs = bfs != !a_nodes.empty();
      r.answer = a_nodes.empty() ? questions::kAnswerNo : questions::kAnswerYes;
      r.evidence_ids = a_nodes;
      if (r.bfs_differs) {
        r.note = "breadth-first search from key node " + std::to_string(r.key_node_id) +
                 " does not reach the " + program.a + " node(s) " + Join(a_nodes) +
                 "; answered by direct lookup";
      }
      break;
    }
    // SPATIAL_YESNO: an A node under a B node by any edge.
    case QuestionType::kSpatialYesNo: {
      const std::vector<int> b_nodes = graph.NodesOf(program.b);
      r.answer = questions::kAnswerNo;
      if (b_nodes.empty()) {
        r.note = "no " + program.b + " in the scene graph (the reference object was never seen)";
        break;
      }
      for (const int a : a_nodes) {
        for (const int b : b_nodes) {
          if (graph.IsUnder(a, b)) {
            r.evidence_ids.push_back(a);
            r.evidence_ids.push_back(b);
          }
        }
      }
      if (r.evidence_ids.empty()) {
        r.evidence_ids = b_nodes;
      } else {
        r.answer = questions::kAnswerYes;
      }
      SortUnique(r.evidence_ids);
      break;
    }
    // SPATIAL_WHAT: the most common category under the A node(s).
    case QuestionType::kSpatialWhat: {
      r.answer = questions::kAnswerNothing;
      if (a_nodes.empty()) {
        r.note = "no " + program.a + " in the scene graph (the reference object was never seen)";
        break;
      }
      std::map<std::string, std::vector<int>> under_by_category;
      for (const int a : a_nodes) {
        for (const int id : graph.NodesUnder(a)) {
          if (const graph::Node* n = graph.FindNode(id))
            under_by_category[n->category].push_back(id);
        }
      }
      r.evidence_ids = a_nodes;
      const std::vector<int>* best = nullptr;
      std::string best_category;
      for (auto& [category, ids] : under_by_category) {
        SortUnique(ids);
        const bool better = best == nullptr || ids.size() > best->size() ||
                            (ids.size() == best->size() && ids.front() < best->front());
        if (better) {
          best = &ids;
          best_category = category;
        }
      }
      if (best != nullptr) {
        r.answer = best_category;
        r.evidence_ids.insert(r.evidence_ids.end(), best->begin(), best->end());
        if (under_by_category.size() > 1) {
          std::string all;
          for (const auto& [category, ids] : under_by_category) {
            all += (all.empty() ? "" : ", ") + category + " x" + std::to_string(ids.size());
          }
          r.note = "several categories under the " + program.a + " (" + all +
                   "); answered the one with most nodes";
        }
      }
      if (a_nodes.size() > 1 && r.note.empty()) {
        r.note = "several " + program.a + " nodes (" + Join(a_nodes) + "); used all of them";
      }
      SortUnique(r.evidence_ids);
      break;
    }
  }
  return r;
}

}  // namespace mqa::qa
