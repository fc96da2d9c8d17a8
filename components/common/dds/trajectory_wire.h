#pragma once
// Wire <-> core conversion of joint trajectories, shared by the UR driver
// (which sends them) and the sim (which plays them).

#include "components/common/robot/joint_trajectory.h"
#include "mqa/msg/JointTrajectory.h"

namespace mqa::dds {

robot::JointTrajectory FromWire(const mqa::msg::JointTrajectory& wire);
mqa::msg::JointTrajectory ToWire(const robot::JointTrajectory& core);

}  // namespace mqa::dds
