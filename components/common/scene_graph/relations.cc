#include "components/common/scene_graph/relations.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>

namespace mqa::graph {

std::string_view RelationModeName(RelationMode mode) {
  switch (mode) {
    case RelationMode::kMask:
      return "mask";
    case RelationMode::kLearned:
      return "learned";
    case RelationMode::kPaper:
      break;
  }
  return "paper";
}

RelationMode ParseRelationMode(std::string_view name) {
  if (name == "paper") return RelationMode::kPaper;
  if (name == "mask") return RelationMode::kMask;
  if (name == "learned") return RelationMode::kLearned;
  throw std::invalid_argument("relations: expected paper|mask|learned, got '" + std::string(name) +
                              "'");
}

std::string ThresholdText(double threshold) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", threshold);
  return text;
}

double AppliedLearnedThreshold(const RelationOptions& options) {
  if (options.mode != RelationMode::kLearned) return -1;
  if (options.learned_threshold >= 0) return options.learned_threshold;
  return options.scorer != nullptr ? options.scorer->threshold() : -1;
}

// ---- box metrics -----------------------------------------------------------------

double BoxIntersectionArea(const BoxPx& a, const BoxPx& b) {
  const double iw = std::min(a.x + a.w, b.x + b.w) - std::max(a.x, b.x);
  const double ih = std::min(a.y + a.h, b.y + b.h) - std::max(a.y, b.y);
  return (iw > 0 && ih > 0) ? iw * ih : 0.0;
}

double BoxIou(const BoxPx& a, const BoxPx& b) {
  const double inter = BoxIntersectionArea(a, b);
  const double uni = a.Area() + b.Area() - inter;
  return uni > 0 ? inter / uni : 0.0;
}

double NormalisedCentreDistance(const BoxPx& a, const BoxPx& b) {
  // sqrt of the sum of squares, not std::hypot: box sides and centres are far from overflow,
  // hypot was a few percent of a frame's relations, and its rounding (glibc 2.36) put some
  // l of exactly 1 or 0.5 an ulp below it (relations_test, PaperNearbyAndNoneBoundary).
  const auto norm = [](double x, double y) { return std::sqrt(x * x + y * y); };
  const double diag = std::max(norm(a.w, a.h), norm(b.w, b.h));
  if (diag <= 0) return std::numeric_limits<double>::infinity();
  return norm(a.CentreX() - b.CentreX(), a.CentreY() - b.CentreY()) / diag;
}

PairClass ClassifyPaper(const BoxPx& a, const BoxPx& b, const RelationOptions& options) {
  if (BoxIou(a, b) >= options.stacked_iou) return PairClass::kStacked;
  const double l = NormalisedCentreDistance(a, b);
  if (l < options.stacked_l) return PairClass::kStacked;
  if (l < options.nearby_l) return PairClass::kNearby;
  return PairClass::kNone;
}

// ---- which one is above --------------------------------------------------------

namespace {

// Median of `v` (reordered); NaN when empty.
double Median(std::vector<float>& v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  double m = v[mid];
  if (v.size() % 2 == 0) {
    m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid)));
  }
  return m;
}

// Finite depths of `d`'s mask pixels inside [u0, u1) x [v0, v1).
std::vector<float> MaskDepths(const Detection& d, const DepthMap& depth, int u0, int v0, int u1,
                              int v1) {
  std::vector<float> out;
  if (d.mask.width == 0 || depth.width == 0) return out;
  u0 = std::max(u0, 0);
  v0 = std::max(v0, 0);
  u1 = std::min(u1, d.mask.width);
  v1 = std::min(v1, d.mask.height);
  for (int v = v0; v < v1; ++v) {
    for (int u = u0; u < u1; ++u) {
      if (!d.mask.At(u, v)) continue;
      const float z = depth.At(u, v);
      if (std::isfinite(z)) out.push_back(z);
    }
  }
  return out;
}

// Pixel range of a box edge, clamped to int (pixel centres at integers).
int BoxMin(double x) { return static_cast<int>(std::clamp(std::floor(x), -1e9, 1e9)); }
int BoxMax(double x) { return static_cast<int>(std::clamp(std::ceil(x), -1e9, 1e9)); }

}  // namespace

bool CalcUpper(const Detection& a, const Detection& b, const DepthMap& depth) {
  // Rule 1: over the intersection of the boxes (pixel centres at integers).
  const int u0 = static_cast<int>(std::ceil(std::max(a.bbox.x, b.bbox.x)));
  const int v0 = static_cast<int>(std::ceil(std::max(a.bbox.y, b.bbox.y)));
  const int u1 = static_cast<int>(std::ceil(std::min(a.bbox.x + a.bbox.w, b.bbox.x + b.bbox.w)));
  const int v1 = static_cast<int>(std::ceil(std::min(a.bbox.y + a.bbox.h, b.bbox.y + b.bbox.h)));
  if (u0 < u1 && v0 < v1) {
    std::vector<float> za = MaskDepths(a, depth, u0, v0, u1, v1);
    std::vector<float> zb = MaskDepths(b, depth, u0, v0, u1, v1);
    if (!za.empty() && !zb.empty()) {
      const double ma = Median(za), mb = Median(zb);
      if (ma != mb) return ma < mb;
    } else if (!za.empty() || !zb.empty()) {
      return !za.empty();
    }
  }
  // Rule 2: over the whole masks (inside their own boxes: the box is the mask's).
  std::vector<float> za = MaskDepths(a, depth, BoxMin(a.bbox.x), BoxMin(a.bbox.y),
                                     BoxMax(a.bbox.x + a.bbox.w), BoxMax(a.bbox.y + a.bbox.h));
  std::vector<float> zb = MaskDepths(b, depth, BoxMin(b.bbox.x), BoxMin(b.bbox.y),
                                     BoxMax(b.bbox.x + b.bbox.w), BoxMax(b.bbox.y + b.bbox.h));
  if (!za.empty() && !zb.empty()) {
    const double ma = Median(za), mb = Median(zb);
    if (ma != mb) return ma < mb;
  }
  // Rule 3: the less covered one, then the smaller id.
  if (a.visible_fraction != b.visible_fraction) return a.visible_fraction > b.visible_fraction;
  return a.id < b.id;
}

// ---- mask contacts -----------------------------------------------------------------

namespace {

// What touches what in one frame (mode `mask`), into `s` (n = the number of detections):
//   steps[i * n + j], i < j: depth steps (depth of j's pixel - depth of i's pixel, metres)
//     across every contact between the masks of detections i and j;
//   touching_px[a * n + b]: how many pixels of a touch a pixel of b (any order of a and b);
//   occluded_px[i]: i's pixels touching a pixel of another mask nearer than them by more
//     than occluding_step_m (its occluded boundary);
//   area_px[i]: i's pixels in the label image;
//   boundary_px[i]: i's pixels with another label (or none) within the radius.
// With `extras` (mode `learned`) also sum_u / sum_v and depths (every finite depth of i).
void CalcContacts(const FrameDetections& frame, const DepthMap& depth, int radius, int step_radius,
                  double occluding_step_m, bool extras, RelationScratch& s) {
  const int w = frame.width, h = frame.height;
  const size_t n = frame.detections.size();
  // Reset the buffers (their capacity stays).
  s.label.assign(static_cast<size_t>(w) * h, -1);
  s.run_end.resize(s.label.size());
  s.uniform.resize(s.label.size());
  if (s.steps.size() < n * n) s.steps.resize(n * n);
  for (size_t k = 0; k < n * n; ++k) s.steps[k].clear();
  s.touching_px.assign(n * n, 0);
  s.occluded_px.assign(n, 0);
  s.area_px.assign(n, 0);
  s.boundary_px.assign(n, 0);
  if (extras) {
    s.sum_u.assign(n, 0.0);
    s.sum_v.assign(n, 0.0);
    if (s.depths.size() < n) s.depths.resize(n);
    s.touch_depth_sum.assign(n * n, 0.0);
    s.touch_depth_n.assign(n * n, 0);
    for (size_t i = 0; i < n; ++i) s.depths[i].clear();
  }
  std::vector<int>& label = s.label;
  // Label image: the index of the detection owning each pixel, -1 for none.
  for (size_t i = 0; i < n; ++i) {
    const Detection& d = frame.detections[i];
    if (d.mask.width == 0) continue;
    // Inside the detection's box only (the box is the mask's).
    const int u0 = std::max(BoxMin(d.bbox.x), 0), u1 = std::min(BoxMax(d.bbox.x + d.bbox.w), w);
    const int v0 = std::max(BoxMin(d.bbox.y), 0), v1 = std::min(BoxMax(d.bbox.y + d.bbox.h), h);
    for (int v = v0; v < v1; ++v) {
      for (int u = u0; u < u1; ++u) {
        if (d.mask.At(u, v)) label[static_cast<size_t>(v) * w + u] = static_cast<int>(i);
      }
    }
  }
  // Row runs of one label: where each pixel's run ends, and whether the run covers the pixel's
  // whole row window (u - radius .. u + radius, clipped to the image). A pixel whose column
  // window is all such pixels of its own label touches no other mask, and the loop below skips
  // its neighbours.
  for (int v = 0; v < h; ++v) {
    const size_t r0 = static_cast<size_t>(v) * w;
    for (int start = 0; start < w;) {
      int end = start;
      while (end + 1 < w && label[r0 + end + 1] == label[r0 + start]) ++end;
      for (int u = start; u <= end; ++u) {
        s.run_end[r0 + u] = end;
        s.uniform[r0 + u] = std::max(u - radius, 0) >= start && std::min(u + radius, w - 1) <= end;
      }
      start = end + 1;
    }
  }
  const auto interior = [&](int u, int v, int a) {
    for (int vv = std::max(v - radius, 0); vv <= std::min(v + radius, h - 1); ++vv) {
      const size_t k = static_cast<size_t>(vv) * w + u;
      if (!s.uniform[k] || label[k] != a) return false;
    }
    return true;
  };
  const bool has_depth = depth.width > 0;
  // Each pixel against its neighbours within the radius.
  std::vector<int> others;                        // labels touching this pixel
  std::vector<std::vector<float>*> others_steps;  // their steps with this pixel's label
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const int a = label[static_cast<size_t>(v) * w + u];
      if (a < 0) continue;
      ++s.area_px[static_cast<size_t>(a)];
      const float za = has_depth ? depth.At(u, v) : std::nanf("");
      if (extras) {
        s.sum_u[static_cast<size_t>(a)] += u;
        s.sum_v[static_cast<size_t>(a)] += v;
        if (std::isfinite(za)) s.depths[static_cast<size_t>(a)].push_back(za);
      }
      if (interior(u, v, a)) continue;  // no other label within the radius
      ++s.boundary_px[static_cast<size_t>(a)];
      bool occluded = false;
      others.clear();
      // Row by row over the window, a run of one label at a time: runs of no mask and of a
      // are skipped whole.
      for (int vv = std::max(v - radius, 0); vv <= std::min(v + radius, h - 1); ++vv) {
        const size_t r0 = static_cast<size_t>(vv) * w;
        const int last = std::min(u + radius, w - 1);
        for (int uu = std::max(u - radius, 0); uu <= last;) {
          const int b = label[r0 + uu];
          const int end = std::min(s.run_end[r0 + uu], last);
          if (b >= 0 && b != a) {
            if (std::find(others.begin(), others.end(), b) == others.end()) others.push_back(b);
            std::vector<float>* steps = b > a ? &s.steps[static_cast<size_t>(a) * n + b] : nullptr;
            for (int x = uu; x <= end; ++x) {
              const float zb = has_depth ? depth.data[r0 + x] : std::nanf("");
              const bool finite = std::isfinite(za) && std::isfinite(zb);
              if (finite && zb < za - occluding_step_m) occluded = true;
              if (steps != nullptr && finite) steps->push_back(zb - za);
            }
          }
          uu = end + 1;
        }
      }
      for (int b : others) ++s.touching_px[static_cast<size_t>(a) * n + b];
      if (extras && std::isfinite(za)) {
        for (int b : others) {
          s.touch_depth_sum[static_cast<size_t>(a) * n + b] += za;
          ++s.touch_depth_n[static_cast<size_t>(a) * n + b];
        }
      }
      if (occluded) ++s.occluded_px[static_cast<size_t>(a)];
      // Farther pairs from this touching pixel to the masks it touches sample the depth step
      // too (from the touching pixels of either mask, whichever side the boundary is off).
      if (others.empty() || step_radius <= radius || !std::isfinite(za)) continue;
      // The steps vector of (a, b) for each touched b.
      others_steps.clear();
      for (int b : others) {
        others_steps.push_back(&s.steps[static_cast<size_t>(std::min(a, b)) * n + std::max(a, b)]);
      }
      // Row by row over the window, a run of one label at a time: runs of no mask, of a and of
      // masks a does not touch here are skipped whole.
      for (int vv = std::max(v - step_radius, 0); vv <= std::min(v + step_radius, h - 1); ++vv) {
        const size_t r0 = static_cast<size_t>(vv) * w;
        const bool inner_row = std::abs(vv - v) <= radius;  // its middle was counted above
        const int last = std::min(u + step_radius, w - 1);
        for (int uu = std::max(u - step_radius, 0); uu <= last;) {
          const int b = label[r0 + uu];
          const int end = std::min(s.run_end[r0 + uu], last);
          const auto it =
              b < 0 || b == a ? others.end() : std::find(others.begin(), others.end(), b);
          if (it != others.end()) {
            std::vector<float>& steps = *others_steps[static_cast<size_t>(it - others.begin())];
            // steps of {i, j} hold depth(j's pixel) - depth(i's pixel), i < j.
            const auto sample = [&](int x0, int x1) {
              for (int x = x0; x <= x1; ++x) {
                const float zb = depth.data[r0 + x];
                if (std::isfinite(zb)) steps.push_back(a < b ? zb - za : za - zb);
              }
            };
            if (inner_row) {
              sample(uu, std::min(end, u - radius - 1));
              sample(std::max(uu, u + radius + 1), end);
            } else {
              sample(uu, end);
            }
          }
          uu = end + 1;
        }
      }
    }
  }
}

// Rule 4: the estimated area of `lower` (index l) that `upper` (index u) covers.
double CoveredPx(const RelationScratch& c, size_t n, int u, int l, const Detection& lower) {
  const int area = c.area_px[static_cast<size_t>(l)];
  const double vis = std::max(lower.visible_fraction, 0.01);
  const double hidden = area * (1.0 / vis - 1.0);
  const int along = c.touching_px[static_cast<size_t>(l) * n + u];
  const int boundary = std::max(c.occluded_px[static_cast<size_t>(l)], 1);
  return hidden * std::min(1.0, static_cast<double>(along) / boundary);
}

// Appends `upper above lower` and `lower below upper`.
void AddStacked(int upper, int lower, int step, std::vector<Edge>& edges) {
  edges.push_back(Edge{upper, lower, Relation::kAbove, step, EdgeSource::kObservedNow});
  edges.push_back(Edge{lower, upper, Relation::kBelow, step, EdgeSource::kObservedNow});
}

void AddNearby(int a, int b, int step, std::vector<Edge>& edges) {
  edges.push_back(
      Edge{std::min(a, b), std::max(a, b), Relation::kNearby, step, EdgeSource::kObservedNow});
}

}  // namespace

namespace {

// Sizes must agree where masks or depth are given.
void CheckSizes(const FrameDetections& frame, const DepthMap& depth) {
  if (depth.width != 0 && (depth.width != frame.width || depth.height != frame.height ||
                           depth.data.size() != static_cast<size_t>(depth.width) * depth.height)) {
    throw std::invalid_argument("depth: size does not match the frame's width x height");
  }
  for (const Detection& d : frame.detections) {
    if (d.mask.width == 0 && d.mask.data.empty()) continue;
    if (d.mask.width != frame.width || d.mask.height != frame.height ||
        d.mask.data.size() != static_cast<size_t>(d.mask.width) * d.mask.height) {
      throw std::invalid_argument("detections[id " + std::to_string(d.id) +
                                  "].mask: size does not match the frame");
    }
  }
}

// Three order statistics of v as if sorted (v is reordered; 0 when empty): the values at
// fractions f_lo <= 0.5 and f_hi >= 0.5 (the sorted index f * (n - 1) rounded half up) and
// the median (the mean of the two middle values when n is even). One
// selection for the median, then one in each half: about 2n steps, not a sort.
void Quantiles(std::vector<float>& v, double f_lo, double f_hi, float* lo, float* median,
               float* hi) {
  if (v.empty()) {
    *lo = *median = *hi = 0.0f;
    return;
  }
  const size_t n = v.size(), mid = (n - 1) / 2;
  const auto at = [&](size_t k) { return v.begin() + static_cast<std::ptrdiff_t>(k); };
  std::nth_element(v.begin(), at(mid), v.end());
  const float m = v[mid];
  // The upper middle (n even): the least value above the lower middle.
  const float m2 = n % 2 == 0 ? *std::min_element(at(mid + 1), v.end()) : m;
  *median = 0.5f * (m + m2);
  const auto index = [&](double f) {
    return std::min(static_cast<size_t>(f * static_cast<double>(n - 1) + 0.5), n - 1);
  };
  const size_t k_lo = index(f_lo), k_hi = index(f_hi);
  if (k_lo < mid) std::nth_element(v.begin(), at(k_lo), at(mid));
  *lo = k_lo < mid ? v[k_lo] : m;
  if (k_hi > mid) std::nth_element(at(mid + 1), at(k_hi), v.end());
  *hi = k_hi > mid ? v[k_hi] : m;
}

}  // namespace

const std::vector<std::string>& PairFeatureNames() {
  static const std::vector<std::string> names = {"touch_a_px",
                                                 "touch_b_px",
                                                 "touch_a_share",
                                                 "touch_b_share",
                                                 "steps",
                                                 "step_q25_m",
                                                 "step_median_m",
                                                 "step_q75_m",
                                                 "steps_a_nearer",
                                                 "steps_b_nearer",
                                                 "area_a_px",
                                                 "area_b_px",
                                                 "visible_a",
                                                 "visible_b",
                                                 "depth_a_q05_m",
                                                 "depth_a_q50_m",
                                                 "depth_a_q95_m",
                                                 "depth_b_q05_m",
                                                 "depth_b_q50_m",
                                                 "depth_b_q95_m",
                                                 "median_b_less_a",
                                                 "top_b_less_a",
                                                 "bottom_b_less_a",
                                                 "box_iou",
                                                 "box_l",
                                                 "box_inter_a",
                                                 "box_inter_b",
                                                 "occluded_a_px",
                                                 "occluded_b_px",
                                                 "covered_b_by_a",
                                                 "covered_a_by_b",
                                                 "boundary_a_px",
                                                 "boundary_b_px",
                                                 "outward_b_of_a",
                                                 "radius_a",
                                                 "centre_distance",
                                                 "contact_a_less_median_a",
                                                 "contact_b_less_median_b",
                                                 "contact_b_less_contact_a"};
  return names;
}

void CalcPairFeatures(const FrameDetections& frame, const DepthMap& depth,
                      const RelationOptions& options, const std::vector<std::string>& categories,
                      RelationScratch* scratch) {
  CheckSizes(frame, depth);
  RelationScratch& s = *scratch;
  const std::vector<Detection>& dets = frame.detections;
  const size_t n = dets.size();
  CalcContacts(frame, depth, std::max(options.touch_radius_px, 1),
               std::max(options.step_radius_px, options.touch_radius_px), options.occluding_step_m,
               /*extras=*/true, s);
  s.pair_first.clear();
  s.pair_second.clear();
  s.pair_features.clear();
  // Per detection: depth quantiles (the depths sorted in place), centroid, category index.
  struct Own {
    float q05 = 0, q50 = 0, q95 = 0;
    double cu = 0, cv = 0;
    int category = -1;
  };
  std::vector<Own> own(n);
  const double cx = 0.5 * (frame.width - 1), cy = 0.5 * (frame.height - 1);
  const double half_diag = std::max(std::hypot(cx, cy), 1.0);
  for (size_t i = 0; i < n; ++i) {
    Quantiles(s.depths[i], 0.05, 0.95, &own[i].q05, &own[i].q50, &own[i].q95);
    const int area = std::max(s.area_px[i], 1);
    own[i].cu = s.sum_u[i] / area;
    own[i].cv = s.sum_v[i] / area;
    const auto it = std::find(categories.begin(), categories.end(), dets[i].category);
    own[i].category = it == categories.end() ? -1 : static_cast<int>(it - categories.begin());
  }
  const int cols = PairFeatureCount(categories.size());
  // The step quantiles of the pair of the rows being written, and how many of its steps
  // exceed depth_step_m either way (computed once for both orders).
  float q_lo = 0, q_mid = 0, q_hi = 0;
  int first_nearer = 0, second_nearer = 0;
  const auto row = [&](size_t a, size_t b, const std::vector<float>& steps, bool a_first) {
    // steps hold depth(second of the unordered pair) - depth(first): a_first says whether
    // a is that first one; the features use depth(b) - depth(a) (> 0: a nearer).
    const float sign = a_first ? 1.0f : -1.0f;
    const size_t m = steps.size();
    const int a_nearer = a_first ? first_nearer : second_nearer;
    const int b_nearer = a_first ? second_nearer : first_nearer;
    const Detection &da = dets[a], &db = dets[b];
    const double inter = BoxIntersectionArea(da.bbox, db.bbox);
    const int touch_a = s.touching_px[a * n + b], touch_b = s.touching_px[b * n + a];
    const double ru = own[a].cu - cx, rv = own[a].cv - cy, rn = std::hypot(ru, rv);
    const double du = own[b].cu - own[a].cu, dv = own[b].cv - own[a].cv, dn = std::hypot(du, dv);
    const bool has_a = !s.depths[a].empty(), has_b = !s.depths[b].empty();
    const float l = static_cast<float>(NormalisedCentreDistance(da.bbox, db.bbox));
    // Mean depth of each one's pixels along the contact: a raised toward b (resting on its
    // edge) is nearer there than over its whole mask.
    const int na = s.touch_depth_n[a * n + b], nb = s.touch_depth_n[b * n + a];
    const bool ca_ok = na > 0, cb_ok = nb > 0;
    const double contact_a = ca_ok ? s.touch_depth_sum[a * n + b] / na : 0.0;
    const double contact_b = cb_ok ? s.touch_depth_sum[b * n + a] / nb : 0.0;
    const float f[kPairGeometricFeatures] = {
        static_cast<float>(touch_a),
        static_cast<float>(touch_b),
        static_cast<float>(touch_a) / static_cast<float>(std::max(s.boundary_px[a], 1)),
        static_cast<float>(touch_b) / static_cast<float>(std::max(s.boundary_px[b], 1)),
        static_cast<float>(m),
        a_first ? q_lo : -q_hi,
        sign * q_mid,
        a_first ? q_hi : -q_lo,
        m > 0 ? static_cast<float>(a_nearer) / static_cast<float>(m) : 0.0f,
        m > 0 ? static_cast<float>(b_nearer) / static_cast<float>(m) : 0.0f,
        static_cast<float>(s.area_px[a]),
        static_cast<float>(s.area_px[b]),
        static_cast<float>(da.visible_fraction),
        static_cast<float>(db.visible_fraction),
        own[a].q05,
        own[a].q50,
        own[a].q95,
        own[b].q05,
        own[b].q50,
        own[b].q95,
        has_a && has_b ? own[b].q50 - own[a].q50 : 0.0f,
        has_a && has_b ? own[b].q05 - own[a].q05 : 0.0f,
        has_a && has_b ? own[b].q95 - own[a].q95 : 0.0f,
        static_cast<float>(BoxIou(da.bbox, db.bbox)),
        std::isfinite(l) ? l : 1e3f,
        static_cast<float>(da.bbox.Area() > 0 ? inter / da.bbox.Area() : 0.0),
        static_cast<float>(db.bbox.Area() > 0 ? inter / db.bbox.Area() : 0.0),
        static_cast<float>(s.occluded_px[a]),
        static_cast<float>(s.occluded_px[b]),
        static_cast<float>(CoveredPx(s, n, static_cast<int>(a), static_cast<int>(b), db)),
        static_cast<float>(CoveredPx(s, n, static_cast<int>(b), static_cast<int>(a), da)),
        static_cast<float>(s.boundary_px[a]),
        static_cast<float>(s.boundary_px[b]),
        rn > 0 && dn > 0 ? static_cast<float>((du * ru + dv * rv) / (rn * dn)) : 0.0f,
        static_cast<float>(rn / half_diag),
        static_cast<float>(dn / half_diag),
        ca_ok ? static_cast<float>(contact_a) - own[a].q50 : 0.0f,
        cb_ok ? static_cast<float>(contact_b) - own[b].q50 : 0.0f,
        ca_ok && cb_ok ? static_cast<float>(contact_b - contact_a) : 0.0f};
    s.pair_first.push_back(static_cast<int>(a));
    s.pair_second.push_back(static_cast<int>(b));
    const size_t base = s.pair_features.size();
    s.pair_features.resize(base + static_cast<size_t>(cols), 0.0f);
    std::copy(std::begin(f), std::end(f),
              s.pair_features.begin() + static_cast<std::ptrdiff_t>(base));
    const size_t k = categories.size();
    if (own[a].category >= 0) s.pair_features[base + kPairGeometricFeatures + own[a].category] = 1;
    if (own[b].category >= 0) {
      s.pair_features[base + kPairGeometricFeatures + k + own[b].category] = 1;
    }
  };
  // Candidates: touching masks or overlapping boxes; both orders, one after the other.
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      const bool touch = s.touching_px[i * n + j] > 0 || s.touching_px[j * n + i] > 0;
      if (!touch && BoxIntersectionArea(dets[i].bbox, dets[j].bbox) <= 0) continue;
      std::vector<float>& steps = s.steps[i * n + j];
      const float t = static_cast<float>(options.depth_step_m);
      first_nearer = 0;
      second_nearer = 0;
      for (float x : steps) {
        first_nearer += x > t;
        second_nearer += x < -t;
      }
      Quantiles(steps, 0.25, 0.75, &q_lo, &q_mid, &q_hi);
      row(i, j, steps, true);
      row(j, i, steps, false);
    }
  }
}

std::vector<Edge> CalcFrameRelations(const FrameDetections& frame, const DepthMap& depth,
                                     const RelationOptions& options, RelationScratch* scratch) {
  CheckSizes(frame, depth);
  std::vector<Edge> edges;
  const std::vector<Detection>& dets = frame.detections;
  if (options.mode == RelationMode::kPaper) {
    // The paper's rule per pair; depth picks the upper one.
    for (size_t i = 0; i < dets.size(); ++i) {
      for (size_t j = i + 1; j < dets.size(); ++j) {
        const PairClass c = ClassifyPaper(dets[i].bbox, dets[j].bbox, options);
        if (c == PairClass::kStacked) {
          const bool i_up = CalcUpper(dets[i], dets[j], depth);
          AddStacked(i_up ? dets[i].id : dets[j].id, i_up ? dets[j].id : dets[i].id, frame.step,
                     edges);
        } else if (c == PairClass::kNearby) {
          AddNearby(dets[i].id, dets[j].id, frame.step, edges);
        }
      }
    }
  } else {
    RelationScratch local;
    RelationScratch& contacts = scratch != nullptr ? *scratch : local;
    const size_t n = dets.size();
    // above[u * n + l]: detection u lies on detection l (indices).
    std::vector<char> above(n * n, 0);
    if (options.mode == RelationMode::kLearned) {
      // Ours, trained: the scorer on both orders of every candidate pair.
      if (options.scorer == nullptr) {
        throw std::invalid_argument("relations: mode learned needs a relation model (scorer)");
      }
      const PairScorer& scorer = *options.scorer;
      if (options.learned_threshold > 1) {
        throw std::invalid_argument("relations: learned_threshold must be <= 1");
      }
      const double threshold = AppliedLearnedThreshold(options);
      CalcPairFeatures(frame, depth, options, scorer.categories(), &contacts);
      const size_t cols = static_cast<size_t>(PairFeatureCount(scorer.categories().size()));
      for (size_t r = 0; r + 1 < contacts.pair_first.size(); r += 2) {
        const size_t i = static_cast<size_t>(contacts.pair_first[r]);
        const size_t j = static_cast<size_t>(contacts.pair_second[r]);
        const double s_ij = scorer.Score(&contacts.pair_features[r * cols]);
        const double s_ji = scorer.Score(&contacts.pair_features[(r + 1) * cols]);
        const int upper = LearnedStack(s_ij, s_ji, threshold);
        if (upper < 0) continue;
        above[upper == 0 ? i * n + j : j * n + i] = 1;
      }
    } else {
      // Ours: stacked only across touching masks with a depth step, where the upper one
      // covers enough of the lower one.
      CalcContacts(frame, depth, std::max(options.touch_radius_px, 1),
                   std::max(options.step_radius_px, options.touch_radius_px),
                   options.occluding_step_m, /*extras=*/false, contacts);
      for (size_t i = 0; i < n; ++i) {
        for (size_t j = i + 1; j < n; ++j) {
          const int ii = static_cast<int>(i), jj = static_cast<int>(j);
          std::vector<float>& steps = contacts.steps[i * n + j];
          if (steps.empty()) continue;
          const double step_m = Median(steps);  // > 0: j farther, i on top
          const bool i_up = step_m > 0;
          // The lower one must be partly covered: side by side, a taller neighbour also
          // makes a depth step across the contact, but hides nothing of the other.
          const Detection& lower = i_up ? dets[j] : dets[i];
          if (std::abs(step_m) > options.depth_step_m &&
              lower.visible_fraction < options.max_lower_visible_fraction &&
              CoveredPx(contacts, n, i_up ? ii : jj, i_up ? jj : ii, lower) >=
                  options.min_covered_px) {
            above[i_up ? i * n + j : j * n + i] = 1;
          }
        }
      }
      // Through a stack: A on C and C on B, and A's box over B's by enough, then A lies over
      // B too (the truth's relation is about columns, touching or not). Repeated until no new
      // pair: a chain of any length.
      if (options.through_stack_overlap_px > 0) {
        for (bool grew = true; grew;) {
          grew = false;
          for (size_t a = 0; a < n; ++a)
            for (size_t c = 0; c < n; ++c) {
              if (!above[a * n + c]) continue;
              for (size_t b = 0; b < n; ++b) {
                if (b == a || !above[c * n + b] || above[a * n + b] || above[b * n + a]) continue;
                if (BoxIntersectionArea(dets[a].bbox, dets[b].bbox) <
                    options.through_stack_overlap_px) {
                  continue;
                }
                above[a * n + b] = 1;
                grew = true;
              }
            }
        }
      }
    }
    // Edges: the stacked pairs, and nearby for the others close enough.
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = i + 1; j < n; ++j) {
        if (above[i * n + j]) {
          AddStacked(dets[i].id, dets[j].id, frame.step, edges);
        } else if (above[j * n + i]) {
          AddStacked(dets[j].id, dets[i].id, frame.step, edges);
        } else if (NormalisedCentreDistance(dets[i].bbox, dets[j].bbox) < options.nearby_l) {
          AddNearby(dets[i].id, dets[j].id, frame.step, edges);
        }
      }
    }
  }
  std::sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) {
    return std::tie(a.src, a.dst, a.relation) < std::tie(b.src, b.dst, b.relation);
  });
  return edges;
}

}  // namespace mqa::graph
