#include "components/ur_driver/core/ur_driver_core.h"

#include <chrono>
#include <exception>
#include <stdexcept>

#include "components/ur_driver/core/tcp_client.h"

namespace mqa::ur_driver {
namespace {

ActionResultCore ResultFor(const PushActionCore& a) {
  ActionResultCore r;
  r.episode_id = a.episode_id;
  r.step = a.step;
  r.action_id = a.action_id;
  return r;
}

void SetRejected(ActionResultCore* r, robot::RejectCode code, std::string reason) {
  r->accepted = false;
  r->reject_code = static_cast<uint8_t>(code);
  r->reason = std::move(reason);
}

}  // namespace

Backend ParseBackend(const std::string& name) {
  if (name == "sim") return Backend::kSim;
  if (name == "urscript") return Backend::kUrScript;
  throw std::invalid_argument("backend: '" + name + "' is not one of sim, urscript");
}

UrDriverCore::UrDriverCore(robot::PushPlanner planner, UrDriverOptions options)
    : planner_(std::move(planner)), options_(std::move(options)) {
  if (options_.robot_port <= 0 || options_.robot_port > 65535) {
    throw std::invalid_argument("robot_port: " + std::to_string(options_.robot_port) +
                                " outside 1..65535");
  }
}

double UrDriverCore::Now() const {
  if (options_.clock) return options_.clock();
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

bool UrDriverCore::busy() const { return in_flight_.has_value() || Now() < busy_until_s_; }

DriverResponse UrDriverCore::Handle(const PushActionCore& action, const sim::DepthImage& depth) {
  DriverResponse out;
  out.result = ResultFor(action);
  try {
    if (action.stop) {
      out.result.accepted = true;  // acknowledged, no motion, even while busy
      return out;
    }
    if (busy()) {
      SetRejected(&out.result, robot::RejectCode::kBusy,
                  in_flight_ ? "robot busy with action " + std::to_string(in_flight_->action_id)
                             : "robot busy executing the previous program");
      return out;
    }
    out.plan = planner_.Plan({action.grid_x, action.grid_y, action.direction, false}, depth);
    if (!out.plan.accepted) {
      SetRejected(&out.result, out.plan.code, out.plan.reason);
      return out;
    }
    if (options_.backend == Backend::kSim) {
      robot::JointTrajectory traj = out.plan.joint_trajectory;
      traj.episode_id = action.episode_id;
      traj.step = action.step;
      traj.action_id = action.action_id;
      out.trajectory = std::move(traj);
      out.result.accepted = true;
      out.final = false;
      in_flight_ = action;
      return out;
    }
    out.urscript =
        RenderUrScript(out.plan, options_.motion,
                       "mqa action " + std::to_string(action.action_id) + " cell (" +
                           std::to_string(action.grid_x) + ", " + std::to_string(action.grid_y) +
                           ") direction " + std::to_string(action.direction));
    const TcpSendResult sent = TcpSendAll(options_.robot_host, options_.robot_port, out.urscript,
                                          options_.connect_timeout_ms, options_.send_timeout_ms);
    if (!sent.ok) {
      SetRejected(&out.result, robot::RejectCode::kExecutionFailed,
                  "sending URScript failed: " + sent.error);
      return out;
    }
    out.result.accepted = true;
    busy_until_s_ = Now() + out.plan.joint_trajectory.duration_s();
  } catch (const std::exception& e) {
    SetRejected(&out.result, robot::RejectCode::kExecutionFailed,
                std::string("driver error: ") + e.what());
    out.final = true;
    out.trajectory.reset();
  }
  return out;
}

ActionResultCore UrDriverCore::OnTrajectoryDone(uint64_t action_id, bool ok,
                                                const std::vector<int32_t>& objects_moved,
                                                const std::string& error) {
  if (!in_flight_ || in_flight_->action_id != action_id) {
    ActionResultCore r;
    r.action_id = action_id;
    SetRejected(&r, robot::RejectCode::kInvalid,
                "no trajectory in flight for action " + std::to_string(action_id));
    return r;
  }
  ActionResultCore r = ResultFor(*in_flight_);
  in_flight_.reset();
  if (ok) {
    r.accepted = true;
    r.objects_moved = objects_moved;
  } else {
    SetRejected(&r, robot::RejectCode::kExecutionFailed,
                error.empty() ? "the simulation failed to execute the trajectory" : error);
  }
  return r;
}

}  // namespace mqa::ur_driver
