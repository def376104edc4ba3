// The line-foot contact wrench cone (the paper's Sec. III-F, eq. (CWC1), the m_z rows and eq.
// (CWC_constraint)) against a brute-force route: solve the paper's four heel/toe equations as a
// linear system, apply the friction pyramid to each point force, and compare membership with the
// rows on 20 000 seeded samples. Also: point forces inside their pyramids always give wrenches
// inside the cone, the paper's sign of m_y, the m_z limit of a pure twist, and the rows rotated to
// a world-frame wrench.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "stride/math/line_foot_cone.hpp"

namespace {

using stride::math::LineFootCone;
using stride::math::LineFootParams;
using stride::math::Wrench;

// the MIT Humanoid's foot (l_h, l_t from the model) with the wbc defaults for μ and F_z^max
constexpr LineFootParams kFoot{.mu = 0.6, .l_t = 0.085, .l_h = 0.05, .F_z_max = 500.0};

double maxViolation(const LineFootCone& cone, const Wrench& u) {
  return (cone.A * u - cone.b).maxCoeff();
}

// Heel/toe point forces [F_y^h, F_y^t, F_z^h, F_z^t] of the paper's four equations, by an LU solve
// (a different route from the closed form in the library).
Eigen::Vector4d solvePointForces(const Wrench& u, const LineFootParams& p) {
  Eigen::Matrix4d M;
  M << 1, 1, 0, 0,          // F_y = F_y^h + F_y^t
      0, 0, 1, 1,           // F_z = F_z^h + F_z^t
      0, 0, p.l_h, -p.l_t,  // m_y = F_z^h l_h − F_z^t l_t
      -p.l_h, p.l_t, 0, 0;  // m_z = F_y^t l_t − F_y^h l_h
  return M.fullPivLu().solve(Eigen::Vector4d(u(1), u(2), u(4), u(5)));
}

// True when heel and toe forces inside their friction pyramids produce u (m_x = 0 assumed).
bool feasibleByPointForces(const Wrench& u, const LineFootParams& p) {
  if (u(2) > p.F_z_max) return false;
  const Eigen::Vector4d f = solvePointForces(u, p);
  const double Fyh = f(0), Fyt = f(1), Fzh = f(2), Fzt = f(3);
  if (Fzh < 0.0 || Fzt < 0.0) return false;
  if (std::abs(Fyh) > p.mu * Fzh || std::abs(Fyt) > p.mu * Fzt) return false;
  // F_x splits freely: some F_x^h in [−μF_z^h, μF_z^h] leaves |F_x − F_x^h| ≤ μ F_z^t
  return std::abs(u(0)) <= p.mu * (Fzh + Fzt);
}

TEST(LineFootCone, RowsAgreeWithHeelToePointForcesOnSampledWrenches) {
  const LineFootCone cone = stride::math::lineFootCone(kFoot);
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> fz(-20.0, 550.0), ratio(-0.7, 0.7), my(-0.12, 0.08),
      mz(-0.06, 0.06);
  int inside = 0, outside = 0, skipped = 0;
  for (int k = 0; k < 20000; ++k) {
    Wrench u;
    const double Fz = fz(rng), scale = std::abs(Fz);
    u << ratio(rng) * scale, ratio(rng) * scale, Fz, 0.0, my(rng) * scale, mz(rng) * scale;
    const double worst = maxViolation(cone, u);
    // within rounding of a face either answer is right
    if (std::abs(worst) < 1e-9 * (1.0 + u.norm())) {
      ++skipped;
      continue;
    }
    const bool by_rows = worst <= 0.0;
    ASSERT_EQ(by_rows, feasibleByPointForces(u, kFoot)) << "wrench " << u.transpose();
    (by_rows ? inside : outside)++;
  }
  // both answers were exercised, and hardly any sample was skipped
  EXPECT_GT(inside, 1000);
  EXPECT_GT(outside, 1000);
  EXPECT_LT(skipped, 20);
}

TEST(LineFootCone, DecompositionMatchesThePapersEquations) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> any(-200.0, 200.0), moment(-20.0, 20.0);
  for (int k = 0; k < 200; ++k) {
    Wrench u;
    u << any(rng), any(rng), any(rng), 0.0, moment(rng), moment(rng);
    const auto f = stride::math::decomposeHeelToe(u, kFoot.l_t, kFoot.l_h);
    const Eigen::Vector4d ref = solvePointForces(u, kFoot);
    EXPECT_NEAR(f.heel.y(), ref(0), 1e-9);
    EXPECT_NEAR(f.toe.y(), ref(1), 1e-9);
    EXPECT_NEAR(f.heel.z(), ref(2), 1e-9);
    EXPECT_NEAR(f.toe.z(), ref(3), 1e-9);
    // the two point forces reproduce the whole wrench about the origin of {F}
    const Eigen::Vector3d r_h(-kFoot.l_h, 0, 0), r_t(kFoot.l_t, 0, 0);
    Wrench rebuilt;
    rebuilt << f.heel + f.toe, r_h.cross(f.heel) + r_t.cross(f.toe);
    EXPECT_LT((rebuilt - u).lpNorm<Eigen::Infinity>(), 1e-9) << u.transpose();
  }
}

TEST(LineFootCone, PointForcesInsidePyramidsGiveWrenchesInsideTheCone) {
  const LineFootCone cone = stride::math::lineFootCone(kFoot);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), normal(0.0, 240.0);
  const double mu = kFoot.mu;
  for (int k = 0; k < 2000; ++k) {
    const double Fzh = normal(rng), Fzt = normal(rng);
    const Eigen::Vector3d h(mu * Fzh * unit(rng), mu * Fzh * unit(rng), Fzh);
    const Eigen::Vector3d t(mu * Fzt * unit(rng), mu * Fzt * unit(rng), Fzt);
    const Eigen::Vector3d r_h(-kFoot.l_h, 0, 0), r_t(kFoot.l_t, 0, 0);
    Wrench u;
    u << h + t, r_h.cross(h) + r_t.cross(t);
    EXPECT_NEAR((cone.A_eq * u)(0), 0.0, 1e-12);  // a line foot carries no roll moment
    EXPECT_LE(maxViolation(cone, u), 1e-9) << u.transpose();
    // and the decomposition recovers forces inside the pyramids
    const auto f = stride::math::decomposeHeelToe(u, kFoot.l_t, kFoot.l_h);
    EXPECT_GE(f.heel.z(), -1e-9);
    EXPECT_GE(f.toe.z(), -1e-9);
    EXPECT_LE(f.heel.head<2>().cwiseAbs().maxCoeff(), mu * f.heel.z() + 1e-9);
    EXPECT_LE(f.toe.head<2>().cwiseAbs().maxCoeff(), mu * f.toe.z() + 1e-9);
  }
}

TEST(LineFootCone, PaperSignsOfPitchAndLimitOfYawMoment) {
  const LineFootCone cone = stride::math::lineFootCone(kFoot);
  const double l_t = kFoot.l_t, l_h = kFoot.l_h;
  // all weight on the heel (behind the origin) gives m_y = +F_z l_h, on the toe −F_z l_t; both
  // lie on the boundary and a little more is outside
  Wrench heel_loaded, toe_loaded;
  heel_loaded << 0, 0, 100, 0, 100 * l_h, 0;
  toe_loaded << 0, 0, 100, 0, -100 * l_t, 0;
  EXPECT_NEAR(stride::math::decomposeHeelToe(heel_loaded, l_t, l_h).toe.z(), 0.0, 1e-12);
  EXPECT_NEAR(stride::math::decomposeHeelToe(toe_loaded, l_t, l_h).heel.z(), 0.0, 1e-12);
  EXPECT_NEAR(maxViolation(cone, heel_loaded), 0.0, 1e-12);
  EXPECT_NEAR(maxViolation(cone, toe_loaded), 0.0, 1e-12);
  heel_loaded(4) *= 1.01;
  toe_loaded(4) *= 1.01;
  EXPECT_GT(maxViolation(cone, heel_loaded), 0.0);
  EXPECT_GT(maxViolation(cone, toe_loaded), 0.0);
  // a pure twist: opposite lateral forces f at heel and toe give m_z = f L with
  // f ≤ μ min(F_z^h, F_z^t) = μ min(l_t, l_h) F_z / L, so |m_z| ≤ μ min(l_h, l_t) F_z
  const double mz_max = kFoot.mu * std::min(l_h, l_t) * 100.0;
  for (const double sign : {1.0, -1.0}) {
    Wrench twist;
    twist << 0, 0, 100, 0, 0, sign * 0.999 * mz_max;
    EXPECT_LE(maxViolation(cone, twist), 0.0);
    twist(5) = sign * 1.001 * mz_max;
    EXPECT_GT(maxViolation(cone, twist), 0.0);
  }
  // F_z bounds
  Wrench pull, crush;
  pull << 0, 0, -1, 0, 0, 0;
  crush << 0, 0, kFoot.F_z_max + 1, 0, 0, 0;
  EXPECT_GT(maxViolation(cone, pull), 0.0);
  EXPECT_GT(maxViolation(cone, crush), 0.0);
}

TEST(LineFootCone, WorldRowsActOnTheFootFrameWrench) {
  const LineFootCone cone = stride::math::lineFootCone(kFoot);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> any(-50.0, 50.0), angle(-3.0, 3.0);
  for (int k = 0; k < 50; ++k) {
    // a tilted foot (full R_WF, as the wbc has it) and a yaw-only foot (as the MPC has it)
    const Eigen::Matrix3d R_WF = (Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(0.3 * angle(rng), Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(0.3 * angle(rng), Eigen::Vector3d::UnitX()))
                                     .toRotationMatrix();
    const double yaw = angle(rng);
    const Eigen::Matrix3d R_z = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    Wrench u_W;
    for (int i = 0; i < 6; ++i) u_W(i) = any(rng);
    stride::math::LineFootConeRows A_W, A_yaw;
    stride::math::rotateLineFootConeToWorld(cone, R_WF, A_W);
    stride::math::rotateLineFootConeToWorld(cone, yaw, A_yaw);
    Wrench u_F, u_Z;
    u_F << R_WF.transpose() * u_W.head<3>(), R_WF.transpose() * u_W.tail<3>();
    u_Z << R_z.transpose() * u_W.head<3>(), R_z.transpose() * u_W.tail<3>();
    EXPECT_LT((A_W * u_W - cone.A * u_F).lpNorm<Eigen::Infinity>(), 1e-9);
    EXPECT_LT((A_yaw * u_W - cone.A * u_Z).lpNorm<Eigen::Infinity>(), 1e-9);
  }
}

TEST(LineFootCone, BadParametersAreRejectedWithTheirValue) {
  const auto message = [](LineFootParams p) {
    try {
      (void)stride::math::lineFootCone(p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  LineFootParams p = kFoot;
  p.mu = -0.1;
  EXPECT_NE(message(p).find("mu"), std::string::npos) << message(p);
  p = kFoot;
  p.l_t = p.l_h = 0.0;
  EXPECT_NE(message(p).find("l_t + l_h"), std::string::npos) << message(p);
  p = kFoot;
  p.F_z_max = std::nan("");
  EXPECT_NE(message(p).find("F_z_max"), std::string::npos) << message(p);
}

}  // namespace
