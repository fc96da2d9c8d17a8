#pragma once
// Spatial relations of one frame: which detected objects lie on which, and
// which are near each other. Pure C++ over the core detection types.
//
// Mode `paper` (the paper's rule on bounding boxes). With IoU of the two boxes
// and l = |centre_a - centre_b| / max(diagonal_a, diagonal_b):
//   IoU >= 0.5                  -> above/below
//   IoU <  0.5 and l < 0.5      -> above/below
//   IoU <  0.5 and 0.5 <= l < 1 -> nearby
//   otherwise                   -> none
// The paper does not say which object is the upper one; we decide it from
// depth over the overlap (CalcUpper):
//   1. Over the intersection of the two boxes, take each object's visible mask
//      pixels with a finite depth. Masks are visible pixels and never overlap,
//      so inside the shared box region the upper object shows itself and the
//      lower one shows the parts it leaves uncovered. When both have pixels
//      there, the smaller median depth (nearer the top-down camera) is above.
//      When only one has pixels there, it is above (the other is hidden there).
//   2. Otherwise (no mask pixel of either in the intersection, or the boxes do
//      not intersect) the smaller median depth over the whole masks is above.
//   3. Otherwise (no depth) the larger visible fraction is above, then the
//      smaller detection id.
// Mode `mask` (ours): above/below only where the masks touch (a pixel of A
// lies within `touch_radius_px` (Chebyshev) of a pixel of B) and the median
// depth step across those contacts exceeds `depth_step_m`: the nearer side is
// above. Pairs that are not stacked are nearby when l < 1.
//
// Edges use the detections' ids; above/below are listed both ways (a above b
// and b below a), nearby once with src < dst; all carry the frame's step and
// EdgeSource::kObservedNow. Sorted by (src, dst, relation).

#include <string_view>
#include <vector>

#include "components/common/scene_graph/detection.h"
#include "components/common/scene_graph/scene_graph.h"

namespace mqa::graph {

enum class RelationMode { kPaper, kMask };
std::string_view RelationModeName(RelationMode mode);   // "paper", "mask"
RelationMode ParseRelationMode(std::string_view name);  // throws std::invalid_argument

struct RelationOptions {
  RelationMode mode = RelationMode::kPaper;
  double stacked_iou = 0.5;     // paper: IoU at or above this -> above/below
  double stacked_l = 0.5;       // paper: l below this -> above/below
  double nearby_l = 1.0;        // both modes: l below this -> nearby
  int touch_radius_px = 2;      // mask: how far apart two mask pixels still touch
  double depth_step_m = 0.005;  // mask: depth step across the contact that means stacked
  // mask: the lower object's (estimated) visible fraction must be below this: an object
  // that shows whole is beside its taller neighbour, not under it.
  double max_lower_visible_fraction = 0.97;
};

// Intersection over union of two boxes (0 when both are empty).
double BoxIou(const BoxPx& a, const BoxPx& b);
// l: centre distance over the larger diagonal (infinity when both are empty).
double NormalisedCentreDistance(const BoxPx& a, const BoxPx& b);

enum class PairClass { kStacked, kNearby, kNone };
// The paper's four criteria on two boxes.
PairClass ClassifyPaper(const BoxPx& a, const BoxPx& b, const RelationOptions& options = {});

// True when `a` is above `b` by the depth rule above. `depth` may be empty
// (width 0): then rule 3 decides.
bool CalcUpper(const Detection& a, const Detection& b, const DepthMap& depth);

// The relations of one frame. Throws std::invalid_argument when a mask or the
// depth map does not match the frame's size (an empty mask, width 0, is allowed).
std::vector<Edge> CalcFrameRelations(const FrameDetections& frame, const DepthMap& depth,
                                     const RelationOptions& options = {});

}  // namespace mqa::graph
