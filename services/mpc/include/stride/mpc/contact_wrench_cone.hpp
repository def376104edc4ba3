// The line-foot contact wrench cone (the paper's Sec. III-F, eq. CWC1 and CWC_constraint).
//
// The foot frame {F} has x along the foot (the foot's yaw), z up, origin at c. The toe is at
// x = +l_t and the heel at x = −l_h, so point forces at heel and toe give
//   m_y = F_z^h l_h − F_z^t l_t   and   m_z = F_y^t l_t − F_y^h l_h   (the paper's signs).
#pragma once

#include <Eigen/Core>

#include "stride/mpc/types.hpp"

namespace stride::mpc {

inline constexpr int kCwcRows = 11;  // inequality rows of A_cwc

/// The rows of A_cwc ᶠu ≤ b_cwc as two-sided rows lower ≤ A ᶠu ≤ upper (m_x = 0 is an equality
/// kept apart):
///   0      0 ≤ F_z ≤ F_z^max
///   1, 2   ±F_x − μ F_z ≤ 0
///   3, 4   ±F_y − μ F_z ≤ 0
///   5, 6   m_y − l_h F_z ≤ 0,  −m_y − l_t F_z ≤ 0           (−F_z l_t ≤ m_y ≤ F_z l_h)
///   7, 8   ±(l_t F_y − m_z) − μ (m_y + l_t F_z) ≤ 0          (|F_y^h| ≤ μ F_z^h, times l_t + l_h)
///   9, 10  ±(m_z + l_h F_y) − μ (l_h F_z − m_y) ≤ 0          (|F_y^t| ≤ μ F_z^t, times l_t + l_h)
/// Rows 7..10 are the m_z rows derived from the heel/toe decomposition.
struct LineFootCone {
  Eigen::Matrix<double, kCwcRows, kNu> A;    // rows on ᶠu = [F; m] in the foot frame
  Eigen::Matrix<double, kCwcRows, 1> lower;  // -inf where one-sided
  Eigen::Matrix<double, kCwcRows, 1> upper;
};

/// The cone in the foot frame.
[[nodiscard]] LineFootCone makeLineFootCone(double mu, double l_t, double l_h, double F_z_max);

/// The same rows acting on the world-frame wrench of a foot with yaw ψ: A · blkdiag(R_zᵀ, R_zᵀ).
void rotateConeToWorld(const LineFootCone& cone, double yaw,
                       Eigen::Matrix<double, kCwcRows, kNu>& A_world);

/// The heel and toe point forces that produce a foot-frame wrench (unique for F_y, F_z; F_x is
/// split in proportion to F_z). Used by the brute-force membership test and diagnostics.
struct HeelToeForces {
  Vec3 heel{Vec3::Zero()};
  Vec3 toe{Vec3::Zero()};
};
[[nodiscard]] HeelToeForces decomposeHeelToe(const ControlVector& u_F, double l_t, double l_h);

}  // namespace stride::mpc
