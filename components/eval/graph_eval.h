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
//   precision = tp / predicted, recall = tp / truth (0 when the denominator is 0);
//   recall_all = tp / every truth pair (the raw figure, hidden objects included);
//   recall_touching = recall over the truth pairs whose masks touch (within 2 px).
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

#include "components/common/scene_graph/relation_forest.h"
#include "components/common/scene_graph/scene_graph.h"
#include "components/graph_store/core/dynamic_graph.h"

namespace mqa::eval {

struct GraphEvalOptions {
  // ground-truth (the truth's instances) or learned (the detector on the recorded RGB-D; its
  // detections are matched to the truth's instances by mask IoU >= 0.5 for scoring only).
  std::string perception = "ground-truth";
  std::string model;  // learned: the weights (default deploy/models/perception.pt)
  int threads = 1;    // learned: torch threads
  graph_store::DynamicGraphOptions graph;
  int limit = 0;  // at most this many episodes (0: all)
  // When set, every step's graph is also written to this graph-store database
  // (graph_db.h; written_unix_ns = the write's sequence number), for `mqa graph --db`.
  std::string db_path;
  // Diagnostics: keep every above/below error (RelationError) in the report.
  bool collect_errors = false;
  // Diagnostics: every pair of detections of a frame that touch (masks within 2 px) or whose
  // boxes overlap, or that the truth stacks, with its image evidence and the truth's word on
  // it, as TSV lines into GraphEvalReport::pairs_tsv (a header first).
  bool collect_pairs = false;
  // Only the episodes whose scene_index % 2 == this (0 or 1; -1: all). Two disjoint halves
  // of a split (one to tune on, one to report), never sharing a scene.
  int scene_parity = -1;
  // Training pairs of relation mode `learned` (relation_training.h): every candidate ordered
  // pair of every frame's detections (graph::CalcPairFeatures over these categories), labelled
  // by the truth (1: the first lies over the second), into GraphEvalReport::relation_samples.
  bool collect_relation_samples = false;
  std::vector<std::string> relation_categories;
};

struct RelationCounts {
  int tp = 0;
  int predicted = 0;
  int truth = 0;      // truth pairs with both objects detected
  int truth_all = 0;  // every truth pair of the frame
  // Truth pairs whose two masks touch (within 2 px): what a camera sees directly; the rest
  // (e.g. A over B with C between them in the image) needs inference. Counted when the
  // caller gives the touching pairs.
  int truth_touching = 0;
  int tp_touching = 0;  // ... of them predicted
  double Precision() const;
  double Recall() const;
  double RecallAll() const;       // tp / truth_all
  double RecallTouching() const;  // tp_touching / truth_touching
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

// The above/below pairs (upper, lower), in truth ids, that a frame got wrong.
struct RelationMistake {
  int upper = 0, lower = 0;
  // What the other side says of the pair (fp: the truth, fn: the prediction): "none",
  // "nearby" or "reversed" (the other one above).
  std::string other;
  bool operator==(const RelationMistake&) const = default;
};
struct FrameRelationMistakes {
  std::vector<RelationMistake> false_positives;  // predicted, not in the truth
  std::vector<RelationMistake> false_negatives;  // in the truth, both detected, missed
};

// Scores the edges of `graph` observed at graph.step against `truth`. `node_to_truth` maps
// persistent ids to truth ids (edges with an unmapped end count as predicted and wrong);
// `detected` is the set of truth ids detected in the frame. When `mistakes` is given it
// receives the above/below errors (ascending).
FrameRelationScore ScoreFrameRelations(const graph::SceneGraph& graph,
                                       const std::map<int, int>& node_to_truth,
                                       const std::vector<TruthRelation>& truth,
                                       const std::set<int>& detected,
                                       FrameRelationMistakes* mistakes = nullptr,
                                       const std::set<std::pair<int, int>>* touching = nullptr);
// Unordered pairs (smaller id first) of detections whose masks touch: a pixel of one within
// `radius_px` (Chebyshev) of a pixel of the other.
std::set<std::pair<int, int>> TouchingPairs(const graph::FrameDetections& frame, int radius_px = 2);

// One above/below error with the image evidence of its pair (diagnostics, `--errors N`).
// `upper`/`lower` are as predicted (fp) or as in the truth (fn), truth ids.
struct RelationError {
  std::string episode;
  int step = 0;
  bool false_positive = true;  // else a false negative
  int upper = 0, lower = 0;
  std::string upper_category, lower_category;
  // What the other side says of the pair: for a fp the truth, for a fn the prediction:
  // "none", "nearby" or "reversed" (the other one above).
  std::string other;
  int contact_px = 0;         // pixels of upper within 2 px (Chebyshev) of a pixel of lower
  double contact_step_m = 0;  // median depth(lower) - depth(upper) over those contacts (NaN: none)
  double upper_depth_m = 0;   // median depth of each mask
  double lower_depth_m = 0;
  double iou = 0, l = 0;                        // of the boxes
  double upper_visible = 0, lower_visible = 0;  // the detections' visible fractions
  int upper_area_px = 0, lower_area_px = 0;
  // Evaluation only (the truth): upper is among lower's occluders, and the other way.
  bool upper_occludes_lower = false;
  bool lower_occludes_upper = false;
};

// One line per error, tab-separated, with a header line.
std::string RelationErrorsToTsv(const std::vector<RelationError>& errors);
// Counts of the errors by kind, the other side's word, contact and occlusion, and the
// first `n` errors, for a terminal.
std::string RelationErrorsSummary(const std::vector<RelationError>& errors, int n);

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
  std::vector<RelationError> errors;  // when options.collect_errors
  std::string pairs_tsv;              // when options.collect_pairs
  // When options.collect_relation_samples: the pairs, and the truth's above/below pairs
  // (both objects detected) that were no candidate pair (never stacked by mode `learned`).
  graph::RelationSamples relation_samples;
  int relation_truth_outside = 0;
  // Per frame, in order: the wall time of its DynamicGraph::Update (ms) and its detections.
  // For `mqa bench graph --data` (recorded frames); not in the JSON, which stays the same
  // from run to run.
  std::vector<double> update_ms;
  std::vector<int> update_detections;
};

using GraphProgress = std::function<void(int, int)>;

// Throws std::invalid_argument for an unknown perception backend or a directory that is not a
// complete dataset; std::runtime_error naming the file for an unreadable frame.
GraphEvalReport RunGraphEval(const std::string& data_dir, const GraphEvalOptions& options,
                             const GraphProgress& progress = {});

// JSON of one or more reports (one per data directory), stable key order, no timestamps:
// {"perception","relations","alignment",
//  "splits":[{"data","difficulty","episodes","frames","episodes_with_pushes",
//    "relations":{"above_below"|"nearby":{"precision","recall","recall_all","recall_touching",
//                 "tp","predicted","truth","truth_all","truth_touching","tp_touching"}},
//    "alignment"|"alignment_with_pushes":{"accuracy","nodes","consistent","truth_unique_fraction",
//                 "truth_objects","truth_unique","inconsistent_episodes"},
//    "per_episode":[{"id","frames","pushes","alignment_accuracy","nodes","consistent"}]}]}
std::string GraphEvalToJson(const std::vector<GraphEvalReport>& reports);
// A Markdown table: one row per report.
std::string GraphEvalToMarkdown(const std::vector<GraphEvalReport>& reports);

}  // namespace mqa::eval
