#pragma once
// SimCore: the simulation component without DDS. It owns the World (physics),
// the Renderer and the ground-truth calculator, and the Simbody arm built from
// the same parsed URDF the driver plans with. It plans nothing: a reset
// generates and settles a seeded scene; a joint trajectory is played on the
// Simbody arm (prescribed motion) and the tool's path through the pile drives
// the kinematic tool in the World (only the tool touches objects; the arm
// never enters the world or the picture), then the scene re-settles and is
// rendered again.
//
//   SimCore core(SimCoreOptions{});
//   SimFrame f = core.Reset("ep-1", 7, sim::Difficulty::kHard);
//   MotionResult m = core.ExecuteTrajectory(trajectory);   // from the UR driver
//
// Bad input (a trajectory for other joints, non-finite values, joint limits,
// no scene yet) throws std::invalid_argument naming what is wrong; the node
// turns that into an error status, so a bad message never crashes the process.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "components/common/robot/arm_model.h"
#include "components/common/robot/joint_trajectory.h"
#include "simulation/ground_truth/ground_truth.h"
#include "simulation/ground_truth/ground_truth_calculator.h"
#include "simulation/render/renderer.h"
#include "simulation/robot/simbody_arm.h"
#include "simulation/world/world.h"

namespace mqa::sim_node {

struct SimCoreOptions {
  sim::WorldOptions world;
  sim::RendererOptions renderer;
  sim::GroundTruthOptions ground_truth;
  std::string urdf_path;                  // empty: the shipped UR5 (DefaultUr5UrdfPath)
  Eigen::Vector3d p_WB{0.0, -0.52, 0.0};  // robot base in W (m), CONTRIBUTING.md
  double trajectory_sample_dt_s = 0.02;   // FK sampling of a trajectory
  double contact_margin_m = 0.01;         // tip lower than the pile top + this is simulated
};

// One published frame: the settled scene as the camera sees it, and its truth.
struct SimFrame {
  std::string episode_id;
  uint32_t step = 0;
  sim::RenderedFrame frame;
  sim::FrameTruth truth;
  bool settled = false;
  double settle_time_s = 0.0;  // simulated seconds
  double wall_time_s = 0.0;
};

struct MotionResult {
  uint64_t action_id = 0;
  std::vector<int> moved_ids;
  int contact_waypoints = 0;  // tool path samples that reached the pile
  SimFrame after;
};

class SimCore {
 public:
  explicit SimCore(const SimCoreOptions& options);
  ~SimCore();

  SimCore(const SimCore&) = delete;
  SimCore& operator=(const SimCore&) = delete;

  // Generates and settles the scene of (seed, difficulty) and renders it; step 0.
  SimFrame Reset(const std::string& episode_id, uint64_t seed, sim::Difficulty difficulty);

  // Plays the trajectory (joint names must match the arm's, in any order),
  // re-settles, renders; the step becomes trajectory.step (or previous + 1 when 0).
  MotionResult ExecuteTrajectory(const robot::JointTrajectory& trajectory);

  bool has_scene() const { return has_scene_; }
  const std::string& episode_id() const { return episode_id_; }
  uint32_t step() const { return step_; }
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  // Joint positions after the last motion (home before any), rad.
  const Eigen::VectorXd& q() const { return q_; }
  const sim::CameraModel& camera() const { return renderer_->camera(); }
  const sim::World& world() const { return *world_; }

 private:
  SimFrame RenderFrame(bool settled, double settle_time_s, double wall_time_s);
  // The trajectory with its columns in the arm's joint order; throws naming what is wrong.
  robot::JointTrajectory InArmOrder(const robot::JointTrajectory& trajectory) const;

  SimCoreOptions options_;
  std::unique_ptr<sim::World> world_;
  std::unique_ptr<sim::Renderer> renderer_;
  sim::GroundTruthCalculator ground_truth_;
  std::unique_ptr<robot::ArmModel> arm_model_;
  std::unique_ptr<robot::SimbodyArm> arm_;
  std::vector<std::string> joint_names_;
  Eigen::VectorXd q_;
  sim::Silhouettes silhouettes_;  // reused between frames
  bool has_scene_ = false;
  std::string episode_id_;
  uint32_t step_ = 0;
};

}  // namespace mqa::sim_node
