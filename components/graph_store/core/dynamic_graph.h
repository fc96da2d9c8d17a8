#pragma once
// The dynamic scene graph of one episode: each settled frame's detections are
// aligned with the graph so far, so an object keeps its persistent id across
// the pushes, and relations are remembered with the step they were observed.
// Pure C++ (no DDS); the graph store node feeds it.
//
// Alignment (DynamicGraphOptions::alignment):
//   kPaper:   the paper's key node. The detection with the most edges in the
//             new frame is matched to the previous graph's node of the same
//             category nearest to it; the key node's displacement is applied to
//             every other previous node, and each other detection takes the
//             nearest unmatched previous node of its category around that
//             shifted position (greedy, nearest pair first, within
//             max_match_distance_px). A push that moves objects differently
//             misaligns it, as the paper reports.
//   kTracked: (default) every detection assigned to the previous nodes at once
//             (Hungarian, assignment.h). The cost adds the distance of the new box
//             centre to the predicted path of the old one, 1 - IoU of the boxes
//             there, and the change of size. A detection continues a node of
//             another category only where its box overlaps the node's predicted
//             box by IoU >= category_switch_min_iou, for category_switch_cost
//             more (a learned detector's category flips between frames; without
//             this the flip makes a second node and a count too high). A node's
//             category is the one with the highest summed detection score over
//             the frames that detected it (ties: the earlier).
//             A node whose box meets the push's swept corridor is predicted to
//             move along the push by up to its length (the tool's travel after
//             it reaches the box), so its path is a segment; others stay put.
// Unmatched detections become new nodes with new ids (ascending from 1);
// unmatched old nodes are kept with visible_now = false (never forgotten).
// Relocations: a node's placements (scene_graph.h) get its box and position where it
// was first detected and again at every step its box centre moved by >= moved_px since its
// previous detection (a hidden and revealed node is compared with where it was last seen).
// A node is `seen` once its visible fraction reached seen_threshold at a step.
//
// Relations (the frame's own, relations.h, mapped to persistent ids):
//   - an edge of this frame is kObservedNow at this step, and replaces any
//     older edge of the same pair, except an older above/below (observed or
//     inferred) of a pair this frame calls only nearby after one of them moved
//     since: that stays beside it as history (B pushed off A, left beside it);
//   - an older edge of a pair not related in this frame is kept (kObservedEarlier,
//     or kInferred as it was, with its step) unless both ends are visible now
//     and neither moved since the edge's step: then this frame contradicts it
//     and it is dropped (never an inferred edge: it describes the state before
//     its push). So "A lay under B" survives B being pushed off A;
//   - when a push moved B away (B's centre moved >= moved_px, or B was in the
//     push corridor and is gone) and A is newly visible where B lay (A is new,
//     was hidden, or its mask grew by >= 20 %, and A's box overlaps B's
//     previous box by >= min_reveal_overlap of A's box), or A stayed put (at least
//     half of its last mask is in its mask now) and shows on >= reveal_min_px
//     pixels of B's last mask, there no nearer the camera than B was (within
//     reveal_depth_tolerance_m), `A below B` and `B above A` are added as
//     kInferred, unless this frame or an older above/below edge stacks them (an
//     older "nearby" of the pair is replaced: its depth step was too small to see).

#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "components/common/scene_graph/detection.h"
#include "components/common/scene_graph/relations.h"
#include "components/common/scene_graph/scene_graph.h"

namespace mqa::graph_store {

enum class AlignmentMode { kPaper, kTracked };
std::string_view AlignmentModeName(AlignmentMode mode);   // "paper", "tracked"
AlignmentMode ParseAlignmentMode(std::string_view name);  // throws std::invalid_argument

// The push executed before a frame, as the planner sent it (PushAction) and
// the driver answered (ActionResult.accepted). Never the sim's moved list.
struct PushCore {
  int grid_x = 0;     // 0..27: start pixel u = 8 * grid_x + 4
  int grid_y = 0;     // 0..27: start pixel v = 8 * grid_y + 4
  int direction = 0;  // 0..7: along (cos(d * 45 deg), sin(d * 45 deg)) in (u, v)
  bool accepted = true;
};

struct DynamicGraphOptions {
  AlignmentMode alignment = AlignmentMode::kTracked;
  graph::RelationOptions relations;
  double seen_threshold = 0.5;           // visible fraction that makes a node `seen`
  double push_length_px = 56;            // tool travel at the bin floor
  double push_half_width_px = 12;        // corridor half width around the tool path
  double max_match_distance_px = 48;     // beyond this from its predicted path: no match
  double position_scale_px = 16;         // cost: distance / scale
  double iou_weight = 1.0;               // cost: weight of 1 - IoU
  double size_weight = 0.5;              // cost: weight of |log(area ratio)|
  double unassigned_cost = 2.0;          // per unmatched detection or node
  double category_switch_min_iou = 0.5;  // > 1: category is a hard constraint
  double category_switch_cost = 1.0;
  double moved_px = 4;              // a centre displacement at least this is a move
  double min_reveal_overlap = 0.2;  // share of A's box inside B's previous box
  int reveal_min_px = 16;           // A's pixels where B lay (0: no pixel rule)
  double reveal_depth_tolerance_m = 0.001;
  // Refuted detections: a node detected at one step only, not in a later push's corridor, that
  // a later frame does not detect although its place shows the same surface (the median depth
  // over its last mask within refute_depth_m of what it was) is dropped with its edges: nothing
  // came on top and nothing left, so the detector saw something that is not there. A place now
  // nearer (covered) or farther (the object moved away) keeps the node. Off: never dropped.
  bool drop_refuted = true;
  double refute_depth_m = 0.005;
};

class DynamicGraph {
 public:
  explicit DynamicGraph(DynamicGraphOptions options = {});

  // Continues from a stored graph (a restarted node): the next frame must be of
  // the same episode with a later step. Its kObservedEarlier edges stay history
  // (when the nodes moved is not stored, so they are never taken as contradicted). Throws
  // std::invalid_argument for a graph with duplicate node ids, an edge to a missing node or an
  // empty episode id.
  void Restore(graph::SceneGraph graph);

  // Adds one frame. `depth` may be empty (width 0). `push` is the push executed
  // just before this frame (nullopt for the first frame or none). Throws
  // std::invalid_argument naming the field (and leaves the graph unchanged) for:
  // an empty or different episode id, a step not after the last one, a bad image
  // size, a NaN/negative box, score or visible fraction outside [0, 1], an empty
  // category, duplicate detection ids, a mask or depth of the wrong size, or a
  // push outside the grid.
  const graph::SceneGraph& Update(const graph::FrameDetections& frame, const graph::DepthMap& depth,
                                  const std::optional<PushCore>& push = std::nullopt);

  const graph::SceneGraph& graph() const { return graph_; }
  bool empty() const { return graph_.episode_id.empty(); }
  // Detection id -> persistent id, for the last frame.
  const std::map<int, int>& last_assignment() const { return last_assignment_; }
  const DynamicGraphOptions& options() const { return options_; }

 private:
  DynamicGraphOptions options_;
  graph::SceneGraph graph_;
  std::map<int, int> last_assignment_;
  std::map<int, int> last_moved_step_;                    // persistent id -> last step it moved at
  std::set<std::tuple<int, int, int>> restored_history_;  // (src, dst, step) earlier at Restore
  // Where each node was last detected: its mask's pixels (row-major indices) and the median
  // depth over them (for refutation and the reveal rule).
  struct LastSight {
    std::vector<int> pixels;
    float depth_m = 0;
  };
  std::map<int, LastSight> last_sight_;
  // Summed detection score per category, by persistent id (a node's category is the highest).
  std::map<int, std::map<std::string, double>> category_votes_;
  int next_id_ = 1;
  // The relation rule's buffers, reused from frame to frame (no state: results never depend
  // on them).
  graph::RelationScratch relation_scratch_;
};

}  // namespace mqa::graph_store
