#include "simulation/ground_truth/ground_truth_calculator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <tuple>

#include "components/common/demand.h"

namespace mqa::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kRimPoints = 16;

struct Interval {
  double lo = kInf, hi = -kInf;
  bool empty() const { return lo > hi; }
  void Merge(const Interval& o) {
    lo = std::min(lo, o.lo);
    hi = std::max(hi, o.hi);
  }
};

// Where the vertical line through (x, y) crosses a convex shape posed at X_WS
// (the line's parameter is z_W).
Interval CrossVertical(const Shape& shape, const Eigen::Isometry3d& X_WS, double x, double y) {
  const Eigen::Matrix3d R = X_WS.linear();
  const Eigen::Vector3d o = R.transpose() * (Eigen::Vector3d(x, y, 0.0) - X_WS.translation());
  const Eigen::Vector3d d = R.transpose().col(2);
  Interval out{-kInf, kInf};
  auto slab = [&](int axis, double half) {
    if (std::abs(d[axis]) < 1e-12) {
      if (std::abs(o[axis]) > half) out = Interval{};
      return;
    }
    double t1 = (-half - o[axis]) / d[axis], t2 = (half - o[axis]) / d[axis];
    if (t1 > t2) std::swap(t1, t2);
    out.lo = std::max(out.lo, t1);
    out.hi = std::min(out.hi, t2);
  };
  switch (shape.kind) {
    case ShapeKind::kBox:
      for (int axis = 0; axis < 3; ++axis) slab(axis, shape.size[axis]);
      break;
    case ShapeKind::kCylinder: {
      slab(2, shape.size.z());
      const double r = shape.size.x();
      const double a = d.x() * d.x() + d.y() * d.y();
      const double b = 2.0 * (o.x() * d.x() + o.y() * d.y());
      const double c = o.x() * o.x() + o.y() * o.y() - r * r;
      if (a < 1e-12) {
        if (c > 0.0) out = Interval{};
      } else {
        const double disc = b * b - 4.0 * a * c;
        if (disc < 0.0) {
          out = Interval{};
        } else {
          const double s = std::sqrt(disc);
          out.lo = std::max(out.lo, (-b - s) / (2.0 * a));
          out.hi = std::min(out.hi, (-b + s) / (2.0 * a));
        }
      }
      break;
    }
    case ShapeKind::kSphere: {
      const Eigen::Vector3d c = X_WS.translation();
      const double r = shape.size.x();
      const double rho2 = (x - c.x()) * (x - c.x()) + (y - c.y()) * (y - c.y());
      if (rho2 > r * r) return Interval{};
      const double h = std::sqrt(r * r - rho2);
      return Interval{c.z() - h, c.z() + h};
    }
  }
  return out;
}

// Points whose xy convex hull is the shape's footprint (exact for boxes,
// 16-gon rims for cylinders and spheres).
void FootprintPoints(const Shape& shape, const Eigen::Isometry3d& X_WS,
                     std::vector<Eigen::Vector2d>* points) {
  points->clear();
  switch (shape.kind) {
    case ShapeKind::kBox:
      for (int i = 0; i < 8; ++i) {
        const Eigen::Vector3d corner((i & 1 ? 1 : -1) * shape.size.x(),
                                     (i & 2 ? 1 : -1) * shape.size.y(),
                                     (i & 4 ? 1 : -1) * shape.size.z());
        points->push_back((X_WS * corner).head<2>());
      }
      break;
    case ShapeKind::kCylinder:
    case ShapeKind::kSphere:
      for (int i = 0; i < kRimPoints; ++i) {
        const double t = 2.0 * std::numbers::pi * i / kRimPoints;
        const double r = shape.size.x();
        if (shape.kind == ShapeKind::kSphere) {
          points->push_back(X_WS.translation().head<2>() +
                            Eigen::Vector2d(r * std::cos(t), r * std::sin(t)));
        } else {
          for (double z : {-shape.size.z(), shape.size.z()}) {
            points->push_back(
                (X_WS * Eigen::Vector3d(r * std::cos(t), r * std::sin(t), z)).head<2>());
          }
        }
      }
      break;
  }
}

double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Andrew's monotone chain; counter-clockwise, no repeated end point.
std::vector<Eigen::Vector2d> ConvexHull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (p.size() < 3) return p;
  std::vector<Eigen::Vector2d> hull(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && Cross(hull[k - 2], hull[k - 1], p[i - 1]) <= 0) --k;
    hull[k++] = p[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

double PointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                            const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

bool Inside(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& hull) {
  if (hull.size() < 3) return false;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    if (Cross(hull[i], hull[(i + 1) % hull.size()], p) < 0) return false;
  }
  return true;
}

bool SegmentsCross(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                   const Eigen::Vector2d& d) {
  const double d1 = Cross(a, b, c), d2 = Cross(a, b, d), d3 = Cross(c, d, a), d4 = Cross(c, d, b);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

// Distance between two convex polygons (0 when they overlap).
double HullDistance(const std::vector<Eigen::Vector2d>& p, const std::vector<Eigen::Vector2d>& q) {
  if (p.empty() || q.empty()) return kInf;
  if (Inside(p[0], q) || Inside(q[0], p)) return 0.0;
  double best = kInf;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& a = p[i];
    const auto& b = p[(i + 1) % p.size()];
    for (std::size_t j = 0; j < q.size(); ++j) {
      const auto& c = q[j];
      const auto& d = q[(j + 1) % q.size()];
      if (SegmentsCross(a, b, c, d)) return 0.0;
      best = std::min({best, PointSegmentDistance(a, c, d), PointSegmentDistance(c, a, b)});
    }
  }
  return best;
}

// One object's solid geometry in the world: footprint hulls and the z interval
// of each vertical grid line through it.
struct Columns {
  std::vector<std::vector<Eigen::Vector2d>> hulls;
  Eigen::AlignedBox2d box;
  int i0 = 0, j0 = 0, ni = 0, nj = 0;  // grid cells [i0, i0 + ni) x [j0, j0 + nj)
  std::vector<Interval> cells;         // ni * nj, row j major
  const Interval* at(int i, int j) const {
    if (i < i0 || j < j0 || i >= i0 + ni || j >= j0 + nj) return nullptr;
    return &cells[(j - j0) * ni + (i - i0)];
  }
};

Columns CalcColumns(const ObjectGeometry& object, const Eigen::Isometry3d& X_WO, double cell) {
  Columns c;
  std::vector<Eigen::Vector2d> points;
  std::vector<const Shape*> solids;
  std::vector<Eigen::Isometry3d> X_WS;
  for (const Shape& shape : object.shapes) {
    if (shape.visual_only) continue;
    solids.push_back(&shape);
    X_WS.push_back(X_WO * shape.X_OS);
    FootprintPoints(shape, X_WS.back(), &points);
    for (const auto& p : points) c.box.extend(p);
    c.hulls.push_back(ConvexHull(points));
  }
  if (solids.empty()) return c;
  c.i0 = static_cast<int>(std::floor(c.box.min().x() / cell));
  c.j0 = static_cast<int>(std::floor(c.box.min().y() / cell));
  c.ni = static_cast<int>(std::floor(c.box.max().x() / cell)) - c.i0 + 1;
  c.nj = static_cast<int>(std::floor(c.box.max().y() / cell)) - c.j0 + 1;
  c.cells.assign(std::size_t(c.ni) * c.nj, Interval{});
  for (int j = 0; j < c.nj; ++j) {
    const double y = (c.j0 + j + 0.5) * cell;
    for (int i = 0; i < c.ni; ++i) {
      const double x = (c.i0 + i + 0.5) * cell;
      Interval& column = c.cells[j * c.ni + i];
      for (std::size_t s = 0; s < solids.size(); ++s) {
        const Interval hit = CrossVertical(*solids[s], X_WS[s], x, y);
        if (!hit.empty()) column.Merge(hit);
      }
    }
  }
  return c;
}

void CheckSizes(const std::vector<ObjectGeometry>& objects,
                const std::vector<Eigen::Isometry3d>& X_WO) {
  if (X_WO.size() != objects.size()) {
    throw std::invalid_argument("ground truth: X_WO has " + std::to_string(X_WO.size()) +
                                " poses for " + std::to_string(objects.size()) + " objects");
  }
  for (std::size_t k = 0; k < X_WO.size(); ++k) {
    if (!X_WO[k].matrix().allFinite()) {
      throw std::invalid_argument("ground truth: X_WO of object " + std::to_string(objects[k].id) +
                                  " is not finite");
    }
  }
}

}  // namespace

GroundTruthCalculator::GroundTruthCalculator(const GroundTruthOptions& options)
    : options_(options) {
  if (!(options.column_cell_m > 0.0)) {
    throw std::invalid_argument("ground truth: column_cell_m must be positive");
  }
}

std::vector<RelationTruth> GroundTruthCalculator::CalcRelations(
    const std::vector<ObjectGeometry>& objects, const std::vector<Eigen::Isometry3d>& X_WO) const {
  CheckSizes(objects, X_WO);
  const double cell = options_.column_cell_m;
  const double tol = options_.contact_tolerance_m;
  std::vector<Columns> columns;
  columns.reserve(objects.size());
  for (std::size_t k = 0; k < objects.size(); ++k) {
    columns.push_back(CalcColumns(objects[k], X_WO[k], cell));
  }
  std::vector<RelationTruth> relations;
  for (std::size_t a = 0; a < objects.size(); ++a) {
    for (std::size_t b = a + 1; b < objects.size(); ++b) {
      const Columns& A = columns[a];
      const Columns& B = columns[b];
      if (A.cells.empty() || B.cells.empty()) continue;
      const int ia = std::max(A.i0, B.i0), ib = std::min(A.i0 + A.ni, B.i0 + B.ni);
      const int ja = std::max(A.j0, B.j0), jb = std::min(A.j0 + A.nj, B.j0 + B.nj);
      int a_over_b = 0, b_over_a = 0;
      for (int j = ja; j < jb; ++j) {
        for (int i = ia; i < ib; ++i) {
          const Interval* ca = A.at(i, j);
          const Interval* cb = B.at(i, j);
          if (ca->empty() || cb->empty()) continue;
          if (ca->lo >= cb->hi - tol) {
            ++a_over_b;
          } else if (cb->lo >= ca->hi - tol) {
            ++b_over_a;
          }
        }
      }
      const int ida = objects[a].id, idb = objects[b].id;
      const double area = cell * cell;
      const int more = std::max(a_over_b, b_over_a);
      if (more > 0 && more * area >= options_.min_above_area_m2) {
        const bool a_top = a_over_b >= b_over_a;
        const int top = a_top ? ida : idb, bottom = a_top ? idb : ida;
        relations.push_back({top, bottom, Relation::kAbove});
        relations.push_back({bottom, top, Relation::kBelow});
        continue;
      }
      // Nearby: footprint gap within the threshold.
      const double box_gap =
          std::max({A.box.min().x() - B.box.max().x(), B.box.min().x() - A.box.max().x(),
                    A.box.min().y() - B.box.max().y(), B.box.min().y() - A.box.max().y(), 0.0});
      if (box_gap > options_.nearby_distance_m) continue;
      double gap = kInf;
      for (const auto& p : A.hulls) {
        for (const auto& q : B.hulls) gap = std::min(gap, HullDistance(p, q));
      }
      if (gap <= options_.nearby_distance_m) {
        relations.push_back({ida, idb, Relation::kNearby});
        relations.push_back({idb, ida, Relation::kNearby});
      }
    }
  }
  std::sort(relations.begin(), relations.end(), [](const auto& x, const auto& y) {
    return std::tie(x.src, x.dst, x.relation) < std::tie(y.src, y.dst, y.relation);
  });
  return relations;
}

FrameTruth GroundTruthCalculator::Calc(const std::vector<ObjectGeometry>& objects,
                                       const std::vector<Eigen::Isometry3d>& X_WO,
                                       const InstanceImage& ids,
                                       const Silhouettes& silhouettes) const {
  CheckSizes(objects, X_WO);
  MQA_DEMAND(silhouettes.count == static_cast<int>(objects.size()));
  MQA_DEMAND(silhouettes.width == ids.width && silhouettes.height == ids.height);
  FrameTruth truth;
  const int w = ids.width, h = ids.height;
  // Index of each id (ids are < 65536).
  std::vector<int> index_of(65536, -1);
  for (std::size_t k = 0; k < objects.size(); ++k) index_of[objects[k].id] = static_cast<int>(k);

  truth.objects.resize(objects.size());
  std::vector<int> umin(objects.size(), w), vmin(objects.size(), h), umax(objects.size(), -1),
      vmax(objects.size(), -1);
  for (std::size_t k = 0; k < objects.size(); ++k) {
    ObjectTruth& o = truth.objects[k];
    o.id = objects[k].id;
    o.category = objects[k].category;
    o.X_WO = X_WO[k];
  }
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const int k = index_of[ids.at(u, v)];
      if (ids.at(u, v) == 0 || k < 0) continue;
      ++truth.objects[k].visible_pixels;
      umin[k] = std::min(umin[k], u);
      umax[k] = std::max(umax[k], u);
      vmin[k] = std::min(vmin[k], v);
      vmax[k] = std::max(vmax[k], v);
    }
  }
  std::vector<int> covered(objects.size());
  for (std::size_t k = 0; k < objects.size(); ++k) {
    ObjectTruth& o = truth.objects[k];
    const uint8_t* mask = silhouettes.mask(static_cast<int>(k));
    std::fill(covered.begin(), covered.end(), 0);
    for (int i = 0; i < w * h; ++i) {
      if (!mask[i]) continue;
      ++o.alone_pixels;
      const uint16_t seen = ids.data[i];
      if (seen != 0 && seen != o.id && index_of[seen] >= 0) ++covered[index_of[seen]];
    }
    o.visible_fraction =
        o.alone_pixels > 0 ? std::min(1.0, double(o.visible_pixels) / o.alone_pixels) : 0.0;
    if (o.visible_pixels > 0) {
      o.bbox_x = umin[k];
      o.bbox_y = vmin[k];
      o.bbox_w = umax[k] - umin[k] + 1;
      o.bbox_h = vmax[k] - vmin[k] + 1;
    }
    std::vector<std::pair<int, int>> occluders;
    for (std::size_t j = 0; j < objects.size(); ++j) {
      if (covered[j] >= std::max(1, options_.min_occluder_pixels)) {
        occluders.push_back({objects[j].id, covered[j]});
      }
    }
    std::sort(occluders.begin(), occluders.end());
    for (const auto& [id, pixels] : occluders) {
      o.occluders.push_back(id);
      o.occluder_pixels.push_back(pixels);
    }
  }
  std::sort(truth.objects.begin(), truth.objects.end(),
            [](const ObjectTruth& a, const ObjectTruth& b) { return a.id < b.id; });
  truth.relations = CalcRelations(objects, X_WO);
  return truth;
}

FrameTruth GroundTruthCalculator::RenderAndCalc(Renderer* renderer,
                                                const std::vector<ObjectGeometry>& objects,
                                                const std::vector<Eigen::Isometry3d>& X_WO,
                                                RenderedFrame* frame,
                                                Silhouettes* silhouettes) const {
  MQA_DEMAND(renderer != nullptr && frame != nullptr && silhouettes != nullptr);
  MQA_DEMAND(renderer->num_objects() == static_cast<int>(objects.size()));
  renderer->Render(X_WO, frame);
  renderer->RenderSilhouettes(X_WO, silhouettes);
  return Calc(objects, X_WO, frame->ids, *silhouettes);
}

}  // namespace mqa::sim
