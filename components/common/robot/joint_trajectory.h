#pragma once
// Core (DDS-free) trajectory types shared by the push planner, the UR driver and the sim:
// a joint trajectory in the layout of mqa::msg::JointTrajectory and a Cartesian tool path.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace mqa::robot {

struct JointTrajectoryPoint {
  Eigen::VectorXd positions;   // rad
  Eigen::VectorXd velocities;  // rad/s
  double time_from_start_s = 0.0;
};

struct JointTrajectory {
  std::string episode_id;
  uint32_t step = 0;
  uint64_t action_id = 0;
  std::vector<std::string> joint_names;
  std::vector<JointTrajectoryPoint> points;  // strictly increasing times, first at 0

  double duration_s() const { return points.empty() ? 0.0 : points.back().time_from_start_s; }
  // Positions at time t (linear interpolation, clamped to the ends). Empty for no points.
  Eigen::VectorXd SamplePositions(double t_s) const;
  // Empty when well formed, else what is wrong (sizes, non-finite values, times).
  std::string Validate() const;
};

// One waypoint of the tool tip (frame T of the arm) in the world; the tool points down.
struct ToolWaypoint {
  double t_s = 0.0;
  Eigen::Vector3d p_WT = Eigen::Vector3d::Zero();
};

}  // namespace mqa::robot
