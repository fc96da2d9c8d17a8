#pragma once
// Pushes in the Simbody world: SimPush wired to simulation/world (tool path execution) and
// simulation/render (the depth image the planner reads).
//
//   sim::World world;  world.Reset(seed, sim::Difficulty::kHard);
//   sim::Renderer renderer(sim::CameraModel::DefaultTopDown());
//   WorldPusher pusher(world, renderer, MakeDefaultPushPlanner());
//   pusher.SyncScene();                       // after every Reset / ResetWith / LoadSceneJson
//   PushOutcome out = pusher.Push({gx, gy, dir, false});
//
// Push renders the current depth, plans, and executes the plan's joint trajectory the way the
// live simulation does (ExecuteJointTrajectory below, also what components/sim runs for every
// trajectory the driver sends): one push-execution path for the datasets and the live system.
// The world's tool radius should equal PushPlannerOptions::tool_radius_m (both 0.01 m).

#include <memory>

#include "components/common/robot/arm_model.h"
#include "simulation/render/renderer.h"
#include "simulation/robot/sim_push.h"
#include "simulation/robot/simbody_arm.h"
#include "simulation/world/world.h"

namespace mqa::robot {

// A joint trajectory executed in the world: what the tool swept and what the world did.
struct TrajectoryInWorld {
  std::vector<ToolWaypoint> path;  // the contact part of the tool's path, times from 0
  sim::ToolPathResult result;      // empty (no motion) when the path has < 2 waypoints
};

// The one push-execution path of the live sim and the datasets: `trajectory` (in the arm's
// joint order) played on `arm` and sampled every options.sample_dt_s; the part of the tool's
// path lower than the pile's top (from the poses: each object's centre + largest half extent,
// an upper bound) + options.contact_margin_m, plus one sample each side, is executed by
// World::ExecuteToolPath (the tool rod through the objects, then re-settle). Above that the
// tool cannot touch anything, so the world need not simulate it. Leaves `arm` at the end.
TrajectoryInWorld ExecuteJointTrajectory(sim::World& world, SimbodyArm& arm,
                                         const JointTrajectory& trajectory,
                                         const SimPushOptions& options = {});

class WorldPusher {
 public:
  // The arm is the UR5 at DefaultX_WB (components/common/robot), as in the live sim.
  WorldPusher(sim::World& world, sim::Renderer& renderer, PushPlanner planner,
              SimPushOptions options = {});
  ~WorldPusher();

  // Hands the world's current objects to the renderer (once per scene).
  void SyncScene();
  // Renders the current state into frame (RGB, depth, ids).
  void Render(sim::RenderedFrame* frame);
  // Renders depth, plans and executes (ExecuteJointTrajectory). timings.plan_s includes the
  // depth render. A world that throws makes the push kExecutionFailed, as in SimPush.
  PushOutcome Push(const PushCommand& command);

  const PushPlanner& planner() const { return planner_; }
  const sim::ToolPathResult& last_tool_result() const { return last_; }

 private:
  sim::World& world_;
  sim::Renderer& renderer_;
  PushPlanner planner_;
  SimPushOptions options_;
  std::unique_ptr<ArmModel> arm_model_;
  std::unique_ptr<SimbodyArm> arm_;
  sim::ToolPathResult last_;
  sim::RenderedFrame depth_frame_;
};

}  // namespace mqa::robot
