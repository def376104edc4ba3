// Spatial algebra types shared by the model library and its users.
//
// Conventions (Featherstone 2008, ch. 2, with stride's row order):
// - A spatial motion (twist, acceleration) is a 6-vector [linear; angular].
// - A spatial force (wrench) is a 6-vector [force; torque].
// - Placement X_AB is the pose of frame B in frame A: p_A = R_AB p_B + p_AB_A.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace stride::model {

using Vector3d = Eigen::Vector3d;
using Matrix3d = Eigen::Matrix3d;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Matrix3Xd = Eigen::Matrix<double, 3, Eigen::Dynamic>;
using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Quaterniond = Eigen::Quaterniond;

/// Rigid placement X_AB (pose of B in A): rotation R_AB and translation p_AB expressed in A.
struct Placement {
  Matrix3d rotation{Matrix3d::Identity()};  // R_AB
  Vector3d translation{Vector3d::Zero()};   // p_AB_A

  static Placement Identity() { return {}; }

  /// X_AC = X_AB * X_BC.
  Placement operator*(const Placement& X_BC) const {
    return {rotation * X_BC.rotation, translation + rotation * X_BC.translation};
  }

  /// X_BA.
  Placement inverse() const {
    const Matrix3d R_BA = rotation.transpose();
    return {R_BA, -(R_BA * translation)};
  }

  /// p_A of a point given in B.
  Vector3d act(const Vector3d& p_B) const { return rotation * p_B + translation; }

  /// The 4x4 homogeneous matrix.
  Eigen::Matrix4d homogeneous() const {
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T.topLeftCorner<3, 3>() = rotation;
    T.topRightCorner<3, 1>() = translation;
    return T;
  }
};

}  // namespace stride::model
