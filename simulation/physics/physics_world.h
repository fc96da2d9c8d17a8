#pragma once
// Simbody physics of a bin of objects: one free body per object, gravity, and a
// SimTK::Force::Custom applying sphere-proxy contact (sphere_contact.h) against the other
// objects, the bin (floor + 4 walls) and a kinematic tool.
//
// Time stepping is a fixed-step semi-explicit (symplectic) Euler done here, with Simbody
// computing the accelerations (realize(Acceleration)): u += dt * udot, then the pose
// follows the new velocity exactly on SE(3). Bodies sleep: a body slower than
// sleep_linear / sleep_angular for sleep_time is frozen (velocity zero, not integrated,
// a static obstacle for the others) until the tool touches it, an awake body hits it
// faster than wake_speed, or WakeAll(). "Settled" means every body sleeps. Settle() always
// terminates (time cap) and says whether it settled.
//
// Model (bodies, proxies, parameters) is fixed at construction; State (poses, velocities,
// sleep flags, time) changes; Save()/Restore() copy the State.

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "components/common/catalogue/object_geometry.h"
#include "components/common/robot/joint_trajectory.h"
#include "simulation/physics/sphere_contact.h"

namespace mqa::sim {

struct PhysicsParams {
  ContactParams contact;
  BinGeometry bin;
  double time_step_s = 1e-3;
  double gravity_m_s2 = 9.81;
  double sleep_linear_m_s = 0.01;
  double sleep_angular_rad_s = 0.2;
  double sleep_time_s = 0.06;
  // Velocity damping (1/s) applied while settling only (not while the tool moves).
  double settle_damping_per_s = 3.0;
  double max_settle_time_s = 6.0;
  double tool_radius_m = 0.01;
  double tool_length_m = 0.3;
};

struct SettleStats {
  bool settled = false;
  double sim_time_s = 0;
  double wall_time_s = 0;
  int64_t steps = 0;
  int awake_bodies = 0;  // at the end
};

// A tool waypoint (components/common/robot/joint_trajectory.h): tip position p_WT (m, in W)
// at time t_s (s). Between waypoints the tip moves linearly; times must increase.
using robot::ToolWaypoint;

struct PhysicsState {
  double time_s = 0;
  std::vector<BodyMotion> motion;
  std::vector<uint8_t> awake;
  std::vector<double> calm_s;
  std::vector<int> contact_count_memory;
};

class PhysicsWorld {
 public:
  // objects must be complete (CompleteGeometry): proxy, mass and inertia > 0.
  PhysicsWorld(const std::vector<ObjectGeometry>& objects, const PhysicsParams& params);
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  int num_bodies() const;
  const PhysicsParams& params() const;
  double time_s() const;

  // Poses of all bodies (X_WO); velocities zero, all awake. Throws std::invalid_argument
  // for a wrong count or a non-finite / non-rigid pose.
  void SetPoses(const std::vector<Eigen::Isometry3d>& X_WO);
  // One body's pose (velocity zero); wakes every body.
  void SetPose(int index, const Eigen::Isometry3d& X_WO);
  std::vector<Eigen::Isometry3d> CalcPoses() const;
  std::vector<BodyMotion> GetMotion() const;

  void WakeAll();
  int CountAwake() const;

  // Steps until every body sleeps or max_time_s of simulated time have passed.
  SettleStats Settle(double max_time_s);
  // Moves the tool along the path (times relative to path.front().t_s), then removes it.
  // Does not settle afterwards. Throws std::invalid_argument for an empty path,
  // non-increasing times or non-finite points.
  SettleStats FollowToolPath(const std::vector<ToolWaypoint>& path);
  // One fixed step.
  void Step(bool settle_damping);

  PhysicsState Save() const;
  // Throws std::invalid_argument for a state of another body count (saved from another world).
  void Restore(const PhysicsState& state);

  // Deepest proxy overlap (m), brute force (tests).
  double CalcMaxPenetration() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Throws std::invalid_argument("<what>: not finite" / "not a rotation") for a bad pose.
void ValidatePose(const Eigen::Isometry3d& X, const std::string& what);

}  // namespace mqa::sim
