#pragma once
// Contact forces between sphere-cluster proxies, the bin (floor and 4 walls) and a
// kinematic tool (a vertical capsule). Pure Eigen, no Simbody: physics_world.h calls it
// from a SimTK::Force::Custom.
//
// Model, per contact between a proxy sphere and another sphere, a plane or the tool:
//  - normal: linear spring + damper, clamped to push only, with per-contact stiffness
//      k = w0^2 / (N_a w_a + N_b w_b),   d = 2 zeta w0 / (N_a w_a + N_b w_b)
//    where w is a body's inverse effective mass at the contact point along the normal
//    (mass and inertia, lever arm included; 0 for sleeping bodies and the bin) and N the
//    most contacts the body has had in this scene (never decreasing, so that stiffness
//    cannot jump up and pump energy). The sum of k * w over any body's contacts is
//    then at most w0^2: every body's contact frequency is bounded by w0 whatever its
//    mass, proxy resolution or number of neighbours, so a fixed 1 ms step is stable and
//    10 g objects under heavy ones do not make the system stiff;
//  - friction: Coulomb, limited to the force that stops limiter_gain of the sliding in one
//    step (same shares), so sticking needs no tiny regularisation velocity;
//  - rolling resistance: a torque opposing the relative spin, mu_roll * Fn * r, limited
//    likewise, so lines of spheres (pens, cans) do not roll forever.
// Sleeping bodies are static obstacles: only pairs with an awake body are evaluated.
// Broadphase: uniform grid over the bin (cells of one sphere diameter, counting sort),
// rebuilt every call into buffers reused between calls: no allocation after warm-up.
// Walls are half-spaces of unlimited height (nothing can leave the bin).

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdint>
#include <vector>

#include "components/common/catalogue/object_geometry.h"
#include "components/common/setup/setup.h"

namespace mqa::sim {

struct ContactParams {
  double natural_frequency_rad_s = 850.0;  // w0
  double damping_ratio = 0.8;              // zeta
  double friction = 0.5;
  double tool_friction = 0.2;
  double rolling_resistance = 0.15;  // mu_roll (dimensionless, times sphere radius)
  double max_tool_force_n = 60.0;    // per body pair
  double wake_speed_m_s = 0.05;
  // Friction and rolling resistance stop at most this fraction of the sliding / spin in one
  // step (1 = all; < 1 keeps bodies pinned between several partners from chattering).
  double limiter_gain = 0.7;  // an awake body touching a sleeper this fast wakes it
};

struct BinGeometry {
  double half_x_m = setup::kBinInnerHalfM;
  double half_y_m = setup::kBinInnerHalfM;
  double wall_height_m =
      setup::kBinWallHeightM;  // for export and rendering; physics walls are unlimited
};

struct BodyMotion {
  Eigen::Matrix3d R_WO = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_WO = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_W = Eigen::Vector3d::Zero();  // angular velocity (rad/s)
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  // velocity of O (m/s)
};

// The tool: a capsule from the tip p_WT up along +z_W, moving with v_W.
struct ToolState {
  bool active = false;
  Eigen::Vector3d p_WT = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
  double radius_m = 0.01;
  double length_m = 0.3;
};

struct BodyWrench {
  Eigen::Vector3d torque_W = Eigen::Vector3d::Zero();  // about O
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero();
};

class SphereContactModel {
 public:
  struct Body {
    std::vector<ProxySphere> proxy;
    double mass_kg = 1.0;
    Eigen::Vector3d inertia_diag_kgm2 = Eigen::Vector3d::Ones();
  };

  SphereContactModel(std::vector<Body> bodies, const BinGeometry& bin, const ContactParams& params);

  int num_bodies() const { return static_cast<int>(bodies_.size()); }
  const ContactParams& params() const { return params_; }

  // Contact wrenches on every body (zero for sleeping bodies) for time step dt_s.
  // wake[b] is set to 1 for a sleeping body that the tool touches or that an awake body
  // hits faster than wake_speed. tool_touched[b] is set to 1 for any body touching the tool.
  void Compute(const std::vector<BodyMotion>& motion, const std::vector<uint8_t>& awake,
               const ToolState& tool, double dt_s, std::vector<BodyWrench>* wrench,
               std::vector<uint8_t>* wake);

  // The contact-count memory (part of the physics state; see the .cc). Reset for a new
  // scene, saved and restored with the bodies' motion.
  const std::vector<int>& count_memory() const { return count_max_; }
  void set_count_memory(const std::vector<int>& counts) { count_max_ = counts; }
  void ResetCountMemory() { std::fill(count_max_.begin(), count_max_.end(), 1); }

  // Deepest overlap (m) between proxy spheres of different bodies, and of a sphere into
  // the floor or a wall. Brute force, for tests.
  double CalcMaxPenetration(const std::vector<BodyMotion>& motion) const;

 private:
  struct Contact {
    int a = 0;            // sphere on an awake body
    int b = -1;           // other sphere, or -1 - plane index (0 floor, 1..4 walls), or kTool
    int slot = 0;         // pair-count slot
    Eigen::Vector3d n_W;  // unit normal pushing a's body
    double depth = 0;
  };
  static constexpr int kTool = -100;

  void UpdateSpheres(const std::vector<BodyMotion>& motion);
  void BuildGrid();
  int CellOf(const Eigen::Vector3d& p, int* ix, int* iy, int* iz) const;
  double InverseMass(int body, const Eigen::Vector3d& r_W, const Eigen::Vector3d& dir_W,
                     const std::vector<BodyMotion>& motion) const;

  std::vector<Body> bodies_;
  BinGeometry bin_;
  ContactParams params_;
  // Spheres, flattened.
  std::vector<int> sphere_body_;
  std::vector<Eigen::Vector3d> sphere_p_O_;
  std::vector<double> sphere_r_;
  std::vector<Eigen::Vector3d> sphere_p_W_;
  double max_r_ = 0;
  // Grid.
  double cell_ = 0;
  int nx_ = 1, ny_ = 1, nz_ = 1;
  double z_max_ = 0.8;
  std::vector<int> cell_of_;
  std::vector<int> cell_start_;
  std::vector<int> sorted_;
  // Reused per call.
  std::vector<Contact> contacts_;
  std::vector<int> body_count_;  // contacts per body this call
  std::vector<int> count_max_;   // most contacts per body seen (state)
};

}  // namespace mqa::sim
