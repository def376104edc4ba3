// The MPC's QP solved by the Riccati path (the default, MpcSettings::qp_solver) and by the sparse
// LDLᵀ path (the earlier default) gives the same answers over a closed-loop walking sequence of
// 601 consecutive MPC QPs (12 s at 0.4 m/s on the SRB simulator, 31 touchdowns).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "stride/mpc/mpc.hpp"
#include "test_support.hpp"
#include "walking_sequence.hpp"

namespace stride::mpc {
namespace {

TEST(MpcRiccati, SameAnswersAsTheSparseLdlOverAWalkingSequence) {
  const MpcModel model = testing::testModel();
  const MpcSettings settings;
  ASSERT_EQ(settings.qp_solver, QpSolverKind::kRiccati);
  const bench::WalkingSequence& seq = bench::walkingSequence(model);
  ASSERT_EQ(seq.not_solved, 0);
  ASSERT_GE(seq.ticks.size(), 600U);
  MpcSettings ldl_settings = settings;
  ldl_settings.qp_solver = QpSolverKind::kSparseLdl;
  MpcWorkspace riccati(settings, model);
  MpcWorkspace ldl(ldl_settings, model);
  ASSERT_TRUE(riccati.solver.usesRiccati());
  ASSERT_FALSE(ldl.solver.usesRiccati());
  double worst_force = 0.0, worst_state = 0.0, worst_step = 0.0;
  int worst_iteration_gap = 0, touchdowns = 0;
  const QpLayout& L = riccati.layout;
  for (std::size_t t = 0; t < seq.ticks.size(); ++t) {
    const qp::SparseQpProblem& qp = seq.ticks[t].qp;
    touchdowns += seq.ticks[t].after_touchdown ? 1 : 0;
    ASSERT_EQ(riccati.solver.solve(qp), qp::QpStatus::kSolved) << "tick " << t;
    ASSERT_EQ(ldl.solver.solve(qp), qp::QpStatus::kSolved) << "tick " << t;
    const Eigen::VectorXd& a = riccati.solver.result().x;
    const Eigen::VectorXd& b = ldl.solver.result().x;
    for (int k = 0; k < L.N; ++k) {
      worst_force = std::max(worst_force, (a - b).segment<kNu>(L.u(k)).lpNorm<Eigen::Infinity>());
      worst_state =
          std::max(worst_state, (a - b).segment<kNx>(L.x(k + 1)).lpNorm<Eigen::Infinity>());
    }
    worst_step = std::max(worst_step, (a - b).tail<6>().lpNorm<Eigen::Infinity>());
    worst_iteration_gap =
        std::max(worst_iteration_gap,
                 std::abs(riccati.solver.result().iterations - ldl.solver.result().iterations));
  }
  std::printf("601 walking QPs: worst |Δu| %.2e, |Δx| %.2e, |Δδc| %.2e, iterations ±%d\n",
              worst_force, worst_state, worst_step, worst_iteration_gap);
  EXPECT_GE(touchdowns, 25);
  // Measured (2026-12-17): |Δu| 1.3e-5 N, |Δx| 1.3e-8, |Δδc| 6e-12 m, the same iteration count on
  // every tick; bounded at about 10× (100× for δc, near rounding)
  EXPECT_LT(worst_force, 1e-4);
  EXPECT_LT(worst_state, 1e-7);
  EXPECT_LT(worst_step, 1e-9);
  EXPECT_LE(worst_iteration_gap, 1);
}

TEST(MpcRiccati, BothPathsSelectableFromTheConfig) {
  const MpcModel model = testing::testModel();
  MpcSettings s;
  s.qp_solver = QpSolverKind::kSparseLdl;
  MpcWorkspace ws(s, model);
  MpcPlan plan;
  EXPECT_FALSE(ws.solver.usesRiccati());
  EXPECT_EQ(runMpc(s, model, testing::midStanceInput(model), ws, plan), MpcStatus::kSolved);
}

}  // namespace
}  // namespace stride::mpc
