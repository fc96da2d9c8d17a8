#pragma once
// Image-plane footprints of objects for push planning: convex polygons in
// pixels (u right, v down) of the top-down camera (CONTRIBUTING.md, World
// conventions), plus the push-grid geometry.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "components/common/catalogue/object_geometry.h"
#include "components/common/setup/setup.h"

namespace mqa::oracle {

// The bench geometry (components/common/setup/setup.h) under the oracle's names.
inline constexpr int kGridCells = setup::kPushGridCells;  // per side
inline constexpr int kCellPx = setup::kPushCellPx;  // cell (gx, gy) is pixel (8 gx + 4, 8 gy + 4)
inline constexpr double kPushPx = setup::kPushLengthPx;  // push length at the bin floor
inline constexpr int kImagePx = setup::kImagePx;
inline constexpr double kFocalPx = setup::kFocalPx;
inline constexpr double kCentrePx = setup::kCentrePx;
inline constexpr double kCameraHeightM = setup::kCameraHeightM;
inline constexpr double kBinHalfM = setup::kBinInnerHalfM;

// Unit vector of direction d (0..7) in image (u, v).
Eigen::Vector2d DirectionPx(int direction);
// Pixel (u, v) of a world point under the top-down pinhole camera.
Eigen::Vector2d ProjectPx(const Eigen::Vector3d& p_W);
// Bin floor interior in pixels: [lo, hi] along u and v.
double BinLoPx();
double BinHiPx();

struct Footprint {
  int id = 0;
  std::vector<Eigen::Vector2d> polygon;  // convex, counter-clockwise or clockwise
  Eigen::Vector2d Centroid() const;
  // max over vertices of (p - centroid) . u
  double Support(const Eigen::Vector2d& u) const;
  bool Contains(const Eigen::Vector2d& p) const;
  Footprint Translated(const Eigen::Vector2d& t) const;
};

// Convex hull of the 8 projected corners of the object's bounding box.
Footprint FootprintOf(const sim::ObjectGeometry& geometry, const Eigen::Isometry3d& X_WO);
// Convex hull of points (Andrew's monotone chain).
std::vector<Eigen::Vector2d> ConvexHull(std::vector<Eigen::Vector2d> points);
// Area of a ∩ b, estimated on a 2 px lattice (px^2).
double OverlapAreaPx(const Footprint& a, const Footprint& b);
// Area of a outside the bin floor interior (2 px lattice, px^2).
double OutsideBinAreaPx(const Footprint& a);

}  // namespace mqa::oracle
