// State, control and index conventions of the augmented single-rigid-body model (aSRBM).
//
// The paper's eq. (nonlin_dyn): x = [p_c, ṗ_c, Θ, Θ̇, c] (15) and u = [F, m] (6), all in the world
// frame W. Θ is the Z-Y-X roll-pitch-yaw of the torso (stride/math/rotation.hpp); Θ̇ is the rate of
// those angles, not an angular velocity. c is the stance-foot location and m is the stance-foot
// moment about c.
#pragma once

#include <Eigen/Core>

namespace stride::mpc {

inline constexpr int kNx = 15;          // aSRBM state size
inline constexpr int kNu = 6;           // stance-foot wrench size
inline constexpr int kMaxHorizon = 31;  // N ≤ 31 so that N + 1 knots fit LocomotionPlan::knots[32]
inline constexpr int kMaxFootsteps = 2;  // δc_1, δc_2

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using StateVector = Eigen::Matrix<double, kNx, 1>;
using ControlVector = Eigen::Matrix<double, kNu, 1>;
using StateMatrix = Eigen::Matrix<double, kNx, kNx>;
using InputMatrix = Eigen::Matrix<double, kNx, kNu>;

/// Offsets of the named slices of x.
namespace state {
inline constexpr int kPos = 0;      // p_c, CoM position
inline constexpr int kVel = 3;      // ṗ_c
inline constexpr int kRpy = 6;      // Θ
inline constexpr int kRpyRate = 9;  // Θ̇
inline constexpr int kFoot = 12;    // c, stance-foot location
}  // namespace state

/// Offsets of the named slices of u.
namespace control {
inline constexpr int kForce = 0;   // F, ground reaction force on the robot
inline constexpr int kMoment = 3;  // m, ground reaction moment about c
}  // namespace control

/// Foot index convention of the whole project.
inline constexpr int kRightFoot = 0;
inline constexpr int kLeftFoot = 1;
inline constexpr int otherFoot(int foot) { return 1 - foot; }

}  // namespace stride::mpc
