#pragma once
// URScript rendering of a planned push, for the UR secondary interface (port 30002): a
// program `def mqa_push(): ... end` that sets the TCP to the push tool's tip, moves to the
// home configuration with movej, then follows the push with movel to each segment end
// (above start, start, end, above end, home) given as joint targets (so the controller's
// base-frame convention does not matter; movel keeps the tool path linear).

#include <string>

#include "components/common/robot/push_planner.h"

namespace mqa::ur_driver {

struct UrScriptMotion {
  double joint_speed_rad_s = 1.05;  // movej
  double joint_accel_rad_s2 = 1.4;
  double tool_speed_m_s = 0.25;  // movel, transit
  double tool_accel_m_s2 = 1.2;
  double push_speed_m_s = 0.1;  // movel: descend, push, lift
  double tcp_z_m = 0.15;        // tool tip along the flange z
};

// Throws std::invalid_argument for a plan that is not an accepted motion.
std::string RenderUrScript(const robot::PushPlan& plan, const UrScriptMotion& motion,
                           const std::string& comment = "");

}  // namespace mqa::ur_driver
