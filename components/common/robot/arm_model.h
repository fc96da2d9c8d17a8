#pragma once
// ArmModel: an immutable serial arm (base -> tool) parsed from a URDF with urdfdom.
//
// Frames: B is the URDF root link (the arm base), L_i the child link of moving joint i
// (its frame is the joint frame, rotated by q_i about axis_J), T the tool frame (the
// URDF leaf link, e.g. "tool_tip"). Fixed joints are folded away: their transforms are
// merged into the next moving joint's X_PJ (or into X_LT after the last one) and their
// links' inertias are lumped into the moving body they are welded to.
//
// Errors (std::runtime_error, message names the file and the problem): missing or
// unreadable file, malformed XML / URDF (e.g. truncated), a tree that branches (not a
// serial chain), unsupported joint types (prismatic, planar, floating), a chain with no
// moving joint, or joint limits with lower > upper.

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace mqa::robot {

enum class JointType { kRevolute, kContinuous };

// Mass properties of one rigid body, in its own frame.
struct BodyInertia {
  double mass_kg = 0.0;
  Eigen::Vector3d p_com_m = Eigen::Vector3d::Zero();     // centre of mass in the body frame
  Eigen::Matrix3d I_com_kgm2 = Eigen::Matrix3d::Zero();  // inertia about the com, body axes
};

struct ArmJoint {
  std::string name;
  std::string parent_link;  // the moving body (or base) this joint hangs from
  std::string child_link;   // the URDF link the joint moves
  JointType type = JointType::kRevolute;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  // joint frame in the parent body frame
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitZ();       // unit axis in the joint frame
  double lower_rad = 0.0;  // -inf/+inf style limits are stored as +-1e9 for continuous joints
  double upper_rad = 0.0;
  double max_velocity_rad_s = 0.0;  // 0 when the URDF gives none
  double max_effort_nm = 0.0;
  BodyInertia child_inertia;  // the child body, with every link welded to it by fixed joints
};

class ArmModel {
 public:
  // Throws std::runtime_error (see the header comment).
  static ArmModel FromUrdfFile(const std::string& path);
  // `source` names the text in error messages (e.g. a file name).
  static ArmModel FromUrdfString(const std::string& xml, const std::string& source = "<string>");

  const std::string& name() const { return name_; }
  const std::string& base_link() const { return base_link_; }
  const std::string& tool_link() const { return tool_link_; }
  int num_joints() const { return static_cast<int>(joints_.size()); }
  const std::vector<ArmJoint>& joints() const { return joints_; }
  const ArmJoint& joint(int i) const { return joints_.at(static_cast<size_t>(i)); }
  std::vector<std::string> joint_names() const;
  // The tool frame in the last moving body's frame.
  const Eigen::Isometry3d& X_LT() const { return X_LT_; }
  // The base body (welded to the world), with fixed children lumped in.
  const BodyInertia& base_inertia() const { return base_inertia_; }

  bool WithinLimits(const Eigen::VectorXd& q, double tolerance_rad = 1e-9) const;

  // Forward kinematics: X_BT(q), and every moving body's pose X_BL_i (size num_joints()).
  Eigen::Isometry3d CalcToolPose(const Eigen::VectorXd& q) const;
  void CalcBodyPoses(const Eigen::VectorXd& q, std::vector<Eigen::Isometry3d>* X_BL) const;

 private:
  ArmModel() = default;
  std::string name_;
  std::string base_link_;
  std::string tool_link_;
  std::vector<ArmJoint> joints_;
  Eigen::Isometry3d X_LT_ = Eigen::Isometry3d::Identity();
  BodyInertia base_inertia_;
};

// The UR5 + push tool model shipped in simulation/models/ur5.urdf. Finds the file via
// $MQA_SOURCE_DIR, then the source directory compiled in. Throws if missing.
std::string DefaultUr5UrdfPath();

}  // namespace mqa::robot
