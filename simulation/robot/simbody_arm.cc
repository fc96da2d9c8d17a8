#include "simulation/robot/simbody_arm.h"

#include <Simbody.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace mqa::robot {
namespace {

SimTK::Transform ToSimTK(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  const SimTK::Rotation R(SimTK::Quaternion(q.w(), q.x(), q.y(), q.z()));
  const Eigen::Vector3d p = X.translation();
  return SimTK::Transform(R, SimTK::Vec3(p.x(), p.y(), p.z()));
}

Eigen::Isometry3d ToEigen(const SimTK::Transform& X) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.linear()(r, c) = X.R()[r][c];
    out.translation()[r] = X.p()[r];
  }
  return out;
}

SimTK::Body::Rigid ToBody(const BodyInertia& in) {
  const double mass = std::max(in.mass_kg, 1e-3);
  const SimTK::Vec3 com(in.p_com_m.x(), in.p_com_m.y(), in.p_com_m.z());
  const Eigen::Matrix3d& I = in.I_com_kgm2;
  SimTK::Inertia I_com(SimTK::Vec3(1e-6));  // massless frames: a tiny physical inertia
  if (in.mass_kg >= 1e-3 && I.trace() > 0.0) {
    I_com = SimTK::Inertia(SimTK::SymMat33(I(0, 0), I(1, 0), I(1, 1), I(2, 0), I(2, 1), I(2, 2)));
  }
  return SimTK::Body::Rigid(SimTK::MassProperties(mass, com, I_com.shiftFromMassCenter(com, mass)));
}

}  // namespace

struct SimbodyArm::Impl {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  std::vector<SimTK::MobilizedBody> bodies;  // moving bodies, joint order
  SimTK::MobilizedBody base;
  SimTK::Transform X_LT;
  SimTK::State state;
};

SimbodyArm::SimbodyArm(const ArmModel& model, const Eigen::Isometry3d& X_WB)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.X_LT = ToSimTK(model.X_LT());
  m.base = SimTK::MobilizedBody::Weld(m.matter.updGround(), ToSimTK(X_WB),
                                      ToBody(model.base_inertia()), SimTK::Transform());
  SimTK::MobilizedBody parent = m.base;
  for (const ArmJoint& j : model.joints()) {
    // A Pin turns about the common z of F and M: align z with the joint axis.
    const SimTK::Rotation R_JF(SimTK::UnitVec3(j.axis_J.x(), j.axis_J.y(), j.axis_J.z()),
                               SimTK::ZAxis);
    const SimTK::Transform X_JF(R_JF, SimTK::Vec3(0));
    SimTK::MobilizedBody::Pin pin(parent, ToSimTK(j.X_PJ) * X_JF, ToBody(j.child_inertia), X_JF);
    m.bodies.push_back(pin);
    parent = pin;
  }
  m.system.setUseUniformBackground(true);
  m.state = m.system.realizeTopology();
  m.system.realizeModel(m.state);
  m.system.realize(m.state, SimTK::Stage::Velocity);
}

SimbodyArm::~SimbodyArm() = default;

int SimbodyArm::num_joints() const { return static_cast<int>(impl_->bodies.size()); }
int SimbodyArm::num_bodies() const { return impl_->matter.getNumBodies() - 1; }

void SimbodyArm::SetJointPositions(const Eigen::VectorXd& q) {
  if (q.size() != num_joints() || !q.allFinite()) {
    throw std::invalid_argument("SimbodyArm::SetJointPositions: q must be finite, size " +
                                std::to_string(num_joints()));
  }
  for (int i = 0; i < num_joints(); ++i) impl_->bodies[i].setOneQ(impl_->state, 0, q[i]);
  impl_->system.realize(impl_->state, SimTK::Stage::Velocity);
}

void SimbodyArm::SetJointVelocities(const Eigen::VectorXd& v) {
  if (v.size() != num_joints() || !v.allFinite()) {
    throw std::invalid_argument("SimbodyArm::SetJointVelocities: v must be finite, size " +
                                std::to_string(num_joints()));
  }
  for (int i = 0; i < num_joints(); ++i) impl_->bodies[i].setOneU(impl_->state, 0, v[i]);
  impl_->system.realize(impl_->state, SimTK::Stage::Velocity);
}

Eigen::VectorXd SimbodyArm::GetJointPositions() const {
  Eigen::VectorXd q(num_joints());
  for (int i = 0; i < num_joints(); ++i) q[i] = impl_->bodies[i].getOneQ(impl_->state, 0);
  return q;
}

Eigen::Isometry3d SimbodyArm::CalcToolPose() const {
  return ToEigen(impl_->bodies.back().getBodyTransform(impl_->state) * impl_->X_LT);
}

Eigen::Isometry3d SimbodyArm::CalcBodyPose(int i) const {
  return ToEigen(impl_->bodies.at(static_cast<size_t>(i)).getBodyTransform(impl_->state));
}

Eigen::Matrix<double, 6, 1> SimbodyArm::CalcToolVelocity() const {
  const SimTK::MobilizedBody& b = impl_->bodies.back();
  const SimTK::SpatialVec& V = b.getBodyVelocity(impl_->state);
  const SimTK::Vec3 v = b.findStationVelocityInGround(impl_->state, impl_->X_LT.p());
  Eigen::Matrix<double, 6, 1> out;
  for (int r = 0; r < 3; ++r) {
    out[r] = V[0][r];
    out[3 + r] = v[r];
  }
  return out;
}

double SimbodyArm::CalcTotalMass() const {
  double m = impl_->base.getBodyMass(impl_->state);
  for (const auto& b : impl_->bodies) m += b.getBodyMass(impl_->state);
  return m;
}

}  // namespace mqa::robot
