#pragma once
// Hand-built scenes for tests: a pose from a position and a yaw, and a single-box
// object. Shared by the physics, world, render, ground-truth and robot tests.

#include <Eigen/Geometry>
#include <string>

#include "components/common/catalogue/object_geometry.h"

namespace mqa::sim::testing {

// X_WO at (x, y, z) m, turned yaw_rad about +z_W.
inline Eigen::Isometry3d PoseAt(double x, double y, double z, double yaw_rad = 0.0) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  X.rotate(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
  return X;
}

// One box centred on O with half extents half_m (m). A mass of 0 kg is left for
// CompleteGeometry (or World::ResetWith) to fill.
inline ObjectGeometry BoxObject(int id, const Eigen::Vector3d& half_m, double mass_kg = 0.0,
                                const std::string& category = "box", Rgb color = Shape{}.color) {
  ObjectGeometry object;
  object.id = id;
  object.category = category;
  Shape shape;
  shape.kind = ShapeKind::kBox;
  shape.size = half_m;
  shape.color = color;
  object.shapes.push_back(shape);
  object.half_extents_m = half_m;
  object.mass_kg = mass_kg;
  return object;
}

}  // namespace mqa::sim::testing
