#pragma once
// The bench every layer shares: the bin, the top-down camera over it, and the push grid on
// its image. One definition; the camera model (components/common/camera), the push planner
// (components/common/robot), the scene generator, the physics, the renderer and the oracle
// take their defaults from here, and idl/mqa/msg/PushAction.idl documents the same grid.
//
//   bin     inner floor |x_W|, |y_W| <= kBinInnerHalfM, floor at z_W = 0, walls kBinWallHeightM
//   camera  kImagePx x kImagePx, pinhole at (0, 0, kCameraHeightM) looking down -z_W,
//           fx = fy = kFocalPx, principal point (kCentrePx, kCentrePx)
//   grid    kPushGridCells x kPushGridCells cells of kPushCellPx; cell (gx, gy) is centred on
//           pixel (kPushCellPx gx + kPushCellPx / 2, kPushCellPx gy + kPushCellPx / 2);
//           kPushDirections directions in 45 degree steps, 0 = +u of the image
//   push    kPushLengthPx at the bin-floor scale

namespace mqa::setup {

inline constexpr double kBinInnerHalfM = 0.25;   // m
inline constexpr double kBinWallHeightM = 0.12;  // m

inline constexpr int kImagePx = 224;
inline constexpr double kCameraHeightM = 1.0;  // above the bin floor
inline constexpr double kFocalPx = 373.33;
inline constexpr double kCentrePx = (kImagePx - 1) / 2.0;  // 111.5

inline constexpr int kPushGridCells = 28;
inline constexpr int kPushCellPx = kImagePx / kPushGridCells;  // 8
inline constexpr int kPushDirections = 8;
inline constexpr double kPushLengthPx = 56.0;

static_assert(kPushGridCells * kPushCellPx == kImagePx, "the push grid tiles the image");
// The bin floor fills the image: its half width projects to about half the image.
static_assert(kBinInnerHalfM / kCameraHeightM * kFocalPx > 0.4 * kImagePx &&
                  kBinInnerHalfM / kCameraHeightM * kFocalPx < 0.5 * kImagePx,
              "the bin floor is in view");

}  // namespace mqa::setup
