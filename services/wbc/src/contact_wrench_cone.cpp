#include "stride/wbc/contact_wrench_cone.hpp"

namespace stride::wbc {

namespace {
// wrench components of ^F u
constexpr int kFx = 0, kFy = 1, kFz = 2, kMx = 3, kMy = 4, kMz = 5;
}  // namespace

ContactWrenchCone lineFootWrenchCone(const ContactSettings& contact) {
  const double mu = contact.mu, l_h = contact.l_h, l_t = contact.l_t;
  ContactWrenchCone cone;
  auto& A = cone.A;
  auto& b = cone.b;
  A.setZero();
  b.setZero();
  int r = 0;
  // 0 ≤ F_z ≤ F_z^max
  A(r, kFz) = -1.0;
  ++r;
  A(r, kFz) = 1.0;
  b(r) = contact.F_z_max;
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
  // heel friction: |l_t F_y − m_z| ≤ μ (l_t F_z + m_y)   (both sides scaled by L)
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
  cone.A_eq.setZero();
  cone.A_eq(0, kMx) = 1.0;
  return cone;
}

HeelToeForces decomposeHeelToe(const Eigen::Matrix<double, 6, 1>& u,
                               const ContactSettings& contact) {
  const double l_h = contact.l_h, l_t = contact.l_t, L = l_h + l_t;
  HeelToeForces f;
  f.heel.z() = (l_t * u(kFz) + u(kMy)) / L;
  f.toe.z() = (l_h * u(kFz) - u(kMy)) / L;
  f.heel.y() = (l_t * u(kFy) - u(kMz)) / L;
  f.toe.y() = (l_h * u(kFy) + u(kMz)) / L;
  const double share = u(kFz) != 0.0 ? f.heel.z() / u(kFz) : 0.5;
  f.heel.x() = share * u(kFx);
  f.toe.x() = u(kFx) - f.heel.x();
  return f;
}

}  // namespace stride::wbc
