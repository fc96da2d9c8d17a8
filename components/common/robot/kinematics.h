#pragma once
// Kinematics of an ArmModel placed in the world: forward kinematics, the tool Jacobian
// and damped-least-squares IK for a tool that points straight down (-z_W) with the
// rotation about the tool axis left free.
//
// IK never approximates silently: a target it cannot reach to tolerance, or only reaches
// outside the joint limits or on the other elbow branch, comes back with a non-ok status and
// a reason. Joint limits are enforced at every iteration (the iterate is clamped), so an ok
// result is within limits. Warm start: pass the previous solution as the seed; the solver
// moves the least-norm way from it, so a path of close targets gives a continuous joint path
// on the seed's branch (the tool-axis joint stays where the seed has it).

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "components/common/robot/arm_model.h"

namespace mqa::robot {

struct IkOptions {
  double position_tolerance_m = 1e-5;
  double axis_tolerance_rad = 1e-4;  // angle between the tool z axis and -z_W
  int max_iterations = 100;
  double damping = 1e-3;       // lambda of DLS (m / rad scale)
  double max_step_rad = 0.35;  // largest joint change per iteration
  // Require the elbow above the shoulder-wrist line (UR elbow-up); ignored for arms with fewer
  // than 4 joints.
  bool require_elbow_up = true;
};

enum class IkStatus {
  kOk = 0,
  kUnreachable,   // no tool-down pose at the target within tolerance (out of reach, or stuck)
  kJointLimit,    // reachable only by leaving the joint limits
  kWrongBranch,   // converged, but elbow-down
  kInvalidInput,  // NaN / wrong-sized seed or target
};
const char* ToString(IkStatus status);

struct IkResult {
  IkStatus status = IkStatus::kInvalidInput;
  Eigen::VectorXd q;  // the solution (ok), else the last iterate
  double position_error_m = 0.0;
  double axis_error_rad = 0.0;
  int iterations = 0;
  std::string reason;  // empty when ok
  bool ok() const { return status == IkStatus::kOk; }
};

// A tool-down Cartesian path solved point by point with warm starts.
struct IkPathResult {
  IkStatus status = IkStatus::kInvalidInput;
  std::vector<Eigen::VectorXd> q;  // one per target (only the solved prefix on failure)
  int failed_index = -1;           // first target that failed, -1 when ok
  std::string reason;
  bool ok() const { return status == IkStatus::kOk; }
};

class Kinematics {
 public:
  static constexpr int kMaxJoints = 8;

  // Throws std::invalid_argument for a model with more than kMaxJoints joints.
  Kinematics(ArmModel model, const Eigen::Isometry3d& X_WB);

  const ArmModel& model() const { return model_; }
  const Eigen::Isometry3d& X_WB() const { return X_WB_; }
  int num_joints() const { return model_.num_joints(); }

  // X_WT(q).
  Eigen::Isometry3d CalcToolPose(const Eigen::VectorXd& q) const;
  // Geometric Jacobian of the tool frame in W: rows 0..2 linear velocity of the tool origin,
  // rows 3..5 angular velocity; one column per joint.
  Eigen::MatrixXd CalcToolJacobian(const Eigen::VectorXd& q) const;
  // Origins of the moving bodies in W (size num_joints()) and the tool origin last.
  std::vector<Eigen::Vector3d> CalcJointOrigins(const Eigen::VectorXd& q) const;
  // Elbow above the line shoulder (joint 1 origin) -> wrist (joint 3 origin) in z_W.
  bool IsElbowUp(const Eigen::VectorXd& q) const;

  // Tool origin at p_WT, tool z axis along -z_W, from q_seed.
  IkResult SolveToolDown(const Eigen::Vector3d& p_WT, const Eigen::VectorXd& q_seed,
                         const IkOptions& options = {}) const;
  // Each target from the previous solution; additionally fails (kUnreachable) when two
  // consecutive solutions differ by more than max_joint_jump_rad on any joint.
  IkPathResult SolveToolDownPath(const std::vector<Eigen::Vector3d>& p_WT,
                                 const Eigen::VectorXd& q_seed, const IkOptions& options = {},
                                 double max_joint_jump_rad = 0.5) const;

 private:
  ArmModel model_;
  Eigen::Isometry3d X_WB_;
};

}  // namespace mqa::robot
