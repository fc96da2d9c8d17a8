#include "components/common/catalogue/contact_proxy.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace mqa::sim {
namespace {

// Evenly spaced positions covering [-extent, extent] with at most `spacing` between them.
int CountAlong(double extent, double spacing) {
  if (extent <= 1e-12) return 1;
  return 1 + static_cast<int>(std::ceil(2.0 * extent / spacing - 1e-9));
}

double Along(int k, int n, double extent) {
  return n == 1 ? 0.0 : -extent + 2.0 * extent * k / (n - 1);
}

void AddSphere(const Shape& shape, const Eigen::Vector3d& p_S, double r,
               std::vector<ProxySphere>* out) {
  out->push_back(ProxySphere{shape.X_OS * p_S, r});
}

void BoxProxy(const Shape& shape, const ProxyOptions& opt, std::vector<ProxySphere>* out) {
  const Eigen::Vector3d& h = shape.size;
  int t = 0;
  for (int i = 1; i < 3; ++i) {
    if (h[i] < h[t]) t = i;
  }
  const int a = (t + 1) % 3, b = (t + 2) % 3;
  double r = std::max(h[t], opt.min_radius_m);
  r = std::min(r, std::min(h[a], h[b]));
  int na = 0, nb = 0;
  for (;;) {
    na = CountAlong(std::max(0.0, h[a] - r), 2.0 * r);
    nb = CountAlong(std::max(0.0, h[b] - r), 2.0 * r);
    if (na * nb <= opt.max_spheres_per_shape || r >= std::min(h[a], h[b])) break;
    r = std::min(r * 1.08, std::min(h[a], h[b]));
  }
  for (int i = 0; i < na; ++i) {
    for (int j = 0; j < nb; ++j) {
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      p[a] = Along(i, na, std::max(0.0, h[a] - r));
      p[b] = Along(j, nb, std::max(0.0, h[b] - r));
      AddSphere(shape, p, r, out);
    }
  }
}

void CylinderProxy(const Shape& shape, const ProxyOptions& opt, std::vector<ProxySphere>* out) {
  const double radius = shape.size.x(), half_length = shape.size.z();
  if (half_length >= radius) {
    // A line of spheres on the axis.
    double r = std::max({radius, opt.min_radius_m, half_length / opt.max_spheres_per_line});
    r = std::min(r, half_length);
    const double extent = half_length - r;
    const int n = CountAlong(extent, 2.0 * r);
    for (int k = 0; k < n; ++k)
      AddSphere(shape, Eigen::Vector3d(0, 0, Along(k, n, extent)), r, out);
    return;
  }
  // A flat disc: a centre sphere and rings.
  double r = std::max(half_length, opt.min_radius_m);
  r = std::min(r, radius);
  for (;;) {
    const double outer = radius - r;
    const int rings = outer <= 1e-12 ? 0 : static_cast<int>(std::ceil(outer / (2.0 * r) - 1e-9));
    int count = 1;
    for (int m = 1; m <= rings; ++m) {
      count += static_cast<int>(std::ceil(2.0 * std::numbers::pi * outer * m / rings / (2.0 * r)));
    }
    if (count <= opt.max_spheres_per_shape || r >= radius) {
      AddSphere(shape, Eigen::Vector3d::Zero(), r, out);
      for (int m = 1; m <= rings; ++m) {
        const double rho = outer * m / rings;
        const int n = static_cast<int>(std::ceil(2.0 * std::numbers::pi * rho / (2.0 * r)));
        for (int k = 0; k < n; ++k) {
          const double phi = 2.0 * std::numbers::pi * k / n;
          AddSphere(shape, Eigen::Vector3d(rho * std::cos(phi), rho * std::sin(phi), 0), r, out);
        }
      }
      return;
    }
    r = std::min(r * 1.08, radius);
  }
}

std::string ObjectName(const ObjectGeometry& o) {
  return "object " + std::to_string(o.id) + " '" + o.category + "'";
}

}  // namespace

void ShapeBoundsInO(const Shape& shape, Eigen::Vector3d* center_O, Eigen::Vector3d* half_O) {
  const Eigen::Matrix3d R = shape.X_OS.linear();
  *center_O = shape.X_OS.translation();
  switch (shape.kind) {
    case ShapeKind::kBox:
      *half_O = R.cwiseAbs() * shape.size;
      break;
    case ShapeKind::kCylinder: {
      const Eigen::Vector3d z = R.col(2);
      for (int i = 0; i < 3; ++i) {
        (*half_O)[i] = shape.size.z() * std::abs(z[i]) +
                       shape.size.x() * std::sqrt(std::max(0.0, 1.0 - z[i] * z[i]));
      }
      break;
    }
    case ShapeKind::kSphere:
      *half_O = Eigen::Vector3d::Constant(shape.size.x());
      break;
  }
}

std::vector<ProxySphere> BuildContactProxy(const std::vector<Shape>& shapes,
                                           const ProxyOptions& options) {
  std::vector<ProxySphere> out;
  for (const Shape& shape : shapes) {
    if (shape.visual_only) continue;
    switch (shape.kind) {
      case ShapeKind::kBox:
        BoxProxy(shape, options, &out);
        break;
      case ShapeKind::kCylinder:
        CylinderProxy(shape, options, &out);
        break;
      case ShapeKind::kSphere:
        AddSphere(shape, Eigen::Vector3d::Zero(), shape.size.x(), &out);
        break;
    }
  }
  return out;
}

void CompleteGeometry(ObjectGeometry& object, const ProxyOptions& proxy_options,
                      const MassFloor& floor) {
  if (object.shapes.empty()) {
    throw std::invalid_argument(ObjectName(object) + ": shapes: empty");
  }
  bool has_collision = false;
  for (size_t k = 0; k < object.shapes.size(); ++k) {
    const Shape& s = object.shapes[k];
    const std::string where = ObjectName(object) + ": shape " + std::to_string(k) + ": ";
    if (!s.X_OS.matrix().allFinite()) throw std::invalid_argument(where + "pose: not finite");
    const double det = s.X_OS.linear().determinant();
    if (std::abs(det - 1.0) > 1e-6) throw std::invalid_argument(where + "pose: not a rotation");
    const bool ok =
        s.size.allFinite() && (s.kind == ShapeKind::kBox        ? s.size.minCoeff() > 0
                               : s.kind == ShapeKind::kCylinder ? s.size.x() > 0 && s.size.z() > 0
                                                                : s.size.x() > 0);
    if (!ok) throw std::invalid_argument(where + "size: must be positive and finite");
    has_collision = has_collision || !s.visual_only;
  }
  if (!has_collision) {
    throw std::invalid_argument(ObjectName(object) + ": shapes: no collision shape");
  }
  if (!std::isfinite(object.mass_kg) || object.mass_kg < 0) {
    throw std::invalid_argument(ObjectName(object) + ": mass_kg: negative or not finite");
  }
  if (!object.inertia_diag_kgm2.allFinite() || object.inertia_diag_kgm2.minCoeff() < 0) {
    throw std::invalid_argument(ObjectName(object) + ": inertia: negative or not finite");
  }
  for (const ProxySphere& p : object.proxy) {
    if (!p.p_OS.allFinite() || !(p.radius_m > 0) || !std::isfinite(p.radius_m)) {
      throw std::invalid_argument(ObjectName(object) + ": proxy: bad sphere");
    }
  }
  if (object.proxy.empty()) object.proxy = BuildContactProxy(object.shapes, proxy_options);

  Eigen::Vector3d all_half = Eigen::Vector3d::Zero();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = Eigen::Vector3d::Constant(-1e9);
  for (const Shape& s : object.shapes) {
    Eigen::Vector3d c, h;
    ShapeBoundsInO(s, &c, &h);
    all_half = all_half.cwiseMax((c - h).cwiseAbs()).cwiseMax((c + h).cwiseAbs());
    if (!s.visual_only) {
      lo = lo.cwiseMin(c - h);
      hi = hi.cwiseMax(c + h);
    }
  }
  object.half_extents_m = all_half;
  object.mass_kg = std::max(object.mass_kg, floor.min_mass_kg);
  const double m = object.mass_kg;
  if (object.inertia_diag_kgm2.isZero()) {
    const Eigen::Vector3d e = 0.5 * (hi - lo);
    object.inertia_diag_kgm2 = Eigen::Vector3d(m / 3 * (e.y() * e.y() + e.z() * e.z()),
                                               m / 3 * (e.x() * e.x() + e.z() * e.z()),
                                               m / 3 * (e.x() * e.x() + e.y() * e.y()));
  }
  const double min_i = m * floor.min_radius_of_gyration_m * floor.min_radius_of_gyration_m;
  object.inertia_diag_kgm2 = object.inertia_diag_kgm2.cwiseMax(Eigen::Vector3d::Constant(min_i));
}

}  // namespace mqa::sim
