// shiftPreviousSolution: the previous MPC answer moved onto the next QP's stages (issue #18 §1).
#include <gtest/gtest.h>

#include "stride/mpc/warm_start.hpp"

namespace {

using namespace stride::mpc;

QpLayout layout() {
  QpLayout L;
  L.N = 14;
  L.N_le = 3;
  return L;
}

// every entry of x, y and z is its own index: a moved block shows where it came from
stride::qp::QpResult indexed(const QpLayout& L) {
  stride::qp::QpResult r;
  r.x = Eigen::VectorXd::LinSpaced(L.numVariables(), 0, L.numVariables() - 1);
  r.y_eq = Eigen::VectorXd::LinSpaced(L.numEqualities(), 0, L.numEqualities() - 1);
  r.z_ineq = Eigen::VectorXd::LinSpaced(L.numInequalities(), 0, L.numInequalities() - 1);
  return r;
}

TEST(MpcWarmStart, NoShiftAndNoTouchdownIsTheIdentity) {
  const QpLayout L = layout();
  const stride::qp::QpResult prev = indexed(L);
  WarmPoint w;
  resizeWarmPoint(L, w);
  shiftPreviousSolution(L, prev, 0.0, false, w);
  EXPECT_EQ(w.x, prev.x);
  EXPECT_EQ(w.y_eq, prev.y_eq);
  EXPECT_EQ(w.z_ineq, prev.z_ineq);
}

TEST(MpcWarmStart, HalfAKnotInterpolatesEachStageAndHoldsTheLast) {
  const QpLayout L = layout();
  const stride::qp::QpResult prev = indexed(L);
  WarmPoint w;
  resizeWarmPoint(L, w);
  shiftPreviousSolution(L, prev, 0.5, false, w);
  for (int k = 0; k + 1 < L.N; ++k) {
    EXPECT_DOUBLE_EQ(w.x(L.u(k)), 0.5 * (prev.x(L.u(k)) + prev.x(L.u(k + 1)))) << k;
    EXPECT_DOUBLE_EQ(w.x(L.x(k + 1) + 3), 0.5 * (prev.x(L.x(k + 1) + 3) + prev.x(L.x(k + 2) + 3)));
  }
  EXPECT_DOUBLE_EQ(w.x(L.u(L.N - 1)), prev.x(L.u(L.N - 1)));  // held at the horizon's end
  EXPECT_DOUBLE_EQ(w.x(L.x(L.N)), prev.x(L.x(L.N)));
  EXPECT_DOUBLE_EQ(w.x(L.dc(1)), prev.x(L.dc(1)));  // footsteps stay without a touchdown
  // the dynamics rows of stage 0 come halfway from stage 1's, the plane rows stay
  EXPECT_DOUBLE_EQ(w.y_eq(0), 0.5 * (prev.y_eq(0) + prev.y_eq(kNx)));
  EXPECT_DOUBLE_EQ(w.y_eq(L.numEqualities() - 1), prev.y_eq(L.numEqualities() - 1));
}

TEST(MpcWarmStart, ATouchdownMovesTheFootstepsDownByOne) {
  const QpLayout L = layout();
  const stride::qp::QpResult prev = indexed(L);
  WarmPoint w;
  resizeWarmPoint(L, w);
  shiftPreviousSolution(L, prev, 1.0, true, w);
  EXPECT_EQ(w.x.segment<3>(L.dc(0)), prev.x.segment<3>(L.dc(1)));
  EXPECT_EQ(w.x.segment<3>(L.dc(1)), prev.x.segment<3>(L.dc(1)));
  EXPECT_EQ(w.x.segment<kNu>(L.u(3)), prev.x.segment<kNu>(L.u(4)));  // a whole knot
  const int step_rows = L.N * stride::math::kLineFootConeRows;
  EXPECT_EQ(w.z_ineq.segment<4>(step_rows), prev.z_ineq.segment<4>(step_rows + 4));
}

}  // namespace
