#include "simulation/robot/world_push.h"

#include <chrono>

namespace mqa::robot {

std::vector<int> WorldToolPathExecutor::ExecuteToolPath(const std::vector<ToolWaypoint>& path) {
  buffer_.resize(path.size());
  for (size_t k = 0; k < path.size(); ++k) buffer_[k] = {path[k].t_s, path[k].p_WT};
  last_ = world_->ExecuteToolPath(buffer_);
  return last_.moved_ids;
}

WorldPusher::WorldPusher(sim::World& world, sim::Renderer& renderer, PushPlanner planner,
                         SimPushOptions options)
    : world_(world),
      renderer_(renderer),
      planner_(std::move(planner)),
      options_(options),
      executor_(&world) {}

void WorldPusher::SyncScene() { renderer_.SetObjects(world_.objects()); }

void WorldPusher::Render(sim::RenderedFrame* frame) { renderer_.Render(world_.CalcPoses(), frame); }

PushOutcome WorldPusher::Push(const PushCommand& command) {
  const auto t0 = std::chrono::steady_clock::now();
  sim::RenderOutputs depth_only;
  depth_only.rgb = false;
  depth_only.ids = false;
  if (!command.stop) renderer_.Render(world_.CalcPoses(), &depth_frame_, depth_only);
  const double render_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  PushOutcome out = SimPush(planner_, command, depth_frame_.depth_m, executor_, options_);
  out.timings.plan_s += render_s;
  out.timings.total_s += render_s;
  return out;
}

}  // namespace mqa::robot
