#pragma once
// Bottom-up instance grouping (Panoptic-DeepLab style) of a segmenter's output
// maps into instances. Pure C++: the network (components/perception/learned)
// fills a SegmenterMaps, this turns it into masks, categories and scores.
//
// Maps (all row-major):
//   semantic  (width x height, full resolution): class per pixel, 0 = background,
//             k >= 1 = category k - 1 of the model's category list;
//   semantic_score: probability of that class;
//   centre    (head_width x head_height): instance-centre heatmap (peak ~1 at a centre);
//   offset_u, offset_v (head resolution): for each pixel, the vector to its instance
//             centre, in full-resolution pixels;
//   visible   (head resolution): estimated visible fraction of the pixel's object.
// The head resolution divides the full one by `stride` (1, 2 or 4).
//
// Grouping:
//   0. (ApplySemanticBias, when the options carry a semantic bias: the caller runs it before
//      GroupInstances) semantic = argmax over the classes of log p_c + b_c, with b_c the
//      per-category log bias and 0 for the background; semantic_score = the unbiased p of that
//      class. A small category's pixels are under-called where a large object lies beneath
//      (a key on a book is labelled book); a positive bias moves the borderline ones back
//      (logit adjustment, tuned on validation frames by `mqa tune perception`);
//   1. centres = local maxima of `centre` over a (2 nms_radius + 1)^2 window that are
//      >= centre_threshold, strongest first, at most max_instances;
//   2. every foreground pixel votes for the centre nearest to (pixel + its offset);
//      a pixel farther than max_vote_distance_px from every centre is dropped (but see 2c). With
//      class_vote_slack_px > 0 a pixel votes instead for the nearest centre of its own
//      semantic class (a centre's class: the majority class of the 5 x 5 full-resolution
//      pixels around its peak) when that one is at most the slack farther than the nearest:
//      a pen lying on a book, whose centre the heatmap found but whose pixels point at the
//      book's centre, keeps the pixels the semantics call pen;
//   2c. (island_min_px > 0) class islands: the foreground pixels whose semantic class is not
//      the majority class of the centre they voted for, or that voted for none (so with islands
//      on, a pixel beyond max_vote_distance_px is not simply dropped, and a frame without
//      peaks can still have instances), form 4-connected regions of one class each.
//      a. A region joins the instance of its class (majority) with the most distinct pixels
//         4-adjacent to it, or, adjacent to none, the one with the most distinct pixels of
//         its class in the square window of island_join_px around the region's border pixels;
//      b. the regions left (islands) of one class within that window of each other are one
//         (a pen whose centre was missed, cut in two by a thin object across it);
//      c. an island with a pixel in the head cell of a step-1 peak that no pixel voted for
//         becomes that peak's instance, if it has its category's minimum area and a mean
//         semantic_score of at least island_min_semantic; any other becomes an instance of
//         its own when it has at least max(island_min_px, its category's minimum area)
//         pixels, the same mean semantic_score, and a `centre` value of at least
//         island_min_centre on a head cell outside the NMS windows of the peaks that have
//         pixels now (those are the peaks' own values); its centre is its centroid and its
//         peak the highest such value. Largest first, up to max_instances centres in all.
//         The pixels of an island that becomes neither stay with the centre they voted for
//         (or none). Ties (2c.a) go to the lower centre index.
//      A pen on a book whose centre the heatmap missed, and whose pixels point at the book's
//      centre, is still a pen where the semantics call it one;
//   3. per centre: the mask of its pixels; category = the majority semantic class
//      of the mask, or with a shape prior (shape_weight > 0) the class c maximising
//        log((votes_c + 1) / (area + classes)) + shape_weight * (log N(log full area;
//        c's mean, sd) + log N(log elongation; c's mean, sd)),
//      with full area = area / max(visible fraction, 0.2) (what the object would
//      cover unoccluded) and elongation = sqrt of the ratio of the mask's second
//      moments' eigenvalues (1 for a disk, large for a pen): a small eraser whose
//      pixels half vote "screwdriver" is still an eraser. score = centre peak x
//      mean semantic_score over the mask pixels of that class; visible fraction =
//      mean of `visible` over the mask, clamped to [0, 1]; instances below the
//      minimum area of their category, or scored below its minimum score, are dropped (a
//      weak centre on a part of a large object, or on nothing, makes a low score).
// Instances come out in descending score order with ids 1, 2, ...

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "components/common/scene_graph/detection.h"

namespace mqa::perception {

struct SegmenterMaps {
  int width = 0, height = 0;  // full resolution
  int stride = 2;             // head resolution = full / stride
  std::vector<uint8_t> semantic;
  std::vector<float> semantic_score;
  std::vector<float> centre;
  std::vector<float> offset_u, offset_v;
  std::vector<float> visible;
  // Optional (empty unless the segmenter was asked to keep them): the class probabilities,
  // (classes + 1) planes of width x height, background first; ApplySemanticBias reads them.
  std::vector<float> semantic_prob;
  int head_width() const { return width / stride; }
  int head_height() const { return height / stride; }
};

// One category's shape as the detector sees it (`mqa tune perception` fits it to the
// detections matched to that category on validation frames): natural logs of the full area
// (px) and of the elongation, their means and standard deviations.
struct CategoryShape {
  double log_area_mean = 0, log_area_sd = 1;
  double log_elongation_mean = 0, log_elongation_sd = 1;
  bool operator==(const CategoryShape&) const = default;
};

struct GroupingOptions {
  float centre_threshold = 0.1f;
  int nms_radius = 3;  // head pixels
  int max_instances = 64;
  float max_vote_distance_px = 40.0f;
  int min_area_px = 10;
  // The minimum score, and per category index as min_area_px_by_category (a keyboard split in
  // two scores low; a pen scores low and is there).
  double min_score = 0;
  std::vector<double> min_score_by_category;
  // Per category index (the model's category list): an instance of that category needs this
  // many pixels instead of min_area_px (a key is about 80 px whole). Empty, or shorter than the
  // list: min_area_px for the rest. `mqa tune perception` chooses them on validation frames.
  std::vector<int> min_area_px_by_category;
  // The shape prior of step 3, per category index (empty, or shape_weight 0: the majority).
  std::vector<CategoryShape> category_shapes;
  double shape_weight = 0;
  // Step 2's class-aware vote: 0 = off (every pixel to the nearest centre).
  float class_vote_slack_px = 0;
  // Step 2c's class islands: the fewest pixels of an island (merged, 2c.b) that becomes an
  // instance of its own (0 = off: no step 2c, a region of another class stays with the centre
  // its pixels voted for).
  int island_min_px = 0;
  // Step 2c.a and b's window: a region adjacent to no instance of its class joins one within
  // this many pixels (square window; 0: adjacent only), and islands this close are one.
  int island_join_px = 6;
  // Step 2c.c: a new island instance needs a `centre` value of at least this on its own head
  // cells (semantic noise on a large object has none) ...
  float island_min_centre = 0.05f;
  // ... and a mean semantic_score of at least this over its pixels.
  float island_min_semantic = 0.8f;
  // Step 0's log bias per category index (empty: the network's argmax as it is).
  std::vector<float> semantic_log_bias;
  int MinAreaOf(int category_index) const {
    return category_index >= 0 && category_index < static_cast<int>(min_area_px_by_category.size())
               ? min_area_px_by_category[category_index]
               : min_area_px;
  }
  double MinScoreOf(int category_index) const {
    return category_index >= 0 && category_index < static_cast<int>(min_score_by_category.size())
               ? min_score_by_category[category_index]
               : min_score;
  }
};

struct GroupedInstance {
  int category_index = 0;  // into the model's category list (semantic class - 1)
  double score = 0;
  double visible_fraction = 0;
  graph::BoxPx bbox;
  graph::Mask mask;
  double centre_u = 0, centre_v = 0;  // full-resolution pixels
  // Step 3's shape features: natural logs of the full area and of the elongation.
  double log_full_area = 0, log_elongation = 0;
};

// log N(x; mean, sd) of the shape features of step 3 under `shape` (up to a constant).
double ShapeLogLikelihood(const CategoryShape& shape, double log_full_area, double log_elongation);

// Step 0: semantic and semantic_score recomputed from semantic_prob under `log_bias` (per
// category index; missing entries are 0, an empty bias gives the plain argmax). Throws
// std::invalid_argument when semantic_prob is not (classes + 1) full-resolution planes or the
// bias has more entries than the maps have categories.
void ApplySemanticBias(const std::vector<float>& log_bias, SegmenterMaps& maps);

// Throws std::invalid_argument naming the map whose size does not fit.
std::vector<GroupedInstance> GroupInstances(const SegmenterMaps& maps,
                                            const GroupingOptions& options = {});

// Centres as step 1 finds them: (u, v) in head pixels and the peak value.
struct CentrePeak {
  int u = 0, v = 0;
  float value = 0;
};
std::vector<CentrePeak> FindCentres(const std::vector<float>& centre, int width, int height,
                                    const GroupingOptions& options);

// Where head cell `index` (u or v) lies in the full-resolution frame: the centre of the cell,
// (index + 0.5) * stride - 0.5 pixels.
float CalcFramePosition(int index, int stride);

// The full-resolution pixel of a peak (its frame position rounded, inside a frame of
// `width` x `height`), as the class-aware vote reads it.
std::pair<int, int> CalcFramePixel(const CentrePeak& peak, int stride, int width, int height);

}  // namespace mqa::perception
