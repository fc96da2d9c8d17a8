#include "simulation/dataset/sim_episode_world.h"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "components/common/camera/camera_model.h"
#include "simulation/oracle/footprint.h"

namespace mqa::dataset {

SimEpisodeWorld::SimEpisodeWorld(const SimEpisodeWorldOptions& options)
    : options_(options),
      world_(std::make_unique<sim::World>(options.world)),
      renderer_(
          std::make_unique<sim::Renderer>(sim::CameraModel::DefaultTopDown(), options.renderer)),
      pusher_(std::make_unique<robot::WorldPusher>(*world_, *renderer_,
                                                   robot::MakeDefaultPushPlanner(), options.push)),
      calculator_(options.ground_truth) {}

SimEpisodeWorld::~SimEpisodeWorld() = default;

void SimEpisodeWorld::Reset(uint64_t seed, Difficulty difficulty) {
  last_reset_ = world_->Reset(seed, difficulty);
  pusher_->SyncScene();
  plan_depth_valid_ = false;
  has_saved_ = false;
  has_checkpoint_ = false;
}

void SimEpisodeWorld::SaveState() {
  saved_ = world_->SaveState();
  has_saved_ = true;
}

void SimEpisodeWorld::RestoreState() {
  if (!has_saved_) throw std::logic_error("SimEpisodeWorld::RestoreState before SaveState");
  world_->RestoreState(saved_);
  plan_depth_valid_ = false;
}

void SimEpisodeWorld::Checkpoint() {
  checkpoint_ = world_->SaveState();
  has_checkpoint_ = true;
}

void SimEpisodeWorld::Rollback() {
  if (!has_checkpoint_) throw std::logic_error("SimEpisodeWorld::Rollback before Checkpoint");
  world_->RestoreState(checkpoint_);
  plan_depth_valid_ = false;
}

oracle::Observation SimEpisodeWorld::Observe() {
  const std::vector<sim::ObjectGeometry>& objects = world_->objects();
  const std::vector<Eigen::Isometry3d> X_WO = world_->CalcPoses();
  oracle::Observation obs;
  obs.truth = calculator_.RenderAndCalc(renderer_.get(), objects, X_WO, &rendered_, &silhouettes_);
  obs.footprints.reserve(objects.size());
  for (size_t k = 0; k < objects.size(); ++k) {
    obs.footprints.push_back(oracle::FootprintOf(objects[k], X_WO[k]));
  }
  const int w = rendered_.ids.width, h = rendered_.ids.height;
  frame_.rgb.create(h, w, CV_8UC3);
  frame_.depth_m.create(h, w, CV_32FC1);
  frame_.ids.create(h, w, CV_16UC1);
  std::memcpy(frame_.rgb.data, rendered_.rgb.data.data(), rendered_.rgb.data.size() * 3);
  std::memcpy(frame_.ids.data, rendered_.ids.data.data(), rendered_.ids.data.size() * 2);
  for (int v = 0; v < h; ++v) {
    float* row = frame_.depth_m.ptr<float>(v);
    for (int u = 0; u < w; ++u) {
      const float z = rendered_.depth_m.at(u, v);
      row[u] = std::isfinite(z) && z > 0.0f ? z : 0.0f;  // Frame: 0 = no return
    }
  }
  return obs;
}

oracle::PushResult SimEpisodeWorld::Push(const oracle::PushAction& action) {
  oracle::PushResult r;
  if (action.stop) {
    r.accepted = true;
    return r;
  }
  robot::PushCommand command;
  command.grid_x = action.grid_x;
  command.grid_y = action.grid_y;
  command.direction = action.direction;
  plan_depth_valid_ = false;
  last_push_ = pusher_->Push(command);
  r.accepted = last_push_.accepted;
  if (!r.accepted) {
    r.reason = std::string(robot::ToString(last_push_.code)) + ": " + last_push_.reason;
  }
  r.moved = last_push_.moved_ids;
  return r;
}

std::string SimEpisodeWorld::PredictRefusal(const oracle::PushAction& action) {
  if (action.stop) return "";
  if (!plan_depth_valid_) {
    sim::RenderOutputs depth_only;  // as robot::WorldPusher::Push renders it
    depth_only.rgb = false;
    depth_only.ids = false;
    renderer_->Render(world_->CalcPoses(), &plan_depth_, depth_only);
    plan_depth_valid_ = true;
  }
  robot::PushCommand command;
  command.grid_x = action.grid_x;
  command.grid_y = action.grid_y;
  command.direction = action.direction;
  const robot::PushPlan plan = pusher_->planner().Plan(command, plan_depth_.depth_m);
  if (plan.accepted) return "";
  return std::string(robot::ToString(plan.code)) + ": " + plan.reason;
}

}  // namespace mqa::dataset
