#include "components/common/robot/arm_model.h"

#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "components/common/config/deploy_path.h"

namespace mqa::robot {
namespace {

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  double qx = 0, qy = 0, qz = 0, qw = 1;
  pose.rotation.getQuaternion(qx, qy, qz, qw);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

// Mass properties of a URDF link, expressed in frame A where X_AL is the link's pose in A.
BodyInertia LinkInertiaIn(const urdf::Link& link, const Eigen::Isometry3d& X_AL) {
  BodyInertia out;
  if (!link.inertial) return out;
  const urdf::Inertial& in = *link.inertial;
  Eigen::Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  const Eigen::Isometry3d X_AC = X_AL * ToIsometry(in.origin);
  out.mass_kg = in.mass;
  out.p_com_m = X_AC.translation();
  out.I_com_kgm2 = X_AC.linear() * I * X_AC.linear().transpose();
  return out;
}

// Lumps b into a (both in the same frame), parallel-axis theorem.
void Lump(BodyInertia* a, const BodyInertia& b) {
  const double m = a->mass_kg + b.mass_kg;
  if (m <= 0.0) return;
  const Eigen::Vector3d c = (a->mass_kg * a->p_com_m + b.mass_kg * b.p_com_m) / m;
  auto shift = [&c](const BodyInertia& x) {
    const Eigen::Vector3d d = x.p_com_m - c;
    return Eigen::Matrix3d(x.I_com_kgm2 +
                           x.mass_kg *
                               (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
  };
  a->I_com_kgm2 = shift(*a) + shift(b);
  a->p_com_m = c;
  a->mass_kg = m;
}

Eigen::Isometry3d JointMotion(const ArmJoint& j, double q) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(q, j.axis_J).toRotationMatrix();
  return X;
}

}  // namespace

ArmModel ArmModel::FromUrdfFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::runtime_error("ArmModel: cannot open URDF file '" + path + "'" +
                             (std::filesystem::exists(path) ? " (unreadable)" : " (no such file)"));
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return FromUrdfString(ss.str(), path);
}

ArmModel ArmModel::FromUrdfString(const std::string& xml, const std::string& source) {
  const std::string where = "ArmModel: URDF '" + source + "': ";
  if (xml.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw std::runtime_error(where + "empty document");
  }
  urdf::ModelInterfaceSharedPtr urdf_model = urdf::parseURDF(xml);
  if (!urdf_model) {
    throw std::runtime_error(where +
                             "malformed XML or URDF (truncated file, unclosed tag, missing "
                             "<robot>, or a joint naming an unknown link); urdfdom's message "
                             "is on stderr");
  }
  urdf::LinkConstSharedPtr root = urdf_model->getRoot();
  if (!root) throw std::runtime_error(where + "no root link");

  ArmModel model;
  model.name_ = urdf_model->getName();
  model.base_link_ = root->name;

  // Walk the chain from the root; every link must have at most one child joint.
  urdf::LinkConstSharedPtr link = root;
  Eigen::Isometry3d X_BodyLink = Eigen::Isometry3d::Identity();  // current link in its body
  BodyInertia* body = &model.base_inertia_;
  std::string body_name = root->name;
  Lump(body, LinkInertiaIn(*link, X_BodyLink));
  while (!link->child_joints.empty()) {
    if (link->child_joints.size() > 1) {
      std::string names;
      for (const auto& j : link->child_joints) names += (names.empty() ? "" : ", ") + j->name;
      throw std::runtime_error(where + "not a serial chain: link '" + link->name + "' has " +
                               std::to_string(link->child_joints.size()) + " child joints (" +
                               names + ")");
    }
    const urdf::JointSharedPtr& uj = link->child_joints.front();
    urdf::LinkConstSharedPtr child = urdf_model->getLink(uj->child_link_name);
    if (!child) throw std::runtime_error(where + "joint '" + uj->name + "' has no child link");
    const Eigen::Isometry3d X_LJ = ToIsometry(uj->parent_to_joint_origin_transform);
    switch (uj->type) {
      case urdf::Joint::FIXED:
        X_BodyLink = X_BodyLink * X_LJ;
        Lump(body, LinkInertiaIn(*child, X_BodyLink));
        break;
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS: {
        ArmJoint j;
        j.name = uj->name;
        j.parent_link = body_name;
        j.child_link = child->name;
        j.X_PJ = X_BodyLink * X_LJ;
        const Eigen::Vector3d axis(uj->axis.x, uj->axis.y, uj->axis.z);
        if (!(axis.norm() > 1e-9)) {
          throw std::runtime_error(where + "joint '" + uj->name + "' has a zero axis");
        }
        j.axis_J = axis.normalized();
        if (uj->type == urdf::Joint::CONTINUOUS) {
          j.type = JointType::kContinuous;
          j.lower_rad = -1e9;
          j.upper_rad = 1e9;
        } else {
          j.type = JointType::kRevolute;
          if (!uj->limits) {
            throw std::runtime_error(where + "revolute joint '" + uj->name + "' has no <limit>");
          }
          j.lower_rad = uj->limits->lower;
          j.upper_rad = uj->limits->upper;
          if (!(j.lower_rad <= j.upper_rad)) {
            throw std::runtime_error(where + "joint '" + uj->name + "' has lower limit > upper");
          }
        }
        if (uj->limits) {
          j.max_velocity_rad_s = uj->limits->velocity;
          j.max_effort_nm = uj->limits->effort;
        }
        j.child_inertia = LinkInertiaIn(*child, Eigen::Isometry3d::Identity());
        model.joints_.push_back(std::move(j));
        body = &model.joints_.back().child_inertia;
        body_name = child->name;
        X_BodyLink = Eigen::Isometry3d::Identity();
        break;
      }
      default:
        throw std::runtime_error(where + "joint '" + uj->name +
                                 "' has an unsupported type (only revolute, continuous and "
                                 "fixed joints are supported)");
    }
    link = child;
  }
  if (model.joints_.empty()) throw std::runtime_error(where + "the chain has no moving joint");
  model.tool_link_ = link->name;
  model.X_LT_ = X_BodyLink;
  return model;
}

std::vector<std::string> ArmModel::joint_names() const {
  std::vector<std::string> names;
  names.reserve(joints_.size());
  for (const auto& j : joints_) names.push_back(j.name);
  return names;
}

bool ArmModel::WithinLimits(const Eigen::VectorXd& q, double tolerance_rad) const {
  if (q.size() != num_joints()) return false;
  for (int i = 0; i < num_joints(); ++i) {
    if (!std::isfinite(q[i])) return false;
    if (q[i] < joints_[i].lower_rad - tolerance_rad) return false;
    if (q[i] > joints_[i].upper_rad + tolerance_rad) return false;
  }
  return true;
}

Eigen::Isometry3d ArmModel::CalcToolPose(const Eigen::VectorXd& q) const {
  if (q.size() != num_joints()) throw std::invalid_argument("ArmModel::CalcToolPose: q size");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int i = 0; i < num_joints(); ++i) X = X * joints_[i].X_PJ * JointMotion(joints_[i], q[i]);
  return X * X_LT_;
}

void ArmModel::CalcBodyPoses(const Eigen::VectorXd& q, std::vector<Eigen::Isometry3d>* X_BL) const {
  if (q.size() != num_joints()) throw std::invalid_argument("ArmModel::CalcBodyPoses: q size");
  X_BL->resize(joints_.size());
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int i = 0; i < num_joints(); ++i) {
    X = X * joints_[i].X_PJ * JointMotion(joints_[i], q[i]);
    (*X_BL)[i] = X;
  }
}

std::string DefaultUr5UrdfPath() {
  const std::string path = SourcePath("simulation/models/ur5.urdf");
  if (!std::filesystem::exists(path)) {
    throw std::runtime_error("DefaultUr5UrdfPath: " + path +
                             " not found (set MQA_SOURCE_DIR to the repository root)");
  }
  return path;
}

}  // namespace mqa::robot
