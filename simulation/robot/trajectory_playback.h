#pragma once
// Playback of a joint trajectory on the Simbody arm (prescribed motion), for the sim node:
// a JointTrajectory received from the UR driver becomes joint states and the tool path that
// World::ExecuteToolPath drives through the objects. The sim plans nothing.
//
//   SimbodyArm arm(model, X_WB);
//   std::string err = CheckTrajectoryFor(model, traj);        // names, sizes, limits, times
//   std::vector<PlaybackSample> s = PlayTrajectory(traj, &arm, 0.02);
//   std::vector<ToolWaypoint> path = ToolPathBelow(s, object_top_m + 0.01);

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "components/common/robot/arm_model.h"
#include "components/common/robot/joint_trajectory.h"
#include "simulation/robot/simbody_arm.h"

namespace mqa::robot {

struct PlaybackSample {
  double t_s = 0.0;
  Eigen::VectorXd q;     // rad
  Eigen::VectorXd qdot;  // rad/s (finite difference of the interpolated trajectory)
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
};

// Empty when the trajectory fits the model: joint names equal the model's (same order),
// well formed (JointTrajectory::Validate), positions within the joint limits.
std::string CheckTrajectoryFor(const ArmModel& model, const JointTrajectory& trajectory);

// Samples every dt_s from 0 to the end (the last point exactly). Throws
// std::invalid_argument when the trajectory is empty or has the wrong joint count.
std::vector<PlaybackSample> PlayTrajectory(const JointTrajectory& trajectory, SimbodyArm* arm,
                                           double dt_s);

// The tool path of the samples where the tip is below clear_z_m (plus one sample on each
// side), times rebased to 0. Empty when the tip never goes below clear_z_m.
std::vector<ToolWaypoint> ToolPathBelow(const std::vector<PlaybackSample>& samples,
                                        double clear_z_m);

}  // namespace mqa::robot
