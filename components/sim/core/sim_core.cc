#include "components/sim/core/sim_core.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "simulation/robot/arm_model.h"
#include "simulation/robot/push_planner.h"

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
  kinematics_ = std::make_unique<robot::Kinematics>(robot::ArmModel::FromUrdfFile(urdf), X_WB);
  joint_names_ = kinematics_->model().joint_names();
  // The arm rests at the driver's home pose (out of view) until it is told to move.
  q_ = robot::MakeDefaultPushPlanner().q_home();
  if (q_.size() != kinematics_->num_joints()) q_ = Eigen::VectorXd::Zero(kinematics_->num_joints());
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

std::vector<sim::ToolWaypoint> SimCore::ToolPath(const robot::JointTrajectory& trajectory,
                                                 const std::vector<int>& order) const {
  // The pile's top: above it (plus a margin) the tool touches nothing, so only
  // the part of the motion below it is simulated.
  double top_m = 0.0;
  for (const auto& X_WO : world_->CalcPoses()) top_m = std::max(top_m, X_WO.translation().z());
  double max_half_m = 0.0;
  for (const auto& o : world_->objects())
    max_half_m = std::max(max_half_m, o.half_extents_m.maxCoeff());
  const double contact_below_m = top_m + max_half_m + options_.contact_margin_m;

  // Sample the trajectory by FK; keep the low part plus one sample either side.
  const double duration = trajectory.duration_s();
  const double dt = options_.trajectory_sample_dt_s;
  std::vector<sim::ToolWaypoint> all;
  Eigen::VectorXd q(kinematics_->num_joints());
  for (double t = 0.0;; t += dt) {
    const double tc = std::min(t, duration);
    const Eigen::VectorXd q_msg = trajectory.SamplePositions(tc);
    for (int j = 0; j < q.size(); ++j) q[j] = q_msg[order[j]];
    all.push_back(sim::ToolWaypoint{tc, kinematics_->CalcToolPose(q).translation()});
    if (tc >= duration) break;
  }
  int first = -1, last = -1;
  for (int i = 0; i < static_cast<int>(all.size()); ++i) {
    if (all[i].p_WT.z() < contact_below_m) {
      if (first < 0) first = i;
      last = i;
    }
  }
  std::vector<sim::ToolWaypoint> path;
  if (first < 0) return path;
  first = std::max(0, first - 1);
  last = std::min(static_cast<int>(all.size()) - 1, last + 1);
  const double t_first = all[first].t_s;
  for (int i = first; i <= last; ++i) {
    path.push_back(sim::ToolWaypoint{all[i].t_s - t_first, all[i].p_WT});
  }
  return path;
}

MotionResult SimCore::ExecuteTrajectory(const robot::JointTrajectory& trajectory) {
  const auto t0 = std::chrono::steady_clock::now();
  // Validate before touching the world: it is what a bad message would break.
  if (!has_scene_) throw std::invalid_argument("no scene yet: send an EpisodeControl reset first");
  if (const std::string why = trajectory.Validate(); !why.empty()) {
    throw std::invalid_argument("trajectory: " + why);
  }
  if (trajectory.points.empty()) throw std::invalid_argument("trajectory: no points");
  if (trajectory.joint_names.size() != joint_names_.size()) {
    throw std::invalid_argument("trajectory: " + std::to_string(trajectory.joint_names.size()) +
                                " joint names, the arm has " + std::to_string(joint_names_.size()));
  }
  std::vector<int> order(joint_names_.size(), -1);  // arm joint j is message column order[j]
  for (size_t j = 0; j < joint_names_.size(); ++j) {
    for (size_t k = 0; k < trajectory.joint_names.size(); ++k) {
      if (trajectory.joint_names[k] == joint_names_[j]) order[j] = static_cast<int>(k);
    }
    if (order[j] < 0) throw std::invalid_argument("trajectory: no joint '" + joint_names_[j] + "'");
  }
  const auto& joints = kinematics_->model().joints();
  for (size_t p = 0; p < trajectory.points.size(); ++p) {
    for (size_t j = 0; j < joints.size(); ++j) {
      const double q = trajectory.points[p].positions[order[j]];
      if (q < joints[j].lower_rad - 1e-9 || q > joints[j].upper_rad + 1e-9) {
        throw std::invalid_argument("trajectory: point " + std::to_string(p) + " joint '" +
                                    joint_names_[j] + "' = " + std::to_string(q) +
                                    " rad is outside its limits");
      }
    }
  }

  // Play the contact part through the world, then settle and render.
  MotionResult result;
  result.action_id = trajectory.action_id;
  const std::vector<sim::ToolWaypoint> path = ToolPath(trajectory, order);
  result.contact_waypoints = static_cast<int>(path.size());
  double settle_s = 0.0;
  bool settled = true;
  if (path.size() >= 2) {
    const sim::ToolPathResult r = world_->ExecuteToolPath(path);
    result.moved_ids = r.moved_ids;
    settle_s = r.settle.sim_time_s;
    settled = r.settle.settled;
  }
  const Eigen::VectorXd q_last = trajectory.points.back().positions;
  for (int j = 0; j < q_.size(); ++j) q_[j] = q_last[order[j]];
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
