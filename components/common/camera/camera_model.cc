#include "components/common/camera/camera_model.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace mqa::sim {

CameraModel::CameraModel(const CameraIntrinsics& intrinsics, const Eigen::Isometry3d& X_WC)
    : intrinsics_(intrinsics), X_WC_(X_WC), X_CW_(X_WC.inverse()) {
  auto require = [](bool ok, const char* field) {
    if (!ok) throw std::invalid_argument(std::string("camera: ") + field + " is invalid");
  };
  require(intrinsics.width > 0, "width must be positive");
  require(intrinsics.height > 0, "height must be positive");
  require(std::isfinite(intrinsics.fx) && intrinsics.fx > 0, "fx must be positive and finite");
  require(std::isfinite(intrinsics.fy) && intrinsics.fy > 0, "fy must be positive and finite");
  require(std::isfinite(intrinsics.cx) && std::isfinite(intrinsics.cy), "cx/cy must be finite");
  const Eigen::Matrix3d R = X_WC.linear();
  require(X_WC.matrix().allFinite(), "X_WC must be finite");
  require((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6 && R.determinant() > 0,
          "X_WC rotation must be orthonormal");
}

Eigen::Isometry3d CameraModel::TopDownPose(double height_m) {
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  // Columns are C's axes in W: x_C = x_W, y_C = -y_W, z_C = -z_W.
  X_WC.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  X_WC.translation() = Eigen::Vector3d(0, 0, height_m);
  return X_WC;
}

CameraModel CameraModel::DefaultTopDown() { return CameraModel(CameraIntrinsics{}, TopDownPose()); }

PixelDepth CameraModel::Project(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3d p_C = X_CW_ * p_W;
  PixelDepth out;
  out.depth_m = p_C.z();
  if (p_C.z() != 0.0) {
    out.u = intrinsics_.fx * p_C.x() / p_C.z() + intrinsics_.cx;
    out.v = intrinsics_.fy * p_C.y() / p_C.z() + intrinsics_.cy;
  }
  return out;
}

Eigen::Vector3d CameraModel::Unproject(double u, double v, double depth_m) const {
  const Eigen::Vector3d p_C((u - intrinsics_.cx) / intrinsics_.fx * depth_m,
                            (v - intrinsics_.cy) / intrinsics_.fy * depth_m, depth_m);
  return X_WC_ * p_C;
}

std::optional<Eigen::Vector3d> CameraModel::PixelToWorld(const DepthImage& depth, int u,
                                                         int v) const {
  if (!depth.Contains(u, v)) return std::nullopt;
  const float z = depth.at(u, v);
  if (!std::isfinite(z) || z <= 0.0f) return std::nullopt;
  return Unproject(u, v, z);
}

std::optional<Eigen::Vector2i> CameraModel::WorldToPixel(const Eigen::Vector3d& p_W) const {
  const PixelDepth p = Project(p_W);
  if (!(p.depth_m > 0.0)) return std::nullopt;
  const int u = static_cast<int>(std::lround(p.u));
  const int v = static_cast<int>(std::lround(p.v));
  if (u < 0 || v < 0 || u >= intrinsics_.width || v >= intrinsics_.height) return std::nullopt;
  return Eigen::Vector2i(u, v);
}

CameraInfoArrays CameraModel::CameraInfo() const {
  CameraInfoArrays info;
  info.width = intrinsics_.width;
  info.height = intrinsics_.height;
  const double fx = intrinsics_.fx, fy = intrinsics_.fy, cx = intrinsics_.cx, cy = intrinsics_.cy;
  info.K = {fx, 0, cx, 0, fy, cy, 0, 0, 1};
  info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.P = {fx, 0, cx, 0, 0, fy, cy, 0, 0, 0, 1, 0};
  return info;
}

}  // namespace mqa::sim
