// The line-foot contact wrench cone, the paper's Section III-F: eq. (CWC1), the m_z rows derived
// from heel and toe point forces, and the set of eq. (CWC_constraint), U = {u | A_cwc ᶠu ≤ b_cwc}.
// The one implementation shared by the MPC (services/mpc) and the task-space controller
// (services/wbc); each service keeps its own parameter source (MpcSettings, wbc ContactSettings).
//
// The foot frame {F} has x from heel to toe, z along the contact normal, origin at the foot's
// reference point. ᶠu = [F_x, F_y, F_z, m_x, m_y, m_z] is the wrench on the robot about that
// origin, in {F}. The heel sits at (−l_h, 0, 0) and the toe at (l_t, 0, 0). Point forces F^h, F^t
// there give, with the paper's signs (weight on the heel ⇒ m_y > 0):
//   F_z = F_z^h + F_z^t,   m_y = F_z^h l_h − F_z^t l_t,
//   F_y = F_y^h + F_y^t,   m_z = F_y^t l_t − F_y^h l_h,
// solved with L = l_h + l_t:
//   F_z^h = (l_t F_z + m_y)/L,   F_z^t = (l_h F_z − m_y)/L,
//   F_y^h = (l_t F_y − m_z)/L,   F_y^t = (l_h F_y + m_z)/L.
// Friction |F_{x,y}^{h/t}| ≤ μ F_z^{h/t} on each point, multiplied through by L > 0, gives the rows
// below. F_x splits freely between heel and toe, so |F_x| ≤ μ F_z is the exact condition on it.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>
#include <string>

namespace stride::math {

/// Number of inequality rows of A_cwc ᶠu ≤ b_cwc (m_x = 0 is the separate equality row A_eq).
inline constexpr int kLineFootConeRows = 12;

using Wrench = Eigen::Matrix<double, 6, 1>;  // [F; m]
using LineFootConeRows = Eigen::Matrix<double, kLineFootConeRows, 6>;

/// The cone's parameters (the paper's symbols).
struct LineFootParams {
  double mu{0.0};       // friction coefficient μ
  double l_t{0.0};      // origin of {F} to toe (m)
  double l_h{0.0};      // origin of {F} to heel (m)
  double F_z_max{0.0};  // maximum normal force F_z^max (N)
};

/// A_cwc ᶠu ≤ b_cwc and A_eq ᶠu = 0. Rows of A (columns F_x F_y F_z m_x m_y m_z):
///   0      −F_z ≤ 0                                        (0 ≤ F_z)
///   1       F_z ≤ F_z^max
///   2, 3   ±F_x − μ F_z ≤ 0                                (|F_x| ≤ μ F_z)
///   4, 5   ±F_y − μ F_z ≤ 0                                (|F_y| ≤ μ F_z)
///   6      −m_y − l_t F_z ≤ 0                              (F_z^t ≥ 0: −F_z l_t ≤ m_y)
///   7       m_y − l_h F_z ≤ 0                              (F_z^h ≥ 0: m_y ≤ F_z l_h)
///   8, 9   ±(l_t F_y − m_z) − μ (l_t F_z + m_y) ≤ 0        (|F_y^h| ≤ μ F_z^h, times L)
///   10, 11 ±(l_h F_y + m_z) − μ (l_h F_z − m_y) ≤ 0        (|F_y^t| ≤ μ F_z^t, times L)
/// Rows 8..11 are the m_z rows; rows 4, 5 follow from them (sum of heel and toe) but are kept as
/// the paper lists them. A_eq is the m_x = 0 row.
struct LineFootCone {
  LineFootConeRows A{LineFootConeRows::Zero()};  // A_cwc
  Eigen::Matrix<double, kLineFootConeRows, 1> b{
      Eigen::Matrix<double, kLineFootConeRows, 1>::Zero()};               // b_cwc
  Eigen::Matrix<double, 1, 6> A_eq{Eigen::Matrix<double, 1, 6>::Zero()};  // m_x = 0
};

namespace line_foot {
// components of ᶠu
inline constexpr int kFx = 0, kFy = 1, kFz = 2, kMx = 3, kMy = 4, kMz = 5;
}  // namespace line_foot

/// The rows of eq. (CWC_constraint) in the foot frame. Throws std::invalid_argument for μ < 0,
/// l_t < 0, l_h < 0, l_t + l_h ≤ 0 or F_z^max ≤ 0 (or NaN), naming the value.
[[nodiscard]] inline LineFootCone lineFootCone(const LineFootParams& p) {
  using line_foot::kFx, line_foot::kFy, line_foot::kFz, line_foot::kMx, line_foot::kMy,
      line_foot::kMz;
  const auto fail = [](const char* what, double value) {
    throw std::invalid_argument(std::string("lineFootCone: ") + what + " = " +
                                std::to_string(value));
  };
  if (!(p.mu >= 0.0)) fail("mu (must be >= 0)", p.mu);
  if (!(p.l_t >= 0.0)) fail("l_t (must be >= 0)", p.l_t);
  if (!(p.l_h >= 0.0)) fail("l_h (must be >= 0)", p.l_h);
  if (!(p.l_t + p.l_h > 0.0)) fail("l_t + l_h (must be > 0)", p.l_t + p.l_h);
  if (!(p.F_z_max > 0.0)) fail("F_z_max (must be > 0)", p.F_z_max);
  const double mu = p.mu, l_t = p.l_t, l_h = p.l_h;
  LineFootCone cone;
  auto& A = cone.A;
  auto& b = cone.b;
  int r = 0;
  // 0 ≤ F_z ≤ F_z^max
  A(r, kFz) = -1.0;
  ++r;
  A(r, kFz) = 1.0;
  b(r) = p.F_z_max;
  ++r;
  // |F_x| ≤ μ F_z, |F_y| ≤ μ F_z
  for (const int axis : {kFx, kFy}) {
    for (const double sign : {1.0, -1.0}) {
      A(r, axis) = sign;
      A(r, kFz) = -mu;
      ++r;
    }
  }
  // −F_z l_t ≤ m_y ≤ F_z l_h (both point normal forces non-negative)
  A(r, kMy) = -1.0;
  A(r, kFz) = -l_t;
  ++r;
  A(r, kMy) = 1.0;
  A(r, kFz) = -l_h;
  ++r;
  // heel friction: |l_t F_y − m_z| ≤ μ (l_t F_z + m_y)
  for (const double sign : {1.0, -1.0}) {
    A(r, kFy) = sign * l_t;
    A(r, kMz) = -sign;
    A(r, kFz) = -mu * l_t;
    A(r, kMy) = -mu;
    ++r;
  }
  // toe friction: |l_h F_y + m_z| ≤ μ (l_h F_z − m_y)
  for (const double sign : {1.0, -1.0}) {
    A(r, kFy) = sign * l_h;
    A(r, kMz) = sign;
    A(r, kFz) = -mu * l_h;
    A(r, kMy) = mu;
    ++r;
  }
  cone.A_eq(0, kMx) = 1.0;
  return cone;
}

/// The rows acting on the wrench u_W = [F; m] in world axes of a foot with orientation R_WF:
/// ᶠu = blkdiag(R_WFᵀ, R_WFᵀ) u_W, so A_W = A_cwc · blkdiag(R_WFᵀ, R_WFᵀ) (b_cwc is unchanged;
/// the m_x row becomes [0, x_Fᵀ]). Writes into A_W without allocating.
inline void rotateLineFootConeToWorld(const LineFootCone& cone, const Eigen::Matrix3d& R_WF,
                                      Eigen::Ref<LineFootConeRows> A_W) {
  A_W.leftCols<3>().noalias() = cone.A.leftCols<3>() * R_WF.transpose();
  A_W.rightCols<3>().noalias() = cone.A.rightCols<3>() * R_WF.transpose();
}

/// The same for a foot whose frame is the yaw frame R_z(ψ) (the MPC's feet).
inline void rotateLineFootConeToWorld(const LineFootCone& cone, double yaw,
                                      Eigen::Ref<LineFootConeRows> A_W) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  Eigen::Matrix3d R_z;
  R_z << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  rotateLineFootConeToWorld(cone, R_z, A_W);
}

/// Heel and toe point forces (in {F}) that produce ᶠu when m_x = 0: unique for F_y and F_z (the
/// closed form above); F_x is split in proportion to the normal forces (evenly when F_z = 0).
/// Used by tests and diagnostics.
struct HeelToeForces {
  Eigen::Vector3d heel{Eigen::Vector3d::Zero()};
  Eigen::Vector3d toe{Eigen::Vector3d::Zero()};
};
[[nodiscard]] inline HeelToeForces decomposeHeelToe(const Wrench& u_F, double l_t, double l_h) {
  using line_foot::kFx, line_foot::kFy, line_foot::kFz, line_foot::kMy, line_foot::kMz;
  const double L = l_h + l_t;
  HeelToeForces f;
  f.heel.z() = (l_t * u_F(kFz) + u_F(kMy)) / L;
  f.toe.z() = (l_h * u_F(kFz) - u_F(kMy)) / L;
  f.heel.y() = (l_t * u_F(kFy) - u_F(kMz)) / L;
  f.toe.y() = (l_h * u_F(kFy) + u_F(kMz)) / L;
  const double heel_share = u_F(kFz) != 0.0 ? f.heel.z() / u_F(kFz) : 0.5;
  f.heel.x() = heel_share * u_F(kFx);
  f.toe.x() = u_F(kFx) - f.heel.x();
  return f;
}

}  // namespace stride::math
