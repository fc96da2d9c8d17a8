#pragma once
// `mqa eval graph`: the dynamic scene graph measured against the dataset's ground truth,
// replaying each episode's recorded frames and actions (simulation/dataset/FORMAT.md); no
// simulator. Per frame k of an episode: the ground-truth detections from ids_k.png and the
// frame's truth (perception/core/ground_truth_detector.h), depth_k.png (mm -> m, 0 = no return),
// then DynamicGraph::Update with the push executed before frame k (actions[k-1]: grid_x,
// grid_y, direction, accepted; never its `moved` list, which a real robot does not have).
//
// Relation precision / recall (per frame, pooled over all frames of a split):
//   predicted: the graph's edges observed in this frame (EdgeSource::kObservedNow with the
//     frame's step), their persistent ids mapped back to truth ids through the detections the
//     graph matched (DynamicGraph::last_assignment(): detection id -> persistent id; with the
//     ground-truth backend the detection id is the truth id).
//   truth: the frame's 3-D relations (truth.relations), restricted to pairs whose two objects
//     were both detected in the frame (an object without a visible pixel cannot be related
//     by a camera); `truth_all` counts every truth pair, for a recall over the whole scene.
//   above_below: ordered pairs (upper, lower): "a above b" and "b below a" name the same pair.
//   nearby: unordered pairs.
//   precision = tp / predicted, recall = tp / truth (0 when the denominator is 0).
//
// Alignment accuracy: for every persistent node of an episode, the set of truth ids it was
// matched to (the detection it took at each step it was detected, mapped to the truth id).
// A node is consistent when that set has exactly one element: it stood for the same truth
// object at every step it was matched. accuracy = consistent nodes / nodes, pooled over the
// episodes of a split (a node unmatched at a step is neither right nor wrong there). Given for
// all episodes and for the episodes with at least one accepted push (with a single frame every
// node is trivially consistent). Beside it, the fragmentation: a truth object detected in an
// episode that carried more than one persistent id (an object counted twice); truth_unique =
// objects with exactly one id / objects detected.

#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "components/common/scene_graph/scene_graph.h"
#include "components/graph_store/core/dynamic_graph.h"

namespace mqa::eval {

struct GraphEvalOptions {
  std::string perception = "ground-truth";  // ground-truth (learned: when a model ships)
  graph_store::DynamicGraphOptions graph;
  int limit = 0;  // at most this many episodes (0: all)
  // When set, every step's graph is also written to this graph-store database
  // (graph_db.h; written_unix_ns = the write's sequence number), for `mqa graph --db`.
  std::string db_path;
};

struct RelationCounts {
  int tp = 0;
  int predicted = 0;
  int truth = 0;      // truth pairs with both objects detected
  int truth_all = 0;  // every truth pair of the frame
  double Precision() const;
  double Recall() const;
  double RecallAll() const;  // tp / truth_all
  RelationCounts& operator+=(const RelationCounts& o);
};

struct FrameRelationScore {
  RelationCounts above_below;
  RelationCounts nearby;
};

// A truth relation, as in episode.json (src relation dst, ids of the truth).
struct TruthRelation {
  int src = 0;
  int dst = 0;
  graph::Relation relation = graph::Relation::kNearby;
};

// Scores the edges of `graph` observed at graph.step against `truth`. `node_to_truth` maps
// persistent ids to truth ids (edges with an unmapped end count as predicted and wrong);
// `detected` is the set of truth ids detected in the frame.
FrameRelationScore ScoreFrameRelations(const graph::SceneGraph& graph,
                                       const std::map<int, int>& node_to_truth,
                                       const std::vector<TruthRelation>& truth,
                                       const std::set<int>& detected);

// Inverts DynamicGraph::last_assignment() (detection id -> persistent id) into persistent id
// -> truth id, given detection id -> truth id (identity for the ground-truth backend: pass
// an empty map). Throws std::invalid_argument when two detections share a persistent id.
std::map<int, int> NodeToTruth(const std::map<int, int>& detection_to_node,
                               const std::map<int, int>& detection_to_truth = {});

struct AlignmentCounts {
  int nodes = 0;                  // persistent nodes matched at least once
  int consistent = 0;             // ... that mapped to one truth object at every matched step
  int truth_objects = 0;          // truth objects detected at least once
  int truth_unique = 0;           // ... that carried exactly one persistent id
  int inconsistent_episodes = 0;  // episodes with at least one inconsistent node
  double Accuracy() const;        // consistent / nodes (1 when there are none)
  double UniqueFraction() const;  // truth_unique / truth_objects (1 when there are none)
  AlignmentCounts& operator+=(const AlignmentCounts& o);
};

// One episode: steps[k] maps persistent id -> truth id at step k (NodeToTruth).
AlignmentCounts ScoreAlignment(const std::vector<std::map<int, int>>& steps);

struct GraphEpisodeResult {
  std::string id;
  int frames = 0;
  int pushes = 0;  // accepted
  FrameRelationScore relations;
  AlignmentCounts alignment;
};

struct GraphEvalReport {
  GraphEvalOptions options;
  std::string data_dir;
  std::string difficulty;
  int frames = 0;
  int episodes_with_pushes = 0;
  FrameRelationScore relations;           // pooled over all frames
  AlignmentCounts alignment;              // all episodes
  AlignmentCounts alignment_with_pushes;  // episodes with >= 1 accepted push
  std::vector<GraphEpisodeResult> episodes;
};

using GraphProgress = std::function<void(int, int)>;

// Throws std::invalid_argument for an unknown perception backend or a directory that is not a
// complete dataset; std::runtime_error naming the file for an unreadable frame.
GraphEvalReport RunGraphEval(const std::string& data_dir, const GraphEvalOptions& options,
                             const GraphProgress& progress = {});

// JSON of one or more reports (one per data directory), stable key order, no timestamps:
// {"perception","relations","alignment",
//  "splits":[{"data","difficulty","episodes","frames","episodes_with_pushes",
//    "relations":{"above_below"|"nearby":{"precision","recall","recall_all","tp","predicted",
//                 "truth","truth_all"}},
//    "alignment"|"alignment_with_pushes":{"accuracy","nodes","consistent","truth_unique_fraction",
//                 "truth_objects","truth_unique","inconsistent_episodes"},
//    "per_episode":[{"id","frames","pushes","alignment_accuracy","nodes","consistent"}]}]}
std::string GraphEvalToJson(const std::vector<GraphEvalReport>& reports);
// A Markdown table: one row per report.
std::string GraphEvalToMarkdown(const std::vector<GraphEvalReport>& reports);

}  // namespace mqa::eval
