#pragma once
// Geometry of one object instance, shared by physics (contact proxies), the
// renderer (visual shapes) and scene export. Pure data, no Simbody, no GL.
//
// Frames and units: W is the world (origin at the centre of the bin floor, +z
// up, metres); O is an object's body frame at its centre of mass; S a shape's
// frame. X_AB is the pose of frame B measured in frame A.

#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

namespace mqa::sim {

// Linear RGB in [0, 1].
using Rgb = std::array<float, 3>;

enum class ShapeKind { kBox, kCylinder, kSphere };

// One visual/collision primitive of an object.
struct Shape {
  ShapeKind kind = ShapeKind::kBox;
  // kBox: half extents along S's x, y, z (m). kCylinder: x = radius (m), z = half
  // length (m) along S's z axis. kSphere: x = radius (m).
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Isometry3d X_OS = Eigen::Isometry3d::Identity();
  Rgb color{0.5f, 0.5f, 0.5f};
  // Visual only (printed details such as key rows or a clock face): drawn by
  // the renderer, ignored by physics.
  bool visual_only = false;
};

// A sphere of the contact proxy, in O.
struct ProxySphere {
  Eigen::Vector3d p_OS = Eigen::Vector3d::Zero();  // centre (m)
  double radius_m = 0.0;
};

// An object instance in a scene: what it is and how it is built.
struct ObjectGeometry {
  int id = 0;            // unique in the scene, >= 1 (0 is background in id images)
  std::string category;  // catalogue name, e.g. "pen"
  std::vector<Shape> shapes;
  std::vector<ProxySphere> proxy;  // contact proxy (coarse sphere cluster)
  double mass_kg = 0.0;
  Eigen::Vector3d inertia_diag_kgm2 = Eigen::Vector3d::Zero();  // about O's axes
  Eigen::Vector3d half_extents_m = Eigen::Vector3d::Zero();     // of the bounding box in O
};

}  // namespace mqa::sim
