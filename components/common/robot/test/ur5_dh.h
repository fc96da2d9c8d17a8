#pragma once
// The published UR5 DH table, for tests: X_B6(q) = prod_i Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i).

#include <Eigen/Geometry>
#include <cmath>

namespace mqa::robot::testing {

inline Eigen::Isometry3d Ur5DhFlangePose(const Eigen::VectorXd& q) {
  const double d[6] = {0.089159, 0, 0, 0.10915, 0.09465, 0.0823};
  const double a[6] = {0, -0.425, -0.39225, 0, 0, 0};
  const double alpha[6] = {M_PI / 2, 0, 0, M_PI / 2, -M_PI / 2, 0};
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 6; ++i) {
    X = X * Eigen::AngleAxisd(q[i], Eigen::Vector3d::UnitZ()) *
        Eigen::Translation3d(a[i], 0, d[i]) * Eigen::AngleAxisd(alpha[i], Eigen::Vector3d::UnitX());
  }
  return X;
}

inline constexpr double kToolLength_m = 0.15;

}  // namespace mqa::robot::testing
