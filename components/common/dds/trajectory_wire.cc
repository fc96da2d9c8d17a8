#include "components/common/dds/trajectory_wire.h"

#include <cmath>

#include "components/common/dds/conversions.h"

namespace mqa::dds {

namespace {
double Seconds(const builtin_interfaces::msg::Duration& d) { return d.sec() + d.nanosec() * 1e-9; }

builtin_interfaces::msg::Duration ToDuration(double s) {
  builtin_interfaces::msg::Duration d;
  const double whole = std::floor(s);
  d.sec(static_cast<int32_t>(whole));
  d.nanosec(static_cast<uint32_t>((s - whole) * 1e9));
  return d;
}
}  // namespace

robot::JointTrajectory FromWire(const mqa::msg::JointTrajectory& wire) {
  robot::JointTrajectory t;
  t.episode_id = wire.episode_id();
  t.step = wire.step();
  t.action_id = wire.action_id();
  t.joint_names = wire.joint_names();
  for (const auto& p : wire.points()) {
    robot::JointTrajectoryPoint point;
    point.positions = Eigen::Map<const Eigen::VectorXd>(
        p.positions().data(), static_cast<Eigen::Index>(p.positions().size()));
    point.velocities = Eigen::Map<const Eigen::VectorXd>(
        p.velocities().data(), static_cast<Eigen::Index>(p.velocities().size()));
    point.time_from_start_s = Seconds(p.time_from_start());
    t.points.push_back(std::move(point));
  }
  return t;
}

mqa::msg::JointTrajectory ToWire(const robot::JointTrajectory& core) {
  mqa::msg::JointTrajectory w;
  w.header().stamp(WireNow());
  w.episode_id(core.episode_id);
  w.step(core.step);
  w.action_id(core.action_id);
  w.joint_names(core.joint_names);
  for (const auto& p : core.points) {
    mqa::msg::JointTrajectoryPoint point;
    point.positions(
        std::vector<double>(p.positions.data(), p.positions.data() + p.positions.size()));
    point.velocities(
        std::vector<double>(p.velocities.data(), p.velocities.data() + p.velocities.size()));
    point.time_from_start(ToDuration(p.time_from_start_s));
    w.points().push_back(std::move(point));
  }
  return w;
}

}  // namespace mqa::dds
