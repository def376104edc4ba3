#include "stride/mpc/contact_wrench_cone.hpp"

#include <cmath>
#include <limits>

namespace stride::mpc {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// column indices of ᶠu
constexpr int Fx = 0, Fy = 1, Fz = 2, my = 4, mz = 5;
}  // namespace

LineFootCone makeLineFootCone(double mu, double l_t, double l_h, double F_z_max) {
  LineFootCone cone;
  cone.A.setZero();
  cone.lower.setConstant(-kInf);
  cone.upper.setZero();
  int row = 0;
  // 0 ≤ F_z ≤ F_z^max
  cone.A(row, Fz) = 1.0;
  cone.lower(row) = 0.0;
  cone.upper(row) = F_z_max;
  ++row;
  // |F_x| ≤ μ F_z, |F_y| ≤ μ F_z
  for (const int axis : {Fx, Fy}) {
    for (const double sign : {1.0, -1.0}) {
      cone.A(row, axis) = sign;
      cone.A(row, Fz) = -mu;
      ++row;
    }
  }
  // −F_z l_t ≤ m_y ≤ F_z l_h
  cone.A(row, my) = 1.0;
  cone.A(row, Fz) = -l_h;
  ++row;
  cone.A(row, my) = -1.0;
  cone.A(row, Fz) = -l_t;
  ++row;
  // heel: F_y^h = (l_t F_y − m_z)/L, F_z^h = (m_y + l_t F_z)/L; |F_y^h| ≤ μ F_z^h
  for (const double sign : {1.0, -1.0}) {
    cone.A(row, Fy) = sign * l_t;
    cone.A(row, mz) = -sign;
    cone.A(row, my) = -mu;
    cone.A(row, Fz) = -mu * l_t;
    ++row;
  }
  // toe: F_y^t = (m_z + l_h F_y)/L, F_z^t = (l_h F_z − m_y)/L; |F_y^t| ≤ μ F_z^t
  for (const double sign : {1.0, -1.0}) {
    cone.A(row, Fy) = sign * l_h;
    cone.A(row, mz) = sign;
    cone.A(row, my) = mu;
    cone.A(row, Fz) = -mu * l_h;
    ++row;
  }
  return cone;
}

void rotateConeToWorld(const LineFootCone& cone, double yaw,
                       Eigen::Matrix<double, kCwcRows, kNu>& A_world) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  Eigen::Matrix3d Rz_T;
  Rz_T << c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0;
  A_world.leftCols<3>() = cone.A.leftCols<3>() * Rz_T;
  A_world.rightCols<3>() = cone.A.rightCols<3>() * Rz_T;
}

HeelToeForces decomposeHeelToe(const ControlVector& u_F, double l_t, double l_h) {
  const double L = l_t + l_h;
  HeelToeForces f;
  f.heel.z() = (u_F(my) + l_t * u_F(Fz)) / L;
  f.toe.z() = (l_h * u_F(Fz) - u_F(my)) / L;
  f.heel.y() = (l_t * u_F(Fy) - u_F(mz)) / L;
  f.toe.y() = (u_F(mz) + l_h * u_F(Fy)) / L;
  const double Fz_total = u_F(Fz);
  const double heel_share = std::abs(Fz_total) > 1e-12 ? f.heel.z() / Fz_total : 0.5;
  f.heel.x() = heel_share * u_F(Fx);
  f.toe.x() = (1.0 - heel_share) * u_F(Fx);
  return f;
}

}  // namespace stride::mpc
