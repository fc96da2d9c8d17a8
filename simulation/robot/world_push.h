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
// Push renders the current depth, plans, executes the contact phase of the tool path with
// World::ExecuteToolPath (tool rod through the objects, re-settle) and returns the moved ids.
// The world's tool radius should equal PushPlannerOptions::tool_radius_m (both 0.01 m).

#include "simulation/render/renderer.h"
#include "simulation/robot/sim_push.h"
#include "simulation/world/world.h"

namespace mqa::robot {

// ToolPathExecutor over sim::World; keeps the world's last ToolPathResult (settle stats).
class WorldToolPathExecutor : public ToolPathExecutor {
 public:
  explicit WorldToolPathExecutor(sim::World* world) : world_(world) {}
  std::vector<int> ExecuteToolPath(const std::vector<ToolWaypoint>& path) override;
  const sim::ToolPathResult& last_result() const { return last_; }

 private:
  sim::World* world_;
  sim::ToolPathResult last_;
  std::vector<sim::ToolWaypoint> buffer_;
};

class WorldPusher {
 public:
  WorldPusher(sim::World& world, sim::Renderer& renderer, PushPlanner planner,
              SimPushOptions options = {});

  // Hands the world's current objects to the renderer (once per scene).
  void SyncScene();
  // Renders the current state into frame (RGB, depth, ids).
  void Render(sim::RenderedFrame* frame);
  // Renders depth, plans and executes. timings.plan_s includes the depth render.
  PushOutcome Push(const PushCommand& command);

  const PushPlanner& planner() const { return planner_; }
  const sim::ToolPathResult& last_tool_result() const { return executor_.last_result(); }

 private:
  sim::World& world_;
  sim::Renderer& renderer_;
  PushPlanner planner_;
  SimPushOptions options_;
  WorldToolPathExecutor executor_;
  sim::RenderedFrame depth_frame_;
};

}  // namespace mqa::robot
