#include "simulation/robot/trajectory_playback.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mqa::robot {

std::string CheckTrajectoryFor(const ArmModel& model, const JointTrajectory& trajectory) {
  if (trajectory.joint_names != model.joint_names()) {
    std::string want;
    for (const auto& n : model.joint_names()) want += (want.empty() ? "" : ", ") + n;
    return "joint_names must be [" + want + "]";
  }
  if (std::string err = trajectory.Validate(); !err.empty()) return err;
  for (size_t k = 0; k < trajectory.points.size(); ++k) {
    if (!model.WithinLimits(trajectory.points[k].positions, 1e-6)) {
      return "point " + std::to_string(k) + ": positions outside the joint limits";
    }
  }
  return "";
}

std::vector<PlaybackSample> PlayTrajectory(const JointTrajectory& trajectory, SimbodyArm* arm,
                                           double dt_s) {
  if (trajectory.points.empty()) throw std::invalid_argument("PlayTrajectory: no points");
  if (trajectory.points.front().positions.size() != arm->num_joints()) {
    throw std::invalid_argument("PlayTrajectory: joint count differs from the arm's");
  }
  const double dt = dt_s > 0 ? dt_s : 0.02;
  const double T = trajectory.duration_s();
  const int n = std::max(1, static_cast<int>(std::ceil(T / dt - 1e-9)));
  std::vector<PlaybackSample> out;
  out.reserve(static_cast<size_t>(n) + 1);
  const double h = 1e-4;
  for (int k = 0; k <= n; ++k) {
    PlaybackSample s;
    s.t_s = k == n ? T : k * dt;
    s.q = trajectory.SamplePositions(s.t_s);
    const double ta = std::max(0.0, s.t_s - h), tb = std::min(T, s.t_s + h);
    s.qdot =
        tb > ta ? Eigen::VectorXd(
                      (trajectory.SamplePositions(tb) - trajectory.SamplePositions(ta)) / (tb - ta))
                : Eigen::VectorXd::Zero(s.q.size());
    arm->SetJointPositions(s.q);
    arm->SetJointVelocities(s.qdot);
    s.X_WT = arm->CalcToolPose();
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<ToolWaypoint> ToolPathBelow(const std::vector<PlaybackSample>& samples,
                                        double clear_z_m) {
  size_t first = samples.size(), last = 0;
  for (size_t k = 0; k < samples.size(); ++k) {
    if (samples[k].X_WT.translation().z() < clear_z_m) {
      first = std::min(first, k);
      last = k;
    }
  }
  std::vector<ToolWaypoint> path;
  if (first == samples.size()) return path;
  first = first > 0 ? first - 1 : 0;
  last = std::min(last + 1, samples.size() - 1);
  const double t0 = samples[first].t_s;
  for (size_t k = first; k <= last; ++k) {
    path.push_back({samples[k].t_s - t0, samples[k].X_WT.translation()});
  }
  return path;
}

}  // namespace mqa::robot
