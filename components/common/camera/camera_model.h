#pragma once
// Pinhole camera model of the simulated top-down RGB-D camera.
//
// Frames: C is the optical frame (REP 103 "_optical": +z along the optical
// axis, +x right in the image (+u), +y down in the image (+v)). X_WC is the pose
// of C in the world W. Pixel centres are at integer (u, v) (OpenCV/ROS); the
// image spans u, v in [-0.5, width - 0.5].
//
// The mqa camera (CONTRIBUTING.md) is DefaultTopDown(): p_WC = (0, 0, 1.0) m,
// looking along -z_W, +u = +x_W, +v = -y_W, 224 x 224, fx = fy = 373.33 px,
// cx = cy = 111.5 px. Used by the renderer, ground truth and the robot driver.

#include <Eigen/Geometry>
#include <array>
#include <optional>

#include "components/common/camera/image.h"
#include "components/common/setup/setup.h"

namespace mqa::sim {

struct CameraIntrinsics {
  int width = setup::kImagePx;                          // px
  int height = setup::kImagePx;                         // px
  double fx = setup::kFocalPx, fy = setup::kFocalPx;    // px
  double cx = setup::kCentrePx, cy = setup::kCentrePx;  // px
};

// A world point seen in the image: pixel coordinates and depth along the axis.
struct PixelDepth {
  double u = 0.0;        // px, column
  double v = 0.0;        // px, row
  double depth_m = 0.0;  // z in C (m); > 0 in front of the camera
};

// sensor_msgs/CameraInfo arrays (row-major), plumb_bob with zero distortion.
struct CameraInfoArrays {
  int width = 0, height = 0;
  std::array<double, 5> D{};  // k1 k2 t1 t2 k3
  std::array<double, 9> K{};
  std::array<double, 9> R{};   // identity (monocular)
  std::array<double, 12> P{};  // [K | 0]
};

class CameraModel {
 public:
  // Throws std::invalid_argument naming the field if width/height/fx/fy are not
  // positive or X_WC's rotation is not orthonormal.
  CameraModel(const CameraIntrinsics& intrinsics, const Eigen::Isometry3d& X_WC);

  // The mqa camera described above.
  static CameraModel DefaultTopDown();
  // Its pose: p_WC = (0, 0, height_m), +x_C = +x_W, +y_C = -y_W, +z_C = -z_W.
  static Eigen::Isometry3d TopDownPose(double height_m = setup::kCameraHeightM);

  const CameraIntrinsics& intrinsics() const { return intrinsics_; }
  const Eigen::Isometry3d& X_WC() const { return X_WC_; }
  int width() const { return intrinsics_.width; }
  int height() const { return intrinsics_.height; }

  // World point -> pixel and depth. depth_m <= 0 means behind the camera (u, v
  // are then meaningless); the result may lie outside the image.
  PixelDepth Project(const Eigen::Vector3d& p_W) const;
  // Pixel (u, v) at depth depth_m along the optical axis -> world point.
  Eigen::Vector3d Unproject(double u, double v, double depth_m) const;
  // World point seen at integer pixel (u, v) of a depth image (metres, REP 118);
  // nullopt when (u, v) is outside the image or the depth is not finite/positive.
  std::optional<Eigen::Vector3d> PixelToWorld(const DepthImage& depth, int u, int v) const;
  // Nearest integer pixel of a world point; nullopt when outside the image or
  // behind the camera.
  std::optional<Eigen::Vector2i> WorldToPixel(const Eigen::Vector3d& p_W) const;

  CameraInfoArrays CameraInfo() const;

 private:
  CameraIntrinsics intrinsics_;
  Eigen::Isometry3d X_WC_;
  Eigen::Isometry3d X_CW_;
};

}  // namespace mqa::sim
