// Line-foot contact wrench cone, the paper's eq. (CWC1) plus the m_z rows (Section III-F).
//
// The foot wrench ^F u = [F_x, F_y, F_z, m_x, m_y, m_z] is expressed in the foot frame {F} and
// taken about its origin; x points from heel to toe. The heel sits at (−l_h, 0, 0) and the toe at
// (l_t, 0, 0). Writing the wrench as two point forces F^h, F^t at heel and toe:
//   F_z = F_z^h + F_z^t,   m_y = F_z^h l_h − F_z^t l_t,
//   F_y = F_y^h + F_y^t,   m_z = F_y^t l_t − F_y^h l_h,
// so with L = l_h + l_t:  F_z^h = (l_t F_z + m_y)/L, F_z^t = (l_h F_z − m_y)/L,
//                         F_y^h = (l_t F_y − m_z)/L, F_y^t = (l_h F_y + m_z)/L.
// The friction pyramid |F_y^{h/t}| ≤ μ F_z^{h/t} then gives four linear rows on (F_y, F_z, m_y,
// m_z). F_x is split freely between heel and toe, so |F_x| ≤ μ F_z is the exact condition for it.
#pragma once

#include <Eigen/Core>

#include "stride/wbc/settings.hpp"

namespace stride::wbc {

/// Number of inequality rows A_cwc ^F u ≤ b_cwc (m_x = 0 is the separate equality row).
inline constexpr int kCwcRows = 12;

struct ContactWrenchCone {
  Eigen::Matrix<double, kCwcRows, 6> A{};  // A_cwc
  Eigen::Matrix<double, kCwcRows, 1> b{};  // b_cwc
  Eigen::Matrix<double, 1, 6> A_eq{};      // m_x = 0
};

/// Builds the rows of eq. (CWC_constraint) for one foot.
[[nodiscard]] ContactWrenchCone lineFootWrenchCone(const ContactSettings& contact);

/// Heel and toe point forces (in {F}) that produce a wrench with m_x = 0; F_x is split in
/// proportion to the normal forces. Used by tests and diagnostics.
struct HeelToeForces {
  Eigen::Vector3d heel{};
  Eigen::Vector3d toe{};
};
[[nodiscard]] HeelToeForces decomposeHeelToe(const Eigen::Matrix<double, 6, 1>& wrench_F,
                                             const ContactSettings& contact);

}  // namespace stride::wbc
