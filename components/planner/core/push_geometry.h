#pragma once
// Push geometry on the estimated scene: where to start a push that moves one
// object off a region, on the 28 x 28 grid of the 224 x 224 image
// (CONTRIBUTING.md, World conventions): cell (gx, gy) is pixel (8 gx + 4, 8 gy + 4);
// direction d points along (cos(d 45 deg), sin(d 45 deg)) in image (u, v); the rod's
// axis starts over the cell centre and moves 56 px at the bin floor.
//
// A candidate push of box P in direction d starts `approach_px` behind P's edge
// (so the rod comes down beside P, not on it) and is scored by where P ends up,
// translated by the push length less the approach gap:
//   score = 10 * overlap(end, keep_clear) / area(P)      (it must leave the region)
//         +      overlap(end, other boxes) / area(P)     (prefer free space)
//         +  5 * area(end outside the bin floor) / area(P)
//         +  2 * [the start cell lies inside another box]  (the rod would land on it)
// Start cells whose centre lies outside the bin floor are never proposed (the
// driver refuses them). Lowest score first; ties by lower direction.

#include <vector>

#include "components/common/scene_graph/scene_graph.h"

namespace mqa::planner {

inline constexpr int kGridCells = 28;
inline constexpr int kCellPx = 8;
inline constexpr double kPushPx = 56.0;
inline constexpr int kDirections = 8;
// Bin floor interior in pixels along u and v (0.5 m floor seen from 1.0 m, f = 373.33 px).
inline constexpr double kBinLoPx = 111.5 - 373.33 * 0.25;
inline constexpr double kBinHiPx = 111.5 + 373.33 * 0.25;

struct GridPush {
  int grid_x = 0;
  int grid_y = 0;
  int direction = 0;
  bool operator==(const GridPush&) const = default;
};

struct PushCandidate {
  GridPush push;
  double score = 0;
};

// Area of the intersection of two boxes (px^2).
double OverlapAreaPx(const graph::BoxPx& a, const graph::BoxPx& b);
// Area of a box outside the bin floor interior (px^2).
double OutsideBinAreaPx(const graph::BoxPx& a);
// Pixel centre of a grid cell.
double CellCentrePx(int g);

// Every admissible push of `box` (one per direction at most), best first. `keep_clear` is the
// region the object must leave (usually its own box: what lies under it); `others` are the
// boxes of the other objects.
std::vector<PushCandidate> CandidatePushes(const graph::BoxPx& box, const graph::BoxPx& keep_clear,
                                           const std::vector<graph::BoxPx>& others,
                                           double approach_px = 6.0);

}  // namespace mqa::planner
