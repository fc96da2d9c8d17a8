#include "simulation/physics/physics_world.h"

#include <Simbody.h>

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "components/common/demand.h"

namespace mqa::sim {
namespace {

SimTK::Vec3 ToSim(const Eigen::Vector3d& v) { return SimTK::Vec3(v.x(), v.y(), v.z()); }
Eigen::Vector3d ToEigen(const SimTK::Vec3& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

SimTK::Transform ToSim(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  const Eigen::Quaterniond q(R);
  return SimTK::Transform(SimTK::Rotation(SimTK::Quaternion(q.w(), q.x(), q.y(), q.z())), ToSim(p));
}

Eigen::Matrix3d ToEigen(const SimTK::Rotation& R) {
  Eigen::Matrix3d out;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out(i, j) = R[i][j];
  }
  return out;
}

// Everything the contact force needs, shared between the world and the force element.
// The sleep flags and the tool are read by the force during realize(); they are part of
// this world's state but kept outside the SimTK::State for speed (documented in the header).
struct Shared {
  Shared(std::vector<SphereContactModel::Body> bodies, const PhysicsParams& p)
      : model(std::move(bodies), p.bin, p.contact) {}
  SphereContactModel model;
  const SimTK::SimbodyMatterSubsystem* matter = nullptr;
  std::vector<SimTK::MobilizedBodyIndex> mobods;
  std::vector<BodyMotion> motion;
  std::vector<uint8_t> awake;
  std::vector<BodyWrench> wrench;
  std::vector<uint8_t> wake;
  ToolState tool;
  double dt = 1e-3;
};

class ContactForce : public SimTK::Force::Custom::Implementation {
 public:
  explicit ContactForce(Shared* shared) : shared_(shared) {}
  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>& /*particle_forces*/,
                 SimTK::Vector& /*mobility_forces*/) const override {
    Shared& s = *shared_;
    for (size_t b = 0; b < s.mobods.size(); ++b) {
      const SimTK::MobilizedBody& mob = s.matter->getMobilizedBody(s.mobods[b]);
      const SimTK::Transform& X = mob.getBodyTransform(state);
      const SimTK::SpatialVec& V = mob.getBodyVelocity(state);
      BodyMotion& m = s.motion[b];
      m.R_WO = ToEigen(X.R());
      m.p_WO = ToEigen(X.p());
      m.w_W = ToEigen(V[0]);
      m.v_W = ToEigen(V[1]);
    }
    s.model.Compute(s.motion, s.awake, s.tool, s.dt, &s.wrench, &s.wake);
    for (size_t b = 0; b < s.mobods.size(); ++b) {
      if (!s.awake[b]) continue;
      body_forces[s.mobods[b]] +=
          SimTK::SpatialVec(ToSim(s.wrench[b].torque_W), ToSim(s.wrench[b].force_W));
    }
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  Shared* shared_;
};

std::vector<SphereContactModel::Body> ContactBodies(const std::vector<ObjectGeometry>& objects) {
  std::vector<SphereContactModel::Body> out;
  for (const ObjectGeometry& o : objects) {
    if (o.proxy.empty() || !(o.mass_kg > 0) || !(o.inertia_diag_kgm2.minCoeff() > 0)) {
      throw std::invalid_argument("physics: object " + std::to_string(o.id) +
                                  ": incomplete geometry (proxy, mass, inertia); call "
                                  "CompleteGeometry");
    }
    out.push_back({o.proxy, o.mass_kg, o.inertia_diag_kgm2});
  }
  return out;
}

}  // namespace

void ValidatePose(const Eigen::Isometry3d& X, const std::string& what) {
  if (!X.matrix().allFinite()) throw std::invalid_argument(what + ": not finite");
  const Eigen::Matrix3d R = X.linear();
  if ((R * R.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0) {
    throw std::invalid_argument(what + ": not a rotation");
  }
}

struct PhysicsWorld::Impl {
  Impl(const std::vector<ObjectGeometry>& objects, const PhysicsParams& p)
      : params(p), matter(system), forces(system), shared(ContactBodies(objects), p) {}

  PhysicsParams params;
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter;
  SimTK::GeneralForceSubsystem forces;
  Shared shared;
  SimTK::State state;
  std::vector<double> calm_s;
  std::vector<SimTK::SpatialVec> accel;  // reused per step

  const SimTK::MobilizedBody& Mob(int b) const { return matter.getMobilizedBody(shared.mobods[b]); }
  void SetBody(int b, const Eigen::Matrix3d& R, const Eigen::Vector3d& p, const Eigen::Vector3d& w,
               const Eigen::Vector3d& v) {
    const SimTK::MobilizedBody& mob = Mob(b);
    mob.setQToFitTransform(state, ToSim(R, p));
    mob.setUToFitVelocity(state, SimTK::SpatialVec(ToSim(w), ToSim(v)));
  }
  void ReadMotion(std::vector<BodyMotion>* out) {
    system.realize(state, SimTK::Stage::Velocity);
    out->resize(shared.mobods.size());
    for (size_t b = 0; b < shared.mobods.size(); ++b) {
      const SimTK::Transform& X = Mob(static_cast<int>(b)).getBodyTransform(state);
      const SimTK::SpatialVec& V = Mob(static_cast<int>(b)).getBodyVelocity(state);
      (*out)[b] = BodyMotion{ToEigen(X.R()), ToEigen(X.p()), ToEigen(V[0]), ToEigen(V[1])};
    }
  }
};

PhysicsWorld::PhysicsWorld(const std::vector<ObjectGeometry>& objects, const PhysicsParams& params)
    : impl_(std::make_unique<Impl>(objects, params)) {
  Impl& w = *impl_;
  if (!(params.time_step_s > 0) || params.time_step_s > 0.005) {
    throw std::invalid_argument("physics: time_step_s: must be in (0, 0.005]");
  }
  SimTK::Force::Gravity(w.forces, w.matter, -SimTK::ZAxis, params.gravity_m_s2);
  w.shared.matter = &w.matter;
  w.shared.dt = params.time_step_s;
  w.shared.tool.radius_m = params.tool_radius_m;
  w.shared.tool.length_m = params.tool_length_m;
  for (const ObjectGeometry& o : objects) {
    const SimTK::Body::Rigid body(SimTK::MassProperties(
        o.mass_kg, SimTK::Vec3(0),
        SimTK::Inertia(o.inertia_diag_kgm2.x(), o.inertia_diag_kgm2.y(), o.inertia_diag_kgm2.z())));
    SimTK::MobilizedBody::Free mob(w.matter.Ground(), SimTK::Transform(), body, SimTK::Transform());
    w.shared.mobods.push_back(mob.getMobilizedBodyIndex());
  }
  SimTK::Force::Custom(w.forces, new ContactForce(&w.shared));
  w.state = w.system.realizeTopology();
  w.system.realizeModel(w.state);
  const size_t n = objects.size();
  w.shared.motion.resize(n);
  w.shared.awake.assign(n, 1);
  w.shared.wrench.resize(n);
  w.shared.wake.assign(n, 0);
  w.calm_s.assign(n, 0.0);
  w.accel.resize(n);
}

PhysicsWorld::~PhysicsWorld() = default;

int PhysicsWorld::num_bodies() const { return static_cast<int>(impl_->shared.mobods.size()); }
const PhysicsParams& PhysicsWorld::params() const { return impl_->params; }
double PhysicsWorld::time_s() const { return impl_->state.getTime(); }

void PhysicsWorld::SetPoses(const std::vector<Eigen::Isometry3d>& X_WO) {
  if (static_cast<int>(X_WO.size()) != num_bodies()) {
    throw std::invalid_argument("physics: poses: expected " + std::to_string(num_bodies()) +
                                ", got " + std::to_string(X_WO.size()));
  }
  for (size_t b = 0; b < X_WO.size(); ++b) ValidatePose(X_WO[b], "pose " + std::to_string(b));
  for (size_t b = 0; b < X_WO.size(); ++b) {
    impl_->SetBody(static_cast<int>(b), X_WO[b].linear(), X_WO[b].translation(),
                   Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  }
  impl_->shared.model.ResetCountMemory();
  WakeAll();
}

void PhysicsWorld::SetPose(int index, const Eigen::Isometry3d& X_WO) {
  if (index < 0 || index >= num_bodies()) {
    throw std::invalid_argument("physics: body index " + std::to_string(index) + " out of range");
  }
  ValidatePose(X_WO, "pose " + std::to_string(index));
  impl_->SetBody(index, X_WO.linear(), X_WO.translation(), Eigen::Vector3d::Zero(),
                 Eigen::Vector3d::Zero());
  WakeAll();
}

std::vector<Eigen::Isometry3d> PhysicsWorld::CalcPoses() const {
  impl_->system.realize(impl_->state, SimTK::Stage::Position);
  std::vector<Eigen::Isometry3d> out;
  for (int b = 0; b < num_bodies(); ++b) {
    const SimTK::Transform& X = impl_->Mob(b).getBodyTransform(impl_->state);
    Eigen::Isometry3d e = Eigen::Isometry3d::Identity();
    e.linear() = ToEigen(X.R());
    e.translation() = ToEigen(X.p());
    out.push_back(e);
  }
  return out;
}

std::vector<BodyMotion> PhysicsWorld::GetMotion() const {
  std::vector<BodyMotion> out;
  impl_->ReadMotion(&out);
  return out;
}

void PhysicsWorld::WakeAll() {
  std::fill(impl_->shared.awake.begin(), impl_->shared.awake.end(), 1);
  std::fill(impl_->calm_s.begin(), impl_->calm_s.end(), 0.0);
}

int PhysicsWorld::CountAwake() const {
  int n = 0;
  for (uint8_t a : impl_->shared.awake) n += a;
  return n;
}

void PhysicsWorld::Step(bool settle_damping) {
  Impl& w = *impl_;
  Shared& s = w.shared;
  const double dt = w.params.time_step_s;
  // Sleep flags and the tool live outside the SimTK::State: force a fresh evaluation.
  w.state.invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
  std::fill(s.wake.begin(), s.wake.end(), 0);
  w.system.realize(w.state, SimTK::Stage::Acceleration);  // runs ContactForce (fills s.motion)
  const int n = num_bodies();
  for (int b = 0; b < n; ++b) {
    if (s.awake[b]) w.accel[b] = w.Mob(b).getBodyAcceleration(w.state);
  }
  const double damp = settle_damping ? 1.0 / (1.0 + w.params.settle_damping_per_s * dt) : 1.0;
  for (int b = 0; b < n; ++b) {
    if (!s.awake[b]) continue;
    const BodyMotion& m = s.motion[b];
    const Eigen::Vector3d omega = (m.w_W + dt * ToEigen(w.accel[b][0])) * damp;
    const Eigen::Vector3d v = (m.v_W + dt * ToEigen(w.accel[b][1])) * damp;
    const double angle = omega.norm() * dt;
    Eigen::Matrix3d R = m.R_WO;
    if (angle > 1e-14) {
      R = Eigen::Quaterniond(Eigen::AngleAxisd(angle, omega.normalized()) *
                             Eigen::Quaterniond(m.R_WO))
              .normalized()
              .toRotationMatrix();
    }
    w.SetBody(b, R, m.p_WO + dt * v, omega, v);
    if (v.norm() < w.params.sleep_linear_m_s && omega.norm() < w.params.sleep_angular_rad_s) {
      w.calm_s[b] += dt;
      if (w.calm_s[b] >= w.params.sleep_time_s) {
        s.awake[b] = 0;
        w.SetBody(b, R, m.p_WO + dt * v, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
      }
    } else {
      w.calm_s[b] = 0;
    }
  }
  for (int b = 0; b < n; ++b) {
    if (s.wake[b] && !s.awake[b]) {
      s.awake[b] = 1;
      w.calm_s[b] = 0;
    }
  }
  w.state.updTime() += dt;
}

SettleStats PhysicsWorld::Settle(double max_time_s) {
  const auto start = std::chrono::steady_clock::now();
  SettleStats stats;
  const double t0 = time_s();
  while (CountAwake() > 0 && time_s() - t0 < max_time_s) {
    Step(true);
    ++stats.steps;
  }
  stats.sim_time_s = time_s() - t0;
  stats.awake_bodies = CountAwake();
  stats.settled = stats.awake_bodies == 0;
  stats.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return stats;
}

SettleStats PhysicsWorld::FollowToolPath(const std::vector<ToolWaypoint>& path) {
  if (path.empty()) throw std::invalid_argument("tool path: empty");
  for (size_t i = 0; i < path.size(); ++i) {
    if (!std::isfinite(path[i].t_s) || !path[i].p_WT.allFinite()) {
      throw std::invalid_argument("tool path: waypoint " + std::to_string(i) + ": not finite");
    }
    if (i > 0 && !(path[i].t_s > path[i - 1].t_s)) {
      throw std::invalid_argument("tool path: waypoint " + std::to_string(i) +
                                  ": t_s must increase");
    }
  }
  const auto start = std::chrono::steady_clock::now();
  SettleStats stats;
  Impl& w = *impl_;
  ToolState& tool = w.shared.tool;
  tool.active = true;
  const double dt = w.params.time_step_s;
  const double t0 = time_s();
  const double duration = path.back().t_s - path.front().t_s;
  size_t seg = 0;
  for (double tau = 0; tau <= duration + 1e-12; tau += dt) {
    const double t = path.front().t_s + tau;
    while (seg + 2 < path.size() && t > path[seg + 1].t_s) ++seg;
    if (path.size() == 1) {
      tool.p_WT = path[0].p_WT;
      tool.v_W.setZero();
    } else {
      const ToolWaypoint& a = path[seg];
      const ToolWaypoint& b = path[seg + 1];
      const double f = std::clamp((t - a.t_s) / (b.t_s - a.t_s), 0.0, 1.0);
      tool.p_WT = a.p_WT + f * (b.p_WT - a.p_WT);
      tool.v_W = (b.p_WT - a.p_WT) / (b.t_s - a.t_s);
    }
    Step(false);
    ++stats.steps;
  }
  tool.active = false;
  stats.sim_time_s = time_s() - t0;
  stats.awake_bodies = CountAwake();
  stats.settled = stats.awake_bodies == 0;
  stats.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return stats;
}

PhysicsState PhysicsWorld::Save() const {
  PhysicsState s;
  s.time_s = time_s();
  impl_->ReadMotion(&s.motion);
  s.awake = impl_->shared.awake;
  s.calm_s = impl_->calm_s;
  s.contact_count_memory = impl_->shared.model.count_memory();
  return s;
}

void PhysicsWorld::Restore(const PhysicsState& s) {
  if (static_cast<int>(s.motion.size()) != num_bodies() ||
      static_cast<int>(s.awake.size()) != num_bodies() ||
      static_cast<int>(s.calm_s.size()) != num_bodies()) {
    throw std::invalid_argument("physics: Restore: state of " + std::to_string(s.motion.size()) +
                                " bodies for a world of " + std::to_string(num_bodies()) +
                                " (a state restores only into the world it was saved from)");
  }
  for (int b = 0; b < num_bodies(); ++b) {
    const BodyMotion& m = s.motion[b];
    impl_->SetBody(b, m.R_WO, m.p_WO, m.w_W, m.v_W);
  }
  impl_->shared.awake = s.awake;
  impl_->calm_s = s.calm_s;
  impl_->shared.model.set_count_memory(s.contact_count_memory);
  impl_->state.updTime() = s.time_s;
}

double PhysicsWorld::CalcMaxPenetration() const {
  return impl_->shared.model.CalcMaxPenetration(GetMotion());
}

}  // namespace mqa::sim
