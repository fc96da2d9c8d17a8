#pragma once
// PushPlanner: turns an MQA push (grid cell, direction, or stop) into robot motion.
//
//   PushCommand -> validation (grid 0..27, direction 0..7)
//     -> pixel (8 gx + 4, 8 gy + 4) -> world point from the depth image and the camera model
//     -> out-of-bin check (the surface point must lie over the bin's inner floor)
//     -> Cartesian tool path: home -> above the start (transit height) -> descend until the
//        tip is tip_clearance_m above the highest surface under the tool's footprint (never
//        lower than floor_clearance_m) -> push push_length_px at the bin-floor scale (56 px =
//        0.15 m) along the direction, clipped so the rod stays inside the bin walls -> lift ->
//        home (out of the camera's view)
//     -> tool-down IK along the path (warm-started from the home configuration), joint
//        limits and continuity checked; times stretched where a joint would exceed its
//        velocity limit.
//
// The tool descends beside/onto what is at the start cell and then moves horizontally: to
// move an object, start the push behind it (the oracle picks such cells).
//
// Directions: d in 0..7 points along (cos 45d, sin 45d) in image (u, v); 0 = +u = +x_W,
// 2 = +v = -y_W (CONTRIBUTING.md). Rejections carry the REJECT_* codes of
// idl/mqa/msg/ActionResult.idl and a reason naming the field.

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "components/common/camera/camera_model.h"
#include "components/common/camera/image.h"
#include "components/common/robot/joint_trajectory.h"
#include "components/common/robot/kinematics.h"
#include "components/common/setup/setup.h"

namespace mqa::robot {

// Same numbers as mqa::msg::REJECT_* (idl/mqa/msg/ActionResult.idl).
enum class RejectCode : uint8_t {
  kNone = 0,
  kOutOfGrid = 1,
  kOutOfBin = 2,
  kUnreachable = 3,
  kBusy = 4,
  kInvalid = 5,
  kExecutionFailed = 6,
};
const char* ToString(RejectCode code);

struct PushCommand {
  int grid_x = 0;     // 0..27, image column / 8
  int grid_y = 0;     // 0..27, image row / 8
  int direction = 0;  // 0..7
  bool stop = false;  // no motion
};

struct PushPlannerOptions {
  int grid_size = setup::kPushGridCells;
  int cell_px = 8;
  int num_directions = 8;
  double push_length_px = setup::kPushLengthPx;  // at the bin floor
  // Bin (W frame): inner floor |x|, |y| <= bin_half_size_m, floor at z = 0.
  double bin_half_size_m = setup::kBinInnerHalfM;
  double tool_radius_m = 0.01;
  double wall_margin_m = 0.003;      // between the rod and the wall
  double tip_clearance_m = 0.005;    // tip above the surface under the tool
  double floor_clearance_m = 0.005;  // tip never lower than this above the floor
  double transit_height_m = 0.22;    // tip height for moves above the bin (raised over tall stacks)
  double transit_over_surface_m = 0.05;
  // Home: the tool tip here, arm elbow-up, everything outside the camera's view.
  Eigen::Vector3d p_WT_home{0.0, -0.35, 0.45};
  // Elbow-up, tool-down configuration near the bin that seeds the home IK (UR5 DH angles).
  Eigen::VectorXd q_seed =
      (Eigen::VectorXd(6) << -M_PI / 2, -M_PI / 2, M_PI / 2, -M_PI / 2, -M_PI / 2, 0.0).finished();
  double transit_speed_m_s = 0.5;
  double approach_speed_m_s = 0.4;  // descend and lift
  double push_speed_m_s = 0.25;
  double transit_spacing_m = 0.02;  // waypoint spacing
  double contact_spacing_m = 0.01;
  double velocity_limit_fraction = 0.9;  // of each joint's URDF velocity limit
  IkOptions ik;
};

struct PushPlan {
  bool accepted = false;
  RejectCode code = RejectCode::kInvalid;
  std::string reason;  // empty when accepted
  bool stop = false;   // accepted stop: no motion, empty paths

  Eigen::Vector2i pixel{0, 0};                             // (u, v) of the cell centre
  Eigen::Vector3d p_W_surface = Eigen::Vector3d::Zero();   // depth point at the pixel
  Eigen::Vector3d p_WT_start = Eigen::Vector3d::Zero();    // tip at the push start
  Eigen::Vector3d p_WT_end = Eigen::Vector3d::Zero();      // tip at the push end
  Eigen::Vector2d direction_W = Eigen::Vector2d::UnitX();  // unit, in the floor plane
  double push_length_m = 0.0;                              // after clipping at the walls
  double transit_height_m = 0.0;
  double object_top_m = 0.0;  // highest surface seen over the bin floor (>= 0)

  // The whole motion, home to home; tool_path[k] is FK of joint_trajectory.points[k].
  std::vector<ToolWaypoint> tool_path;
  JointTrajectory joint_trajectory;
  // tool_path[contact_begin .. contact_end] is the part below transit height: from above
  // the start, down, the push, and up to above the end. Only this part can touch objects.
  int contact_begin = 0;
  int contact_end = -1;
  // Indices of the segment ends: home, above start, start, end, above end, home (the
  // targets of a movel program).
  std::vector<int> key_points;
};

class PushPlanner {
 public:
  // Throws std::invalid_argument when the home pose has no tool-down elbow-up IK solution or
  // the options are inconsistent.
  PushPlanner(Kinematics kinematics, sim::CameraModel camera, PushPlannerOptions options = {});

  // Never throws for bad commands or images: they come back rejected with a reason.
  // Not thread safe (reuses scratch buffers); use one planner per thread.
  PushPlan Plan(const PushCommand& command, const sim::DepthImage& depth) const;

  // Highest surface over the bin floor seen in the depth image (m, >= 0), ignoring
  // single-pixel spikes and the walls: the sim node trims a received trajectory's tool path
  // above this (ToolPathBelow). Throws std::invalid_argument for a wrong-sized image.
  double CalcObjectTop(const sim::DepthImage& depth) const;

  // The cell's pixel, and validation of the command alone (code kNone when valid).
  Eigen::Vector2i CellPixel(int grid_x, int grid_y) const;
  RejectCode Validate(const PushCommand& command, std::string* reason) const;
  // Image direction d -> unit floor direction in W.
  Eigen::Vector2d DirectionInWorld(int direction) const;

  const Kinematics& kinematics() const { return kinematics_; }
  const sim::CameraModel& camera() const { return camera_; }
  const PushPlannerOptions& options() const { return options_; }
  const Eigen::VectorXd& q_home() const { return q_home_; }
  // Push length at the bin floor (m), from push_length_px and the camera.
  double push_length_m() const { return push_length_m_; }

 private:
  Kinematics kinematics_;
  sim::CameraModel camera_;
  PushPlannerOptions options_;
  void ScanDepth(const sim::DepthImage& depth, const Eigen::Vector2d& start_xy,
                 double* footprint_top_m, double* bin_top_m) const;
  Eigen::VectorXd q_home_;
  double push_length_m_ = 0.0;
  // Per-plan scratch (heights and floor coordinates of every pixel): Plan is not thread safe.
  mutable std::vector<double> height_scratch_;
  mutable std::vector<Eigen::Vector2d> xy_scratch_;
};

// The MQA setup: ur5.urdf at X_WB = (0, -0.52, 0), the default top-down camera.
PushPlanner MakeDefaultPushPlanner(PushPlannerOptions options = {});
Eigen::Isometry3d DefaultX_WB();

}  // namespace mqa::robot
