#include "simulation/robot/world_push.h"

#include <algorithm>
#include <chrono>

#include "simulation/robot/trajectory_playback.h"

namespace mqa::robot {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TrajectoryInWorld ExecuteJointTrajectory(sim::World& world, SimbodyArm& arm,
                                         const JointTrajectory& trajectory,
                                         const SimPushOptions& options) {
  // Only the part of the tool's path below the pile's top can touch anything.
  double top_m = 0.0;
  const std::vector<Eigen::Isometry3d> X_WO = world.CalcPoses();
  for (size_t i = 0; i < X_WO.size(); ++i) {
    top_m =
        std::max(top_m, X_WO[i].translation().z() + world.objects()[i].half_extents_m.maxCoeff());
  }
  const double dt_s = options.sample_dt_s > 0 ? options.sample_dt_s : 0.02;
  const std::vector<PlaybackSample> samples = PlayTrajectory(trajectory, &arm, dt_s);
  TrajectoryInWorld out;
  out.path = ToolPathBelow(samples, top_m + options.contact_margin_m);
  if (out.path.size() >= 2) out.result = world.ExecuteToolPath(out.path);
  return out;
}

WorldPusher::WorldPusher(sim::World& world, sim::Renderer& renderer, PushPlanner planner,
                         SimPushOptions options)
    : world_(world),
      renderer_(renderer),
      planner_(std::move(planner)),
      options_(options),
      arm_model_(std::make_unique<ArmModel>(ArmModel::FromUrdfFile(DefaultUr5UrdfPath()))),
      arm_(std::make_unique<SimbodyArm>(*arm_model_, DefaultX_WB())) {}

WorldPusher::~WorldPusher() = default;

void WorldPusher::SyncScene() { renderer_.SetObjects(world_.objects()); }

void WorldPusher::Render(sim::RenderedFrame* frame) { renderer_.Render(world_.CalcPoses(), frame); }

PushOutcome WorldPusher::Push(const PushCommand& command) {
  const auto t0 = std::chrono::steady_clock::now();
  // Plan on the depth the camera would show now (validation, pixel -> world, IK).
  sim::RenderOutputs depth_only;
  depth_only.rgb = false;
  depth_only.ids = false;
  if (!command.stop) renderer_.Render(world_.CalcPoses(), &depth_frame_, depth_only);
  PushOutcome out = PlanPush(planner_, command, depth_frame_.depth_m);
  out.timings.plan_s = out.timings.total_s = SecondsSince(t0);  // the render included
  last_ = {};
  if (!out.accepted || out.plan.stop) return out;
  // Execute it as the live sim executes the driver's trajectory.
  ExecuteInWorld(
      [&] {
        TrajectoryInWorld played =
            ExecuteJointTrajectory(world_, *arm_, out.plan.joint_trajectory, options_);
        out.executed_path = std::move(played.path);
        last_ = played.result;
        return last_.moved_ids;
      },
      &out);
  return out;
}

}  // namespace mqa::robot
