// The line-foot cone rows (eq. (CWC1) and the m_z rows) against a brute-force decomposition of the
// wrench into heel and toe point forces under the friction pyramid.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "stride/wbc/contact_wrench_cone.hpp"

namespace {

using stride::wbc::ContactSettings;
using Wrench = Eigen::Matrix<double, 6, 1>;

ContactSettings footContact() {
  ContactSettings c;
  c.mu = 0.6;
  c.l_h = 0.05;
  c.l_t = 0.085;
  c.F_z_max = 500.0;
  return c;
}

// Solves the paper's four equations for F_y^h, F_y^t, F_z^h, F_z^t as a linear system (a different
// route from the closed form in the library), then scans the F_x split on a fine grid.
// Returns true when some heel/toe forces inside their friction pyramids produce `u`.
bool bruteForceFeasible(const Wrench& u, const ContactSettings& c) {
  if (std::abs(u(3)) > 1e-12) return false;  // a line foot carries no roll moment
  if (u(2) > c.F_z_max) return false;
  // unknowns [F_y^h, F_y^t, F_z^h, F_z^t]
  Eigen::Matrix4d M;
  M << 1, 1, 0, 0,          // F_y
      0, 0, 1, 1,           // F_z
      0, 0, c.l_h, -c.l_t,  // m_y
      -c.l_h, c.l_t, 0, 0;  // m_z
  const Eigen::Vector4d rhs(u(1), u(2), u(4), u(5));
  const Eigen::Vector4d f = M.fullPivLu().solve(rhs);
  const double Fyh = f(0), Fyt = f(1), Fzh = f(2), Fzt = f(3);
  if (Fzh < 0 || Fzt < 0) return false;
  if (std::abs(Fyh) > c.mu * Fzh || std::abs(Fyt) > c.mu * Fzt) return false;
  constexpr int kSteps = 4000;
  for (int i = 0; i <= kSteps; ++i) {
    const double Fxh = -c.mu * Fzh + 2.0 * c.mu * Fzh * i / kSteps;
    if (std::abs(u(0) - Fxh) <= c.mu * Fzt + 1e-9) return true;
  }
  return false;
}

TEST(LineFootCone, RowsAgreeWithHeelToeDecomposition) {
  const ContactSettings c = footContact();
  const auto cone = stride::wbc::lineFootWrenchCone(c);
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> fz(-20.0, 550.0), fxy(-200.0, 200.0), my(-40.0, 40.0),
      mz(-15.0, 15.0);
  int inside = 0, outside = 0, skipped = 0;
  for (int k = 0; k < 20000; ++k) {
    Wrench u;
    u << fxy(rng), fxy(rng), fz(rng), 0.0, my(rng), mz(rng);
    const Eigen::Matrix<double, 12, 1> slack = cone.A * u - cone.b;
    const double worst = slack.maxCoeff();
    // the scan has a finite resolution: skip wrenches within 1e-3 of the cone's boundary
    if (std::abs(worst) < 1e-3 * (1.0 + u.norm())) {
      ++skipped;
      continue;
    }
    const bool rows = worst <= 0.0;
    ASSERT_EQ(rows, bruteForceFeasible(u, c)) << "wrench " << u.transpose();
    (rows ? inside : outside)++;
  }
  // both sides of the cone were exercised
  EXPECT_GT(inside, 1000);
  EXPECT_GT(outside, 1000);
  EXPECT_LT(skipped, 400);  // under 2 % of the samples
}

TEST(LineFootCone, PointForcesInsidePyramidsGiveWrenchesInsideTheCone) {
  const ContactSettings c = footContact();
  const auto cone = stride::wbc::lineFootWrenchCone(c);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), normal(0.0, 240.0);
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d heel(0, 0, normal(rng)), toe(0, 0, normal(rng));
    Eigen::Vector3d h = heel, t = toe;
    h.x() = c.mu * h.z() * unit(rng);
    h.y() = c.mu * h.z() * unit(rng);
    t.x() = c.mu * t.z() * unit(rng);
    t.y() = c.mu * t.z() * unit(rng);
    const Eigen::Vector3d r_h(-c.l_h, 0, 0), r_t(c.l_t, 0, 0);
    Wrench u;
    u.head<3>() = h + t;
    u.tail<3>() = r_h.cross(h) + r_t.cross(t);
    EXPECT_NEAR((cone.A_eq * u)(0), 0.0, 1e-12);
    EXPECT_LE((cone.A * u - cone.b).maxCoeff(), 1e-9) << u.transpose();
    // and the library's decomposition recovers forces inside the pyramids
    const auto f = stride::wbc::decomposeHeelToe(u, c);
    EXPECT_GE(f.heel.z(), -1e-9);
    EXPECT_GE(f.toe.z(), -1e-9);
    EXPECT_LE(std::abs(f.heel.y()), c.mu * f.heel.z() + 1e-9);
    EXPECT_LE(std::abs(f.toe.y()), c.mu * f.toe.z() + 1e-9);
    EXPECT_LE(std::abs(f.heel.x()), c.mu * f.heel.z() + 1e-9);
    EXPECT_LE(std::abs(f.toe.x()), c.mu * f.toe.z() + 1e-9);
    EXPECT_NEAR((f.heel + f.toe - u.head<3>()).norm(), 0.0, 1e-9);
  }
}

TEST(LineFootCone, CopLimitsAreHeelAndToe) {
  const ContactSettings c = footContact();
  const auto cone = stride::wbc::lineFootWrenchCone(c);
  // all weight on the heel: m_y = F_z l_h is on the boundary, a bit more is outside
  Wrench on_heel;
  on_heel << 0, 0, 100, 0, 100 * c.l_h, 0;
  EXPECT_NEAR((cone.A * on_heel - cone.b).maxCoeff(), 0.0, 1e-12);
  on_heel(4) += 0.01;
  EXPECT_GT((cone.A * on_heel - cone.b).maxCoeff(), 0.0);
  // yaw moment alone is limited by the friction at heel and toe
  Wrench twist;
  twist << 0, 0, 100, 0, 0, 0;
  // largest m_z with F_y = m_y = 0: opposite lateral forces f at heel and toe give m_z = f L with
  // f ≤ μ min(F_z^h, F_z^t) = μ min(l_t, l_h) F_z / L, so |m_z| ≤ μ min(l_h, l_t) F_z
  const double mz_max = c.mu * std::min(c.l_h, c.l_t) * 100.0;
  twist(5) = 0.999 * mz_max;
  EXPECT_LE((cone.A * twist - cone.b).maxCoeff(), 0.0);
  twist(5) = 1.001 * mz_max;
  EXPECT_GT((cone.A * twist - cone.b).maxCoeff(), 0.0);
}

}  // namespace
