#include "simulation/oracle/footprint.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace mqa::oracle {

Eigen::Vector2d DirectionPx(int direction) {
  const double a = direction * std::numbers::pi / 4.0;
  return {std::cos(a), std::sin(a)};
}

Eigen::Vector2d ProjectPx(const Eigen::Vector3d& p_W) {
  const double depth = kCameraHeightM - p_W.z();
  return {kCentrePx + kFocalPx * p_W.x() / depth, kCentrePx - kFocalPx * p_W.y() / depth};
}

double BinLoPx() { return kCentrePx - kFocalPx * kBinHalfM / kCameraHeightM; }
double BinHiPx() { return kCentrePx + kFocalPx * kBinHalfM / kCameraHeightM; }

Eigen::Vector2d Footprint::Centroid() const {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& p : polygon) c += p;
  return polygon.empty() ? c : c / static_cast<double>(polygon.size());
}

double Footprint::Support(const Eigen::Vector2d& u) const {
  const Eigen::Vector2d c = Centroid();
  double s = 0.0;
  for (const auto& p : polygon) s = std::max(s, (p - c).dot(u));
  return s;
}

bool Footprint::Contains(const Eigen::Vector2d& p) const {
  const size_t n = polygon.size();
  if (n < 3) return false;
  int sign = 0;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[(i + 1) % n];
    const double cross = (b - a).x() * (p - a).y() - (b - a).y() * (p - a).x();
    const int s = cross > 0 ? 1 : (cross < 0 ? -1 : 0);
    if (s == 0) continue;
    if (sign == 0) sign = s;
    if (s != sign) return false;
  }
  return true;
}

Footprint Footprint::Translated(const Eigen::Vector2d& t) const {
  Footprint f = *this;
  for (auto& p : f.polygon) p += t;
  return f;
}

std::vector<Eigen::Vector2d> ConvexHull(std::vector<Eigen::Vector2d> pts) {
  std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (pts.size() < 3) return pts;
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> hull(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i - 1]) <= 0) --k;
    hull[k++] = pts[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

Footprint FootprintOf(const sim::ObjectGeometry& geometry, const Eigen::Isometry3d& X_WO) {
  std::vector<Eigen::Vector2d> corners;
  const Eigen::Vector3d& h = geometry.half_extents_m;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d p_O((i & 1 ? 1 : -1) * h.x(), (i & 2 ? 1 : -1) * h.y(),
                              (i & 4 ? 1 : -1) * h.z());
    corners.push_back(ProjectPx(X_WO * p_O));
  }
  return {geometry.id, ConvexHull(corners)};
}

namespace {
void Bounds(const Footprint& f, Eigen::Vector2d& lo, Eigen::Vector2d& hi) {
  lo = Eigen::Vector2d::Constant(1e9);
  hi = Eigen::Vector2d::Constant(-1e9);
  for (const auto& p : f.polygon) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
}
constexpr double kLatticePx = 2.0;
}  // namespace

double OverlapAreaPx(const Footprint& a, const Footprint& b) {
  Eigen::Vector2d alo, ahi, blo, bhi;
  Bounds(a, alo, ahi);
  Bounds(b, blo, bhi);
  const Eigen::Vector2d lo = alo.cwiseMax(blo), hi = ahi.cwiseMin(bhi);
  double area = 0.0;
  for (double v = std::floor(lo.y()); v <= hi.y(); v += kLatticePx) {
    for (double u = std::floor(lo.x()); u <= hi.x(); u += kLatticePx) {
      const Eigen::Vector2d p(u, v);
      if (a.Contains(p) && b.Contains(p)) area += kLatticePx * kLatticePx;
    }
  }
  return area;
}

double OutsideBinAreaPx(const Footprint& a) {
  Eigen::Vector2d lo, hi;
  Bounds(a, lo, hi);
  double area = 0.0;
  for (double v = std::floor(lo.y()); v <= hi.y(); v += kLatticePx) {
    for (double u = std::floor(lo.x()); u <= hi.x(); u += kLatticePx) {
      const bool inside = u >= BinLoPx() && u <= BinHiPx() && v >= BinLoPx() && v <= BinHiPx();
      if (!inside && a.Contains({u, v})) area += kLatticePx * kLatticePx;
    }
  }
  return area;
}

}  // namespace mqa::oracle
