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

/// The cross-product matrix: skew(a) * b == a.cross(b).
inline Matrix3d skew(const Vector3d& a) {
  Matrix3d s;
  s << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return s;
}

/// Spatial inertia of a rigid body about the origin of a frame, in that frame's axes
/// (Featherstone 2008, sec. 2.13), stored compactly as mass m, first moment h = m c and the
/// rotational inertia Ī about the frame origin. As a 6x6 matrix on [linear; angular] motion:
///   [ m 1    -[h]× ]
///   [ [h]×    Ī    ]
struct SpatialInertia {
  double mass{0.0};
  Vector3d first_moment{Vector3d::Zero()};  // h = m c
  Matrix3d rotational{Matrix3d::Zero()};    // Ī = I_c - m [c]× [c]×, about the frame origin

  /// From mass, centre of mass c and rotational inertia I_c about the centre of mass.
  static SpatialInertia FromMassComInertia(double m, const Vector3d& c, const Matrix3d& I_c) {
    const Matrix3d cx = skew(c);
    return {m, m * c, I_c - m * cx * cx};
  }

  /// The momentum [m v - h × ω; h × v + Ī ω] of the body moving with twist [v; ω].
  Vector6d apply(const Vector6d& twist) const {
    const auto v = twist.head<3>();
    const auto w = twist.tail<3>();
    Vector6d f;
    f.head<3>() = mass * v - first_moment.cross(w);
    f.tail<3>() = first_moment.cross(v) + rotational * w;
    return f;
  }

  /// The same inertia expressed about the origin and in the axes of frame A, given X_AB.
  SpatialInertia expressedIn(const Placement& X_AB) const {
    const Matrix3d& R = X_AB.rotation;
    const Vector3d& p = X_AB.translation;
    const Vector3d h_r = R * first_moment;
    const Matrix3d px = skew(p);
    const Matrix3d hx = skew(h_r);
    return {mass, h_r + mass * p,
            R * rotational * R.transpose() - hx * px - px * hx - mass * px * px};
  }

  SpatialInertia& operator+=(const SpatialInertia& other) {
    mass += other.mass;
    first_moment += other.first_moment;
    rotational += other.rotational;
    return *this;
  }

  /// Centre of mass in the frame (requires mass > 0).
  Vector3d com() const { return first_moment / mass; }

  /// Rotational inertia about the centre of mass, in the frame's axes.
  Matrix3d rotationalAboutCom() const {
    const Matrix3d cx = skew(com());
    return rotational + mass * cx * cx;
  }

  Matrix6d matrix() const {
    Matrix6d M;
    M.topLeftCorner<3, 3>() = mass * Matrix3d::Identity();
    M.topRightCorner<3, 3>() = -skew(first_moment);
    M.bottomLeftCorner<3, 3>() = skew(first_moment);
    M.bottomRightCorner<3, 3>() = rotational;
    return M;
  }
};

}  // namespace stride::model
