#pragma once
// Coarse sphere-cluster contact proxies and mass properties for ObjectGeometry.
//
// Physics collides objects only through their proxy spheres (see
// simulation/physics/sphere_contact.h), so the proxy decides cost and stability:
//  - a box becomes a single layer of equal spheres on its mid-plane (radius = half its
//    thinnest extent), spaced at most one diameter so nothing falls between them;
//  - a long cylinder becomes a line of spheres on its axis, a flat one a disc of spheres;
//  - a sphere is itself.
// Thin shapes get spheres of at least min_radius_m, and the radius grows so that no shape
// needs more than max_spheres_per_shape (a thin phone's proxy is then a little thicker
// than the phone: it rests (radius - half thickness) above what it lies on).

#include <vector>

#include "components/common/catalogue/object_geometry.h"

namespace mqa::sim {

struct ProxyOptions {
  double min_radius_m = 0.005;
  int max_spheres_per_shape = 40;
  int max_spheres_per_line = 8;  // along a long cylinder
};

// Mass and inertia floors: very light objects under heavy ones make the contact
// system stiff; floored values keep every body's contact frequency bounded.
struct MassFloor {
  double min_mass_kg = 0.06;
  double min_radius_of_gyration_m = 0.008;
};

// Proxy spheres (in O) for the non-visual shapes.
std::vector<ProxySphere> BuildContactProxy(const std::vector<Shape>& shapes,
                                           const ProxyOptions& options = {});

// Validates the shapes (finite poses, positive sizes; throws std::invalid_argument
// naming the object and field), then fills what is missing: proxy (when empty),
// half_extents_m (bounding box of all shapes about O), floored mass, inertia (solid box
// of the collision bounding box when zero) floored to m * r_g^2.
void CompleteGeometry(ObjectGeometry& object, const ProxyOptions& proxy_options = {},
                      const MassFloor& floor = {});

// Axis-aligned bounding box of a shape in O (half extents and centre).
void ShapeBoundsInO(const Shape& shape, Eigen::Vector3d* center_O, Eigen::Vector3d* half_O);

}  // namespace mqa::sim
