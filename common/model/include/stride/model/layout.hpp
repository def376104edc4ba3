// The layout of the generalized coordinates q and velocities v, named once for all of stride.
//
//   q = [p_WB (3) | quaternion of R_WB, (w, x, y, z) (4) | joint positions (n_j)]   nq = 7 + n_j
//   v = [v_B, base linear velocity in base axes (3) | ω_B in base axes (3) | joint rates (n_j)]
//
// (robot_model.hpp states the convention in full.) Code that reads or writes a slice of q or v
// uses these accessors instead of raw offsets such as q(7 + j) or v.segment<3>(3).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace stride::model::layout {

// offsets into q
inline constexpr int kQBasePosition = 0;    // p_WB, world frame (3)
inline constexpr int kQBaseQuaternion = 3;  // (w, x, y, z) of R_WB (4)
inline constexpr int kQJoints = 7;          // joint positions (n_j)
// offsets into v
inline constexpr int kVBaseLinear = 0;   // v_B, base axes (3)
inline constexpr int kVBaseAngular = 3;  // ω_B, base axes (3)
inline constexpr int kVJoints = 6;       // joint rates (n_j)

// sizes of the floating-base part
inline constexpr int kQBase = kQJoints;
inline constexpr int kVBase = kVJoints;
[[nodiscard]] constexpr int nq(int num_joints) { return kQJoints + num_joints; }
[[nodiscard]] constexpr int nv(int num_joints) { return kVJoints + num_joints; }

// Slices of q. `Q` is any Eigen vector expression of size nq (a VectorXd, a fixed-size vector, a
// Ref or a Map); the result is a writable block when q is.
template <class Q>
[[nodiscard]] auto basePosition(Q&& q) {
  return q.template segment<3>(kQBasePosition);
}
template <class Q>
[[nodiscard]] auto baseQuaternionCoeffs(Q&& q) {  // (w, x, y, z), in that order
  return q.template segment<4>(kQBaseQuaternion);
}
template <class Q>
[[nodiscard]] auto jointPositions(Q&& q) {
  return q.segment(kQJoints, q.size() - kQJoints);
}
template <class Q>
[[nodiscard]] auto jointPosition(Q&& q, int joint) -> decltype(q(0)) {
  return q(kQJoints + joint);
}
/// The base orientation of q as a quaternion (not normalized).
template <class Q>
[[nodiscard]] Eigen::Quaterniond baseQuaternion(const Q& q) {
  return Eigen::Quaterniond(q(kQBaseQuaternion), q(kQBaseQuaternion + 1), q(kQBaseQuaternion + 2),
                            q(kQBaseQuaternion + 3));
}
/// Writes a quaternion into q in stride's (w, x, y, z) order.
template <class Q>
void setBaseQuaternion(Q&& q, const Eigen::Quaterniond& quat) {
  q(kQBaseQuaternion) = quat.w();
  q(kQBaseQuaternion + 1) = quat.x();
  q(kQBaseQuaternion + 2) = quat.y();
  q(kQBaseQuaternion + 3) = quat.z();
}

// Slices of v.
template <class V>
[[nodiscard]] auto baseLinearVelocity(V&& v) {
  return v.template segment<3>(kVBaseLinear);
}
template <class V>
[[nodiscard]] auto baseAngularVelocity(V&& v) {
  return v.template segment<3>(kVBaseAngular);
}
template <class V>
[[nodiscard]] auto baseTwist(V&& v) {  // [v_B; ω_B]
  return v.template segment<6>(kVBaseLinear);
}
template <class V>
[[nodiscard]] auto jointVelocities(V&& v) {
  return v.segment(kVJoints, v.size() - kVJoints);
}
template <class V>
[[nodiscard]] auto jointVelocity(V&& v, int joint) -> decltype(v(0)) {
  return v(kVJoints + joint);
}

}  // namespace stride::model::layout
