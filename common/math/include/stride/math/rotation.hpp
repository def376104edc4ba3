// Rotation conventions shared by every stride module.
//
// Roll-pitch-yaw Θ = [φ, θ, ψ] is the Z-Y-X Euler sequence: R_WB = Rz(ψ) Ry(θ) Rx(φ).
// Quaternions are Eigen's (w, x, y, z), unit norm, rotating body vectors into the world: v_W = q * v_B.
// Θ̇ is the rate of the angles, not an angular velocity; E(Θ) maps it to the world-frame angular
// velocity, ω_W = E(Θ) Θ̇ (the paper's eq. (nonlin_dyn) integrates Θ̇ directly).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace stride::math {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

/// The cross-product matrix: skew(a) * b == a.cross(b).
inline Mat3 skew(const Vec3& a) {
  Mat3 s;
  s << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return s;
}

/// R_WB from roll-pitch-yaw (Z-Y-X).
inline Mat3 rpyToRotation(const Vec3& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
      .toRotationMatrix();
}

/// Roll-pitch-yaw of R_WB, with pitch in [-π/2, π/2] and roll, yaw in (-π, π].
inline Vec3 rotationToRpy(const Mat3& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return {roll, pitch, yaw};
}

inline Quat rpyToQuaternion(const Vec3& rpy) { return Quat(rpyToRotation(rpy)); }
inline Vec3 quaternionToRpy(const Quat& q) { return rotationToRpy(q.normalized().toRotationMatrix()); }

/// E(Θ): ω_W = E(Θ) Θ̇ for Z-Y-X angles.
inline Mat3 rpyRateToWorldOmega(const Vec3& rpy) {
  const double cp = std::cos(rpy.y()), sp = std::sin(rpy.y());
  const double cy = std::cos(rpy.z()), sy = std::sin(rpy.z());
  Mat3 E;
  E << cp * cy, -sy, 0.0, cp * sy, cy, 0.0, -sp, 0.0, 1.0;
  return E;
}

/// E(Θ)⁻¹: Θ̇ = E(Θ)⁻¹ ω_W. Singular at pitch = ±π/2; the caller keeps away from it.
inline Mat3 worldOmegaToRpyRate(const Vec3& rpy) {
  const double cp = std::cos(rpy.y()), sp = std::sin(rpy.y());
  const double cy = std::cos(rpy.z()), sy = std::sin(rpy.z());
  Mat3 Einv;
  Einv << cy / cp, sy / cp, 0.0, -sy, cy, 0.0, cy * sp / cp, sy * sp / cp, 1.0;
  return Einv;
}

/// Wraps an angle into (-π, π].
inline double wrapAngle(double a) {
  a = std::remainder(a, 2.0 * M_PI);
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

/// The representative of `a` closest to `reference` (yaw unwrapping).
inline double unwrapNear(double a, double reference) { return reference + wrapAngle(a - reference); }

}  // namespace stride::math
