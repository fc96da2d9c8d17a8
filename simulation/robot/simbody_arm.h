#pragma once
// SimbodyArm: an ArmModel built into a Simbody multibody (one Pin mobilizer per joint, its
// axis aligned with the URDF axis, masses and inertias from the URDF), welded to Ground at
// X_WB. The simulation uses it with prescribed motion: it sets the joint positions (and
// velocities) from a joint trajectory and reads the tool and link poses; it plans nothing and
// never integrates the arm's dynamics.
//
// The Simbody types stay in the .cc: Simbody 3.7's headers do not compile as C++20 with
// g++ 12 (ambiguous reversed operator== on its index types), so that file alone is built as
// C++17 and this header is plain C++20.

#include <Eigen/Geometry>
#include <memory>

#include "components/common/robot/arm_model.h"

namespace mqa::robot {

class SimbodyArm {
 public:
  SimbodyArm(const ArmModel& model, const Eigen::Isometry3d& X_WB);
  ~SimbodyArm();
  SimbodyArm(const SimbodyArm&) = delete;
  SimbodyArm& operator=(const SimbodyArm&) = delete;

  int num_joints() const;
  // Number of mobilized bodies in the Simbody system besides Ground (base + one per joint).
  int num_bodies() const;

  // Prescribed state; throws std::invalid_argument for a wrong size or non-finite value.
  void SetJointPositions(const Eigen::VectorXd& q);
  void SetJointVelocities(const Eigen::VectorXd& v);
  Eigen::VectorXd GetJointPositions() const;

  // Tool pose X_WT and moving-body poses X_WL_i at the current positions.
  Eigen::Isometry3d CalcToolPose() const;
  Eigen::Isometry3d CalcBodyPose(int i) const;
  // Spatial velocity of the tool origin in W: (angular, linear).
  Eigen::Matrix<double, 6, 1> CalcToolVelocity() const;
  // Total mass of the arm's bodies (kg), from Simbody's mass properties.
  double CalcTotalMass() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mqa::robot
