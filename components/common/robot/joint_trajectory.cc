#include "components/common/robot/joint_trajectory.h"

#include <algorithm>

namespace mqa::robot {

Eigen::VectorXd JointTrajectory::SamplePositions(double t_s) const {
  if (points.empty()) return {};
  if (!(t_s > points.front().time_from_start_s)) return points.front().positions;
  if (t_s >= points.back().time_from_start_s) return points.back().positions;
  const auto it = std::upper_bound(
      points.begin(), points.end(), t_s,
      [](double t, const JointTrajectoryPoint& p) { return t < p.time_from_start_s; });
  const JointTrajectoryPoint& b = *it;
  const JointTrajectoryPoint& a = *(it - 1);
  const double s = (t_s - a.time_from_start_s) / (b.time_from_start_s - a.time_from_start_s);
  return a.positions + s * (b.positions - a.positions);
}

std::string JointTrajectory::Validate() const {
  if (points.empty()) return "trajectory has no points";
  const auto n = static_cast<Eigen::Index>(joint_names.size());
  for (size_t k = 0; k < points.size(); ++k) {
    const JointTrajectoryPoint& p = points[k];
    const std::string at = "point " + std::to_string(k) + ": ";
    if (p.positions.size() != n) return at + "positions size != joint_names size";
    if (p.velocities.size() != 0 && p.velocities.size() != n) return at + "velocities size";
    if (!p.positions.allFinite() || !p.velocities.allFinite()) return at + "non-finite value";
    if (!std::isfinite(p.time_from_start_s)) return at + "non-finite time";
    if (k == 0 && p.time_from_start_s != 0.0) return at + "first point must be at t = 0";
    if (k > 0 && !(p.time_from_start_s > points[k - 1].time_from_start_s)) {
      return at + "times must increase strictly";
    }
  }
  return "";
}

}  // namespace mqa::robot
