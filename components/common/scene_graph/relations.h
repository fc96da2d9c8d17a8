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
// Mode `mask` (ours): A above B only where the camera sees A cover part of B:
//   1. the masks touch (a pixel of A lies within `touch_radius_px` (Chebyshev)
//      of a pixel of B);
//   2. the median depth step across those contacts exceeds `depth_step_m`: the
//      nearer side (A) is the upper one. The step is sampled over the pixel pairs of
//      the two masks up to `step_radius_px` apart, not only the touching ones: a
//      detector's mask boundary is a pixel or two off, and pairs right at it often
//      lie on one surface;
//   3. B is partly covered: its visible fraction is below
//      `max_lower_visible_fraction` (side by side, a taller neighbour makes a
//      depth step too but hides nothing of B);
//   4. the part of B that A covers is at least `min_covered_px`: B's hidden
//      area, estimated from its mask and visible fraction as
//      area * (1 / visible_fraction - 1), times the share of B's occluded
//      boundary that runs along A (B's pixels touching A over B's pixels
//      touching any mask nearer than them by `occluding_step_m`). A lower
//      object hidden by several neighbours is split between them; a thin
//      strip hidden by a neighbour's rim (a tall neighbour's top seen in
//      perspective) is less than 1 cm^2 and is not a stack.
//   5. through a stack: A on C and C on B by rules 1-4 (a chain of any length),
//      and A's box overlaps B's by at least `through_stack_overlap_px`: then A
//      is above B too, though their masks need not touch (an object over
//      another with a third one between them in the image).
// Pairs that are not stacked are nearby when l < 1. Apart from rule 5, mode
// `mask` never relates masks that do not touch.
// Mode `learned` (ours, trained on simulated frames): every candidate pair (the masks
// touch, or the boxes overlap) is described in both orders by its pair features
// (CalcPairFeatures: the contact and depth-step evidence of `mask`, the masks' depth
// quantiles, box overlap, areas, visible fractions, where the pair lies in the image and
// the two categories), and a PairScorer (relation_forest.h: a random forest trained by
// `mqa train relations`) gives s(a, b), how likely a lies over b. The pair is stacked when
// max(s(a, b), s(b, a)) >= the scorer's threshold, the higher order upper (a on ties).
// Masks need not touch: the forest learns when overlapping boxes mean a stack. Others are
// nearby when l < 1, as in `mask`.
//
// Measured against the truth's 3-D relations (`mqa eval graph`, README):
// the truth calls A above B wherever A's solid lies over B's on >= 1 cm^2 of
// columns, touching or not, so 17 % of its hard above/below pairs with both
// objects detected (easy: 5 %) have masks that do not touch: out of this rule's reach.
//
// Edges use the detections' ids; above/below are listed both ways (a above b
// and b below a), nearby once with src < dst; all carry the frame's step and
// EdgeSource::kObservedNow. Sorted by (src, dst, relation).

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "components/common/scene_graph/detection.h"
#include "components/common/scene_graph/scene_graph.h"

namespace mqa::graph {

enum class RelationMode { kPaper, kMask, kLearned };
std::string_view RelationModeName(RelationMode mode);   // "paper", "mask", "learned"
RelationMode ParseRelationMode(std::string_view name);  // throws std::invalid_argument

// The pair features of mode `learned`, for an ordered pair (a, b) of detections, a the
// candidate upper one: kPairGeometricFeatures numbers (PairFeatureNames) then a one-hot of
// a's category and one of b's over the scorer's category list (all 0 for a category not in
// it). Depths are metres (0 when the mask has no finite depth), areas pixels.
inline constexpr int kPairFeatureVersion = 1;
inline constexpr int kPairGeometricFeatures = 39;
inline int PairFeatureCount(size_t categories) {
  return kPairGeometricFeatures + 2 * static_cast<int>(categories);
}
// The names of the geometric features, in order (for reports and tables).
const std::vector<std::string>& PairFeatureNames();

// Mode `learned`: how likely the first detection of an ordered pair lies over the second,
// from the pair's features (PairFeatureCount(categories().size()) values).
class PairScorer {
 public:
  virtual ~PairScorer() = default;
  virtual const std::vector<std::string>& categories() const = 0;  // of the one-hot features
  virtual double threshold() const = 0;                            // s >= this: stacked
  virtual double Score(const float* features) const = 0;           // in [0, 1]
};

// Mode `learned`'s decision for one pair from its two orders' scores s(a, b) and s(b, a):
// -1 not stacked (both below the threshold), 0 a over b (ties included), 1 b over a. The one
// rule, used by CalcFrameRelations and by the training's threshold sweep.
inline int LearnedStack(double s_ab, double s_ba, double threshold) {
  if (s_ab < threshold && s_ba < threshold) return -1;
  return s_ab >= s_ba ? 0 : 1;
}

struct RelationOptions {
  RelationMode mode = RelationMode::kPaper;
  double stacked_iou = 0.5;  // paper: IoU at or above this -> above/below
  double stacked_l = 0.5;    // paper: l below this -> above/below
  double nearby_l = 1.0;     // both modes: l below this -> nearby
  int touch_radius_px = 2;   // mask: how far apart two mask pixels still touch
  // mask: pixel pairs up to this far apart (Chebyshev, >= touch_radius_px) sample the depth
  // step of two touching masks. 5 was chosen on the validation splits (README).
  int step_radius_px = 5;
  double depth_step_m = 0.003;  // mask: depth step across the contact that means stacked
  // mask: the lower object's (estimated) visible fraction must be below this: an object
  // that shows whole is beside its taller neighbour, not under it.
  double max_lower_visible_fraction = 0.97;
  // mask: the least estimated area of the lower one that the upper one covers (rule 4):
  // 15 px is 1 cm^2 at the bin floor (0.95 m from the camera), the truth's own least area.
  double min_covered_px = 15;
  // mask: a pixel is on its mask's occluded boundary when a touching pixel of another
  // mask is nearer by more than this.
  double occluding_step_m = 0.002;
  // mask: A on C and C on B (rules 1-4) make A above B when A's box overlaps B's by at
  // least this many pixels (rule 5; 0: off, the default: on the format-5 test splits it
  // trades precision for recall, README "The scene graph and its store").
  double through_stack_overlap_px = 0;
  // learned: the pair scorer (required in that mode; relation_forest.h loads one).
  std::shared_ptr<const PairScorer> scorer;
  // learned: the threshold on s, in [0, 1]; < 0: the scorer's own (chosen on validation data
  // when it was trained).
  double learned_threshold = -1;
};

// Mode `learned`'s threshold as CalcFrameRelations applies it: learned_threshold when >= 0,
// else the scorer's own; -1 in the other modes, or in mode learned without a scorer.
double AppliedLearnedThreshold(const RelationOptions& options);
// A threshold as reports, help texts and command lines print it: %g ("0.25"; 6 significant
// digits, enough for the thresholds people type, not an exact round trip of every double).
std::string ThresholdText(double threshold);

// Area of the intersection of two boxes (px^2; 0 when they do not overlap).
double BoxIntersectionArea(const BoxPx& a, const BoxPx& b);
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

// Buffers of mode `mask` reused from frame to frame (the label image, row runs, the depth
// steps of every pair), so that a caller that keeps one allocates nothing once they have
// grown. They carry nothing from one call to the next.
struct RelationScratch {
  std::vector<int> label;        // per pixel: index of the detection owning it, -1 for none
  std::vector<int> run_end;      // per pixel: the last column of its row's run of one label
  std::vector<uint8_t> uniform;  // per pixel: its run covers its row window
  std::vector<std::vector<float>> steps;  // per pair (i * n + j, i < j): depth steps
  std::vector<int> touching_px;           // per pair (a * n + b): a's pixels touching b
  std::vector<int> occluded_px;           // per detection: its occluded boundary
  std::vector<int> area_px;               // per detection: its pixels in the label image
  // Mode `learned` only:
  std::vector<int> boundary_px;            // per detection: pixels with another label near
  std::vector<double> sum_u, sum_v;        // per detection: sums of its pixels' columns, rows
  std::vector<std::vector<float>> depths;  // per detection: its finite depths
  std::vector<double> touch_depth_sum;     // per pair (a * n + b): depths of a's pixels touching b
  std::vector<int> touch_depth_n;          // ... how many of them had a finite depth
  std::vector<int> pair_first, pair_second;  // candidate ordered pairs (detection indices)
  std::vector<float> pair_features;          // their features, PairFeatureCount per row
};

// The candidate ordered pairs of a frame (masks touching within options.touch_radius_px, or
// boxes overlapping; both orders, i < j then j < i next to it) and their features over
// `categories`, into scratch->pair_first / pair_second / pair_features. The same code serves
// training (`mqa train relations`) and mode `learned`. Throws like CalcFrameRelations.
void CalcPairFeatures(const FrameDetections& frame, const DepthMap& depth,
                      const RelationOptions& options, const std::vector<std::string>& categories,
                      RelationScratch* scratch);

// The relations of one frame. Throws std::invalid_argument when a mask or the
// depth map does not match the frame's size (an empty mask, width 0, is allowed).
// `scratch` (may be null) is used for the buffers of mode `mask`; the result does not depend
// on it.
std::vector<Edge> CalcFrameRelations(const FrameDetections& frame, const DepthMap& depth,
                                     const RelationOptions& options = {},
                                     RelationScratch* scratch = nullptr);

}  // namespace mqa::graph
