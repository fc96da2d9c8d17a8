#include "components/common/robot/kinematics.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mqa::robot {
namespace {

// Fixed-size, zero-padded beyond num_joints(): no allocation in the solver loop.
using Vec = Eigen::Matrix<double, Kinematics::kMaxJoints, 1>;
using Jac5 = Eigen::Matrix<double, 5, Kinematics::kMaxJoints>;

// Poses of every joint frame (after motion) and the tool, in W, without allocation.
struct Fk {
  Eigen::Isometry3d X_WL[Kinematics::kMaxJoints];
  Eigen::Vector3d axis_W[Kinematics::kMaxJoints];
  Eigen::Isometry3d X_WT;
};

void ComputeFk(const ArmModel& model, const Eigen::Isometry3d& X_WB, const double* q, Fk* fk) {
  Eigen::Isometry3d X = X_WB;
  for (int i = 0; i < model.num_joints(); ++i) {
    const ArmJoint& j = model.joints()[i];
    X = X * j.X_PJ;
    fk->axis_W[i] = X.linear() * j.axis_J;
    Eigen::Isometry3d R = Eigen::Isometry3d::Identity();
    R.linear() = Eigen::AngleAxisd(q[i], j.axis_J).toRotationMatrix();
    X = X * R;
    fk->X_WL[i] = X;
  }
  fk->X_WT = X * model.X_LT();
}

std::string Fmt(const Eigen::Vector3d& p) {
  std::ostringstream os;
  os.precision(4);
  os << "(" << p.x() << ", " << p.y() << ", " << p.z() << ") m";
  return os.str();
}

}  // namespace

const char* ToString(IkStatus status) {
  switch (status) {
    case IkStatus::kOk:
      return "ok";
    case IkStatus::kUnreachable:
      return "unreachable";
    case IkStatus::kJointLimit:
      return "joint limit";
    case IkStatus::kWrongBranch:
      return "wrong elbow branch";
    case IkStatus::kInvalidInput:
      return "invalid input";
  }
  return "?";
}

Kinematics::Kinematics(ArmModel model, const Eigen::Isometry3d& X_WB)
    : model_(std::move(model)), X_WB_(X_WB) {
  if (model_.num_joints() > kMaxJoints) {
    throw std::invalid_argument("Kinematics: model has " + std::to_string(model_.num_joints()) +
                                " joints, at most " + std::to_string(kMaxJoints));
  }
}

Eigen::Isometry3d Kinematics::CalcToolPose(const Eigen::VectorXd& q) const {
  if (q.size() != num_joints()) throw std::invalid_argument("Kinematics: q has the wrong size");
  Fk fk;
  ComputeFk(model_, X_WB_, q.data(), &fk);
  return fk.X_WT;
}

Eigen::MatrixXd Kinematics::CalcToolJacobian(const Eigen::VectorXd& q) const {
  if (q.size() != num_joints()) throw std::invalid_argument("Kinematics: q has the wrong size");
  Fk fk;
  ComputeFk(model_, X_WB_, q.data(), &fk);
  Eigen::MatrixXd J(6, num_joints());
  for (int i = 0; i < num_joints(); ++i) {
    const Eigen::Vector3d& a = fk.axis_W[i];
    J.block<3, 1>(0, i) = a.cross(fk.X_WT.translation() - fk.X_WL[i].translation());
    J.block<3, 1>(3, i) = a;
  }
  return J;
}

std::vector<Eigen::Vector3d> Kinematics::CalcJointOrigins(const Eigen::VectorXd& q) const {
  if (q.size() != num_joints()) throw std::invalid_argument("Kinematics: q has the wrong size");
  Fk fk;
  ComputeFk(model_, X_WB_, q.data(), &fk);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < num_joints(); ++i) out.push_back(fk.X_WL[i].translation());
  out.push_back(fk.X_WT.translation());
  return out;
}

bool Kinematics::IsElbowUp(const Eigen::VectorXd& q) const {
  if (num_joints() < 4) return true;
  Fk fk;
  ComputeFk(model_, X_WB_, q.data(), &fk);
  const Eigen::Vector3d s = fk.X_WL[1].translation();
  const Eigen::Vector3d e = fk.X_WL[2].translation();
  const Eigen::Vector3d w = fk.X_WL[3].translation();
  // Height of the elbow above the shoulder-wrist segment at the elbow's horizontal position.
  const Eigen::Vector3d sw = w - s;
  const double horizontal = sw.head<2>().norm();
  const double t =
      horizontal > 1e-9 ? (e - s).head<2>().dot(sw.head<2>()) / (horizontal * horizontal) : 0.5;
  const double line_z = s.z() + t * sw.z();
  return e.z() > line_z;
}

IkResult Kinematics::SolveToolDown(const Eigen::Vector3d& p_WT, const Eigen::VectorXd& q_seed,
                                   const IkOptions& options) const {
  IkResult result;
  const int n = num_joints();
  if (q_seed.size() != n || !q_seed.allFinite() || !p_WT.allFinite()) {
    result.status = IkStatus::kInvalidInput;
    result.q = q_seed;
    result.reason = !p_WT.allFinite() ? "IK target is not finite"
                                      : "IK seed is not finite or has the wrong size";
    return result;
  }
  const Eigen::Vector3d down(0, 0, -1);
  Vec q = Vec::Zero();
  q.head(n) = q_seed;
  for (int i = 0; i < n; ++i) {
    q[i] = std::clamp(q[i], model_.joint(i).lower_rad, model_.joint(i).upper_rad);
  }
  Fk fk;
  Jac5 J = Jac5::Zero();
  Eigen::Matrix<double, 5, 1> e;
  double best_err = 1e300;
  int stall = 0;
  bool clamped_last = false;
  int it = 0;
  for (;; ++it) {
    ComputeFk(model_, X_WB_, q.data(), &fk);
    const Eigen::Vector3d p = fk.X_WT.translation();
    const Eigen::Vector3d zT = fk.X_WT.linear().col(2);
    const Eigen::Vector3d u1 = fk.X_WT.linear().col(0);
    const Eigen::Vector3d u2 = fk.X_WT.linear().col(1);
    Eigen::Vector3d rot = zT.cross(down);
    const double cosang = std::clamp(zT.dot(down), -1.0, 1.0);
    const double ang = std::acos(cosang);
    if (rot.norm() > 1e-12) {
      rot *= ang / rot.norm();  // rotation vector of the axis error
    } else if (cosang < 0.0) {
      rot = u1 * ang;  // pointing straight up: turn about any perpendicular axis
    }
    e.head<3>() = p_WT - p;
    e[3] = u1.dot(rot);
    e[4] = u2.dot(rot);
    result.position_error_m = e.head<3>().norm();
    result.axis_error_rad = ang;
    if (result.position_error_m < options.position_tolerance_m &&
        result.axis_error_rad < options.axis_tolerance_rad) {
      break;
    }
    if (it >= options.max_iterations) break;
    const double err = result.position_error_m + 0.1 * result.axis_error_rad;
    if (err < best_err * (1.0 - 1e-6)) {
      best_err = err;
      stall = 0;
    } else if (++stall >= 8) {
      break;  // no progress: out of reach or pinned at a limit
    }
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d& a = fk.axis_W[i];
      J.block<3, 1>(0, i) = a.cross(p - fk.X_WL[i].translation());
      J(3, i) = u1.dot(a);
      J(4, i) = u2.dot(a);
    }
    Eigen::Matrix<double, 5, 5> A = J * J.transpose();
    A.diagonal().array() += options.damping * options.damping;
    const Eigen::Matrix<double, 5, 1> y = A.ldlt().solve(e);
    Vec dq = J.transpose() * y;
    const double m = dq.cwiseAbs().maxCoeff();
    if (m > options.max_step_rad) dq *= options.max_step_rad / m;
    q += dq;
    clamped_last = false;
    for (int i = 0; i < n; ++i) {
      const double lo = model_.joint(i).lower_rad, hi = model_.joint(i).upper_rad;
      if (q[i] < lo || q[i] > hi) {
        q[i] = std::clamp(q[i], lo, hi);
        clamped_last = true;
      }
    }
  }
  result.iterations = it;
  result.q = q.head(n);
  const bool converged = result.position_error_m < options.position_tolerance_m &&
                         result.axis_error_rad < options.axis_tolerance_rad;
  if (!converged) {
    std::ostringstream os;
    os.precision(3);
    os << "tool-down pose at " << Fmt(p_WT) << " not reached: residual " << result.position_error_m
       << " m, " << result.axis_error_rad << " rad after " << it << " iterations";
    if (clamped_last) {
      result.status = IkStatus::kJointLimit;
      os << " (pinned at a joint limit)";
    } else {
      result.status = IkStatus::kUnreachable;
      const double dist = (p_WT - X_WB_.translation()).norm();
      os << " (" << dist << " m from the arm base)";
    }
    result.reason = os.str();
    return result;
  }
  if (options.require_elbow_up && !IsElbowUp(result.q)) {
    result.status = IkStatus::kWrongBranch;
    result.reason = "tool-down pose at " + Fmt(p_WT) + " found only elbow-down from this seed";
    return result;
  }
  result.status = IkStatus::kOk;
  return result;
}

IkPathResult Kinematics::SolveToolDownPath(const std::vector<Eigen::Vector3d>& p_WT,
                                           const Eigen::VectorXd& q_seed, const IkOptions& options,
                                           double max_joint_jump_rad) const {
  IkPathResult out;
  out.q.reserve(p_WT.size());
  Eigen::VectorXd seed = q_seed;
  for (size_t k = 0; k < p_WT.size(); ++k) {
    IkResult r = SolveToolDown(p_WT[k], seed, options);
    if (!r.ok()) {
      out.status = r.status;
      out.failed_index = static_cast<int>(k);
      out.reason = "path point " + std::to_string(k) + ": " + r.reason;
      return out;
    }
    if (k > 0) {
      const double jump = (r.q - out.q.back()).cwiseAbs().maxCoeff();
      if (jump > max_joint_jump_rad) {
        out.status = IkStatus::kUnreachable;
        out.failed_index = static_cast<int>(k);
        out.reason = "path point " + std::to_string(k) + ": joint jump of " + std::to_string(jump) +
                     " rad (near a singularity)";
        return out;
      }
    }
    seed = r.q;
    out.q.push_back(std::move(r.q));
  }
  out.status = IkStatus::kOk;
  return out;
}

}  // namespace mqa::robot
