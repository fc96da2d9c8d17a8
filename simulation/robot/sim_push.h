#pragma once
// SimPush: one MQA push executed in the simulation (what the oracle / dataset calls).
//
//   PushOutcome out = SimPush(planner, {gx, gy, dir, stop}, depth, world);
//
// 1. plans the push from the current depth image (PushPlanner: validation, pixel -> world,
//    out-of-bin, IK; rejections carry REJECT_* codes and reasons);
// 2. turns the joint trajectory into a tool path by forward kinematics, sampled every
//    sample_dt_s, keeping only the part where the tip is lower than object_top_m +
//    contact_margin_m (plus one sample before and after): above that the tool cannot touch
//    anything, so the world need not simulate it. Times rebased to 0;
// 3. calls world.ExecuteToolPath(path), which drives the kinematic tool rod through the
//    objects, re-settles and returns the ids that moved.
// A stop is accepted with no motion. Exceptions from the world become kExecutionFailed.
// The arm itself never enters the world: only the tool collides.

#include <functional>
#include <string>
#include <vector>

#include "components/common/camera/image.h"
#include "components/common/robot/joint_trajectory.h"
#include "components/common/robot/push_planner.h"

namespace mqa::robot {

// What SimPush needs of the world (simulation/world's World implements it through a thin
// adapter; tests use fakes). The tool is the rod of the arm model: radius
// PushPlannerOptions::tool_radius_m, p_WT is its tip apex, axis along +z_W above the tip.
class ToolPathExecutor {
 public:
  virtual ~ToolPathExecutor() = default;
  // Waypoints with strictly increasing t_s from 0; returns the ids of objects that moved.
  virtual std::vector<int> ExecuteToolPath(const std::vector<ToolWaypoint>& path) = 0;
};

struct SimPushOptions {
  double sample_dt_s = 0.02;  // tool path sampling of the joint trajectory
  double contact_margin_m = 0.01;
};

struct PushTimings {
  double plan_s = 0.0;     // validation + depth + IK
  double convert_s = 0.0;  // FK sampling
  double execute_s = 0.0;  // ExecuteToolPath (physics + settle)
  double total_s = 0.0;
};

struct PushOutcome {
  bool accepted = false;
  RejectCode code = RejectCode::kInvalid;
  std::string reason;                       // empty when accepted
  std::vector<int> moved_ids;               // from the world
  PushPlan plan;                            // what was planned (paths empty when rejected / stop)
  std::vector<ToolWaypoint> executed_path;  // what was sent to the world
  PushTimings timings;                      // wall clock, for benchmarks only
};

// Contact phase of a planned push as a tool path sampled by FK from the joint trajectory.
std::vector<ToolWaypoint> ContactToolPath(const PushPlanner& planner, const PushPlan& plan,
                                          const SimPushOptions& options = {});

// The two steps every simulated push shares (SimPush here, WorldPusher in world_push.h):
// PlanPush plans from the depth image into a fresh outcome (plan, accepted/code/reason,
// timings.plan_s = total_s); ExecuteInWorld runs the world's part, keeps the ids it returns as
// moved_ids, turns an exception into kExecutionFailed naming it, and adds its time to
// timings.execute_s and total_s.
PushOutcome PlanPush(const PushPlanner& planner, const PushCommand& command,
                     const sim::DepthImage& depth);
void ExecuteInWorld(const std::function<std::vector<int>()>& execute, PushOutcome* out);

PushOutcome SimPush(const PushPlanner& planner, const PushCommand& command,
                    const sim::DepthImage& depth, ToolPathExecutor& world,
                    const SimPushOptions& options = {});

}  // namespace mqa::robot
