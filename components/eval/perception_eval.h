#pragma once
// `mqa eval perception`: a detector measured against the exact ground truth of a
// dataset's frames (simulation/dataset/FORMAT.md; frame 0 of a scene once, every
// frame after a push). Reads the truth: evaluation only.
//
// Per frame, detections are matched one-to-one to truth objects with visible
// pixels at mask IoU >= 0.5 (perception/core/instance_matching.h). Pooled over
// the frames:
//   recall_all      matched truth objects / truth objects with >= 1 visible pixel
//   recall_seen     the same over objects with truth visible fraction >= 0.5
//   precision_all   matched detections / detections
//   precision_seen  detections matched to a seen object / detections not matched
//                   to a less-visible one (a detection of a mostly hidden object is
//                   neither right nor wrong for the "seen" figures)
//   category_accuracy  matched detections with the truth's category / matched
//   mask_miou       mean IoU of the matched pairs (seen objects)
//   visible_mae     mean |estimated - truth visible fraction| of the matched pairs
// and per category (truth category): objects, seen, recall_seen, category accuracy,
// mIoU; a confusion matrix over matched pairs (truth x predicted category).

#include <map>
#include <string>
#include <vector>

#include "components/perception/core/instance_grouping.h"

namespace mqa::eval {

struct PerceptionEvalOptions {
  std::string model;  // the learned backend's model file
  int threads = 1;
  int symmetries = 0;  // test-time views averaged (LearnedDetector::set_symmetries; 0: the model's)
  int limit = 0;       // at most this many frames (0: all)
  int overlays = 0;    // write overlay pictures of the first N frames
  std::string out_dir;  // pictures (confusion, overlays); "" = none
  bool progress = true;
};

struct CategoryFigures {
  int objects = 0, seen = 0, seen_matched = 0, matched = 0, correct = 0;
  double iou_sum = 0;
  // Seen objects left unmatched, by why: one detection covers at least half of the object's
  // visible pixels but spreads beyond it, a detection of another category (merged into a
  // neighbour) or of its own (a loose mask); or none does (no detection, or fragments of it).
  int missed_merged = 0, missed_loose = 0, missed_absent = 0;
  // Of those missed: how many have a centre peak (the model's grouping) on one of their visible
  // pixels (the heatmap found them: their pixels voted elsewhere), and the summed share of their
  // visible pixels whose semantic class is their own (whether the semantics knew them).
  int missed_with_centre = 0;
  double missed_own_semantic_sum = 0;
  // Of those with a centre peak: the summed share of their visible pixels whose offset points
  // nearest to a peak on the object itself (the plain vote would give them their own centre).
  double missed_centred_own_offset_sum = 0;
  int missed() const { return missed_merged + missed_loose + missed_absent; }
};

struct PerceptionEvalReport {
  std::string data_dir, difficulty, model;
  int frames = 0;
  int truth_all = 0, truth_seen = 0, matched_all = 0, matched_seen = 0;
  int detections = 0, detections_low_vis = 0;
  int category_correct = 0;
  double iou_sum_seen = 0, visible_abs_sum = 0;
  double recall_all = 0, recall_seen = 0, precision_all = 0, precision_seen = 0;
  double category_accuracy = 0, mask_miou = 0, visible_mae = 0;
  std::map<std::string, CategoryFigures> per_category;
  std::vector<std::string> categories;      // the confusion's order
  std::vector<std::vector<int>> confusion;  // [truth][predicted], matched pairs
  double net_ms_median = 0;                 // per frame, detector time (informative, not canonical)
};

// Throws std::invalid_argument for an incomplete dataset, std::runtime_error for a
// model that cannot be loaded (naming the file).
PerceptionEvalReport EvaluatePerception(const std::string& data_dir,
                                        const PerceptionEvalOptions& options);

// Tuning of the grouping on validation frames (never the test split): the
// network runs once per frame, then every combination of centre threshold,
// NMS radius and minimum area is scored by recall_seen + precision_seen (as
// above), then a minimum area per category, then the shape prior (its fit and
// weight; kept when it raises the share of seen objects detected with the right
// category). With semantic_biases beyond {0}, between the minimum areas and the shape prior:
// each category's semantic log bias (instance_grouping.h, step 0) by coordinate ascent over
// those levels, two passes, on right_seen + precision_right (the score with the right category
// required), kept when it raises that; then the minimum areas again under it. Returns the
// candidates, best first: the first is what the model keeps.
struct GroupingScore {
  perception::GroupingOptions grouping;
  double recall_seen = 0, precision_seen = 0;
  // Category accuracy of the matched detections, and the share of seen objects detected with
  // the right category (the shape prior's weight is chosen by the latter).
  double category_accuracy = 0, right_seen = 0;
  // The share of the detections (those of mostly hidden objects left out) that match a seen
  // object of their category.
  double precision_right = 0;
  double score() const { return recall_seen + precision_seen; }
};
struct TuneGroupingOptions {
  int threads = 1;
  // Test-time views of each frame averaged while tuning (LearnedDetector::set_symmetries; 0: the
  // model's); the tuned file records the count.
  int symmetries = 0;
  int limit = 0;  // at most this many frames (0: all)
  // The centre thresholds of the grid (each in (0, 1)). The detection score favours the
  // precision of seen objects; a question answerer may need more recall of the partly
  // hidden ones, so a caller can fix the threshold chosen on a QA validation split.
  std::vector<float> centre_thresholds = {0.1f, 0.15f, 0.2f, 0.3f, 0.4f};
  // The minimum scores of the grid (instances scored below are dropped; each in [0, 1)).
  std::vector<double> min_scores = {0.0};
  // The class-aware vote's slacks of the grid (GroupingOptions::class_vote_slack_px; 0 = off).
  std::vector<float> class_vote_slacks = {0.0f};
  // The class islands' minimum sizes of the grid (GroupingOptions::island_min_px; 0 = off).
  std::vector<int> island_min_areas = {0};
  // Their minimum centre values (GroupingOptions::island_min_centre; only with islands on).
  std::vector<float> island_min_centres = {0.05f};
  // ... and their minimum mean semantic scores (GroupingOptions::island_min_semantic).
  std::vector<float> island_min_semantics = {0.8f};
  // The semantic log bias levels tried per category (each in [-10, 10]); {0}: not tuned, the
  // model's argmax as it is.
  std::vector<float> semantic_biases = {0.0f};
};
// `shape_trials`, when given, receives the shape prior's candidates (weight 0 first).
// Throws std::invalid_argument for no frames, a threshold outside (0, 1), a minimum score
// outside [0, 1), a semantic bias outside [-10, 10], or a grid level (slack, island size,
// centre or semantic score) outside its range.
std::vector<GroupingScore> TuneGrouping(const std::vector<std::string>& val_dirs,
                                        const std::string& model,
                                        const TuneGroupingOptions& options,
                                        std::vector<GroupingScore>* shape_trials = nullptr);

std::string FormatPerceptionReport(const PerceptionEvalReport& r);
std::string PerceptionReportJson(const std::vector<PerceptionEvalReport>& reports);

}  // namespace mqa::eval
