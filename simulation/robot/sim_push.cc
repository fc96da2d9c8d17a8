#include "simulation/robot/sim_push.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>

namespace mqa::robot {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

std::vector<ToolWaypoint> ContactToolPath(const PushPlanner& planner, const PushPlan& plan,
                                          const SimPushOptions& options) {
  std::vector<ToolWaypoint> path;
  const JointTrajectory& traj = plan.joint_trajectory;
  if (!plan.accepted || plan.stop || plan.contact_end < plan.contact_begin ||
      plan.contact_end >= static_cast<int>(traj.points.size())) {
    return path;
  }
  const double t0 = traj.points[plan.contact_begin].time_from_start_s;
  const double t1 = traj.points[plan.contact_end].time_from_start_s;
  const double dt = options.sample_dt_s > 0 ? options.sample_dt_s : 0.02;
  const int n = std::max(1, static_cast<int>(std::ceil((t1 - t0) / dt - 1e-9)));
  path.reserve(static_cast<size_t>(n) + 1);
  for (int k = 0; k <= n; ++k) {
    const double t = k == n ? t1 : t0 + k * dt;
    const Eigen::VectorXd q = traj.SamplePositions(t);
    path.push_back({t, planner.kinematics().CalcToolPose(q).translation()});
  }
  // Trim what is above every object, keeping one sample on each side.
  const double clear_z = plan.object_top_m + options.contact_margin_m;
  size_t first = 0, last = path.size() - 1;
  while (first + 1 < path.size() && path[first + 1].p_WT.z() > clear_z) ++first;
  while (last > first + 1 && path[last - 1].p_WT.z() > clear_z) --last;
  std::vector<ToolWaypoint> trimmed(path.begin() + static_cast<std::ptrdiff_t>(first),
                                    path.begin() + static_cast<std::ptrdiff_t>(last) + 1);
  const double t_first = trimmed.front().t_s;
  for (ToolWaypoint& w : trimmed) w.t_s -= t_first;
  return trimmed;
}

PushOutcome PlanPush(const PushPlanner& planner, const PushCommand& command,
                     const sim::DepthImage& depth) {
  const auto t_start = std::chrono::steady_clock::now();
  PushOutcome out;
  out.plan = planner.Plan(command, depth);
  out.timings.plan_s = SecondsSince(t_start);
  out.timings.total_s = out.timings.plan_s;
  out.accepted = out.plan.accepted;
  out.code = out.plan.code;
  out.reason = out.plan.reason;
  return out;
}

void ExecuteInWorld(const std::function<std::vector<int>()>& execute, PushOutcome* out) {
  const auto t_exec = std::chrono::steady_clock::now();
  try {
    out->moved_ids = execute();
  } catch (const std::exception& e) {
    out->accepted = false;
    out->code = RejectCode::kExecutionFailed;
    out->reason = std::string("the world failed to execute the tool path: ") + e.what();
    out->moved_ids.clear();
  }
  out->timings.execute_s = SecondsSince(t_exec);
  out->timings.total_s += out->timings.execute_s;
}

PushOutcome SimPush(const PushPlanner& planner, const PushCommand& command,
                    const sim::DepthImage& depth, ToolPathExecutor& world,
                    const SimPushOptions& options) {
  PushOutcome out = PlanPush(planner, command, depth);
  if (!out.accepted || out.plan.stop) return out;
  const auto t_convert = std::chrono::steady_clock::now();
  out.executed_path = ContactToolPath(planner, out.plan, options);
  out.timings.convert_s = SecondsSince(t_convert);
  out.timings.total_s += out.timings.convert_s;
  ExecuteInWorld([&] { return world.ExecuteToolPath(out.executed_path); }, &out);
  return out;
}

}  // namespace mqa::robot
