#include "components/common/scene_graph/relations.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>

namespace mqa::graph {

std::string_view RelationModeName(RelationMode mode) {
  return mode == RelationMode::kMask ? "mask" : "paper";
}

RelationMode ParseRelationMode(std::string_view name) {
  if (name == "paper") return RelationMode::kPaper;
  if (name == "mask") return RelationMode::kMask;
  throw std::invalid_argument("relations: expected paper|mask, got '" + std::string(name) + "'");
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
  const double diag = std::max(std::hypot(a.w, a.h), std::hypot(b.w, b.h));
  if (diag <= 0) return std::numeric_limits<double>::infinity();
  return std::hypot(a.CentreX() - b.CentreX(), a.CentreY() - b.CentreY()) / diag;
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
//   area_px[i]: i's pixels in the label image.
void CalcContacts(const FrameDetections& frame, const DepthMap& depth, int radius, int step_radius,
                  double occluding_step_m, RelationScratch& s) {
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
      if (interior(u, v, a)) continue;  // no other label within the radius
      const float za = has_depth ? depth.At(u, v) : std::nanf("");
      bool occluded = false;
      others.clear();
      for (int vv = std::max(v - radius, 0); vv <= std::min(v + radius, h - 1); ++vv) {
        for (int uu = std::max(u - radius, 0); uu <= std::min(u + radius, w - 1); ++uu) {
          const int b = label[static_cast<size_t>(vv) * w + uu];
          if (b < 0 || b == a) continue;
          if (std::find(others.begin(), others.end(), b) == others.end()) others.push_back(b);
          const float zb = has_depth ? depth.At(uu, vv) : std::nanf("");
          const bool finite = std::isfinite(za) && std::isfinite(zb);
          if (finite && zb < za - occluding_step_m) occluded = true;
          if (b > a && finite) s.steps[static_cast<size_t>(a) * n + b].push_back(zb - za);
        }
      }
      for (int b : others) ++s.touching_px[static_cast<size_t>(a) * n + b];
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

std::vector<Edge> CalcFrameRelations(const FrameDetections& frame, const DepthMap& depth,
                                     const RelationOptions& options, RelationScratch* scratch) {
  // Sizes must agree where masks or depth are given.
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
    // Ours: stacked only across touching masks with a depth step, where the upper one
    // covers enough of the lower one.
    RelationScratch local;
    RelationScratch& contacts = scratch != nullptr ? *scratch : local;
    CalcContacts(frame, depth, std::max(options.touch_radius_px, 1),
                 std::max(options.step_radius_px, options.touch_radius_px),
                 options.occluding_step_m, contacts);
    const size_t n = dets.size();
    // above[u * n + l]: detection u lies on detection l (indices).
    std::vector<char> above(n * n, 0);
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
