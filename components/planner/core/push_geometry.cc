#include "components/planner/core/push_geometry.h"

#include <algorithm>
#include <cmath>

namespace mqa::planner {

double OverlapAreaPx(const graph::BoxPx& a, const graph::BoxPx& b) {
  const double w = std::min(a.x + a.w, b.x + b.w) - std::max(a.x, b.x);
  const double h = std::min(a.y + a.h, b.y + b.h) - std::max(a.y, b.y);
  return (w > 0 && h > 0) ? w * h : 0.0;
}

double OutsideBinAreaPx(const graph::BoxPx& a) {
  const graph::BoxPx bin{kBinLoPx, kBinLoPx, kBinHiPx - kBinLoPx, kBinHiPx - kBinLoPx};
  return a.Area() - OverlapAreaPx(a, bin);
}

double CellCentrePx(int g) { return kCellPx * g + 0.5 * kCellPx; }

std::vector<PushCandidate> CandidatePushes(const graph::BoxPx& box, const graph::BoxPx& keep_clear,
                                           const std::vector<graph::BoxPx>& others,
                                           double approach_px) {
  std::vector<PushCandidate> out;
  const double area = std::max(1.0, box.Area());
  for (int d = 0; d < kDirections; ++d) {
    // Start behind the box's support along the push direction.
    const double ux = std::cos(d * M_PI / 4), uy = std::sin(d * M_PI / 4);
    const double half = 0.5 * (std::abs(ux) * box.w + std::abs(uy) * box.h);
    const double sx = box.CentreX() - (half + approach_px) * ux;
    const double sy = box.CentreY() - (half + approach_px) * uy;
    const int gx = static_cast<int>(std::lround((sx - 0.5 * kCellPx) / kCellPx));
    const int gy = static_cast<int>(std::lround((sy - 0.5 * kCellPx) / kCellPx));
    if (gx < 0 || gy < 0 || gx >= kGridCells || gy >= kGridCells) continue;
    const double cx = CellCentrePx(gx), cy = CellCentrePx(gy);
    if (cx < kBinLoPx || cx > kBinHiPx || cy < kBinLoPx || cy > kBinHiPx) continue;

    // Where the box ends: moved by the push length less the gap before contact.
    const double travel = std::max(0.0, kPushPx - approach_px);
    graph::BoxPx end = box;
    end.x += travel * ux;
    end.y += travel * uy;
    double score = 10.0 * OverlapAreaPx(end, keep_clear) / area;
    bool lands_on_other = false;
    for (const auto& o : others) {
      score += OverlapAreaPx(end, o) / area;
      if (cx >= o.x && cx < o.x + o.w && cy >= o.y && cy < o.y + o.h) lands_on_other = true;
    }
    score += 5.0 * OutsideBinAreaPx(end) / area;
    if (lands_on_other) score += 2.0;
    out.push_back({{gx, gy, d}, score});
  }
  std::stable_sort(out.begin(), out.end(), [](const PushCandidate& a, const PushCandidate& b) {
    return a.score < b.score;
  });
  return out;
}

}  // namespace mqa::planner
