#pragma once
// UrDriverCore: the UR driver's logic without DDS. The node converts PushAction /
// CameraInfo+depth / SimStatus to and from these structs and publishes what it returns.
//
//   UrDriverCore core(MakeDefaultPushPlanner(), options);
//   DriverResponse r = core.Handle(action, latest_depth);
//   backend sim:      r.trajectory goes to the sim node; r.final is false; when the sim
//                     reports the trajectory settled, core.OnTrajectoryDone(...) gives the
//                     ActionResult to publish.
//   backend urscript: r.urscript was sent to robot_host:robot_port (the UR secondary
//                     interface); r.final is true (accepted, or REJECT_EXECUTION_FAILED
//                     with the TCP error). The robot counts as busy for the motion's
//                     duration (by the injected clock).
// Rejections (out of grid, bad direction, out of bin, unreachable, busy, invalid) are final
// at once, with REJECT_* codes and reasons. Stop actions are acknowledged without motion.
// Never throws from Handle / OnTrajectoryDone.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "components/common/camera/image.h"
#include "components/common/robot/joint_trajectory.h"
#include "components/common/robot/push_planner.h"
#include "components/ur_driver/core/urscript.h"

namespace mqa::ur_driver {

enum class Backend { kSim, kUrScript };
// "sim" | "urscript"; throws std::invalid_argument naming the value.
Backend ParseBackend(const std::string& name);

struct UrDriverOptions {
  Backend backend = Backend::kSim;
  std::string robot_host = "127.0.0.1";
  int robot_port = 30002;  // UR secondary interface
  int connect_timeout_ms = 2000;
  int send_timeout_ms = 2000;
  UrScriptMotion motion;
  // Seconds since an arbitrary epoch; steady clock when empty (tests inject their own).
  std::function<double()> clock;
};

// mqa::msg::PushAction without DDS.
struct PushActionCore {
  std::string episode_id;
  uint32_t step = 0;
  uint64_t action_id = 0;
  int32_t grid_x = 0;
  int32_t grid_y = 0;
  int32_t direction = 0;
  bool stop = false;
};

// mqa::msg::ActionResult without DDS.
struct ActionResultCore {
  std::string episode_id;
  uint32_t step = 0;
  uint64_t action_id = 0;
  bool accepted = false;
  uint8_t reject_code = 0;  // REJECT_*
  std::string reason;
  std::vector<int32_t> objects_moved;
};

struct DriverResponse {
  ActionResultCore result;
  bool final = true;  // false: wait for OnTrajectoryDone (sim backend)
  std::optional<robot::JointTrajectory> trajectory;  // sim backend, accepted push
  std::string urscript;                              // urscript backend, accepted push
  robot::PushPlan plan;
};

class UrDriverCore {
 public:
  UrDriverCore(robot::PushPlanner planner, UrDriverOptions options);

  DriverResponse Handle(const PushActionCore& action, const sim::DepthImage& depth);
  // Sim backend: the trajectory of action_id finished (ok) or failed (error). Returns the
  // ActionResult to publish; an unknown action_id gives a rejected result naming it.
  ActionResultCore OnTrajectoryDone(uint64_t action_id, bool ok,
                                    const std::vector<int32_t>& objects_moved,
                                    const std::string& error = "");
  bool busy() const;

  const robot::PushPlanner& planner() const { return planner_; }
  const UrDriverOptions& options() const { return options_; }

 private:
  double Now() const;
  robot::PushPlanner planner_;
  UrDriverOptions options_;
  std::optional<PushActionCore> in_flight_;  // sim backend
  double busy_until_s_ = -1e300;             // urscript backend
};

}  // namespace mqa::ur_driver
