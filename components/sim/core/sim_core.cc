#include "components/sim/core/sim_core.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "components/common/robot/push_planner.h"
#include "simulation/robot/trajectory_playback.h"
#include "simulation/robot/world_push.h"

namespace mqa::sim_node {

namespace {
double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

SimCore::SimCore(const SimCoreOptions& options)
    : options_(options), ground_truth_(options.ground_truth) {
  // The world, the camera and the arm: all immutable after this point but the state.
  world_ = std::make_unique<sim::World>(options_.world);
  renderer_ =
      std::make_unique<sim::Renderer>(sim::CameraModel::DefaultTopDown(), options_.renderer);
  const std::string urdf =
      options_.urdf_path.empty() ? robot::DefaultUr5UrdfPath() : options_.urdf_path;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = options_.p_WB;
  arm_model_ = std::make_unique<robot::ArmModel>(robot::ArmModel::FromUrdfFile(urdf));
  arm_ = std::make_unique<robot::SimbodyArm>(*arm_model_, X_WB);
  joint_names_ = arm_model_->joint_names();
  // The arm rests at the driver's home pose (out of view) until it is told to move.
  q_ = robot::MakeDefaultPushPlanner().q_home();
  if (q_.size() != arm_model_->num_joints()) q_ = Eigen::VectorXd::Zero(arm_model_->num_joints());
  arm_->SetJointPositions(q_);
}

SimCore::~SimCore() = default;

SimFrame SimCore::Reset(const std::string& episode_id, uint64_t seed, sim::Difficulty difficulty) {
  const auto t0 = std::chrono::steady_clock::now();
  const sim::ResetStats stats = world_->Reset(seed, difficulty);
  renderer_->SetObjects(world_->objects());
  has_scene_ = true;
  episode_id_ = episode_id;
  step_ = 0;
  return RenderFrame(stats.settled, stats.sim_time_s, SecondsSince(t0));
}

robot::JointTrajectory SimCore::InArmOrder(const robot::JointTrajectory& trajectory) const {
  if (const std::string why = trajectory.Validate(); !why.empty()) {
    throw std::invalid_argument("trajectory: " + why);
  }
  if (trajectory.points.empty()) throw std::invalid_argument("trajectory: no points");
  if (trajectory.joint_names.size() != joint_names_.size()) {
    throw std::invalid_argument("trajectory: " + std::to_string(trajectory.joint_names.size()) +
                                " joint names, the arm has " + std::to_string(joint_names_.size()));
  }
  // Column k of the message is arm joint order[k]; senders may list joints in any order.
  std::vector<int> order(joint_names_.size(), -1);
  for (size_t j = 0; j < joint_names_.size(); ++j) {
    for (size_t k = 0; k < trajectory.joint_names.size(); ++k) {
      if (trajectory.joint_names[k] == joint_names_[j]) order[j] = static_cast<int>(k);
    }
    if (order[j] < 0) throw std::invalid_argument("trajectory: no joint '" + joint_names_[j] + "'");
  }
  robot::JointTrajectory out = trajectory;
  out.joint_names = joint_names_;
  for (auto& point : out.points) {
    const robot::JointTrajectoryPoint in = point;
    for (size_t j = 0; j < order.size(); ++j) {
      point.positions[static_cast<Eigen::Index>(j)] = in.positions[order[j]];
      if (in.velocities.size() == in.positions.size()) {
        point.velocities[static_cast<Eigen::Index>(j)] = in.velocities[order[j]];
      }
    }
  }
  // Names, sizes, times and joint limits against the model.
  if (const std::string why = robot::CheckTrajectoryFor(*arm_model_, out); !why.empty()) {
    throw std::invalid_argument("trajectory: " + why);
  }
  return out;
}

MotionResult SimCore::ExecuteTrajectory(const robot::JointTrajectory& trajectory) {
  const auto t0 = std::chrono::steady_clock::now();
  // Validate before touching the world: it is what a bad message would break.
  if (!has_scene_) throw std::invalid_argument("no scene yet: send an EpisodeControl reset first");
  const robot::JointTrajectory played = InArmOrder(trajectory);

  // Play the contact part through the world, then settle and render.
  MotionResult result;
  result.action_id = trajectory.action_id;
  // The one push-execution path (simulation/robot/world_push.h), as the datasets run it.
  robot::SimPushOptions push;
  push.sample_dt_s = options_.trajectory_sample_dt_s;
  push.contact_margin_m = options_.contact_margin_m;
  const robot::TrajectoryInWorld r = robot::ExecuteJointTrajectory(*world_, *arm_, played, push);
  result.contact_waypoints = static_cast<int>(r.path.size());
  result.moved_ids = r.result.moved_ids;
  const double settle_s = r.result.settle.sim_time_s;
  const bool settled = r.path.size() >= 2 ? r.result.settle.settled : true;
  q_ = played.points.back().positions;
  step_ = trajectory.step != 0 ? trajectory.step : step_ + 1;
  result.after = RenderFrame(settled, settle_s, SecondsSince(t0));
  return result;
}

SimFrame SimCore::RenderFrame(bool settled, double settle_time_s, double wall_time_s) {
  SimFrame f;
  f.episode_id = episode_id_;
  f.step = step_;
  f.settled = settled;
  f.settle_time_s = settle_time_s;
  const std::vector<Eigen::Isometry3d> X_WO = world_->CalcPoses();
  f.truth = ground_truth_.RenderAndCalc(renderer_.get(), world_->objects(), X_WO, &f.frame,
                                        &silhouettes_);
  f.wall_time_s = wall_time_s;
  return f;
}

}  // namespace mqa::sim_node
