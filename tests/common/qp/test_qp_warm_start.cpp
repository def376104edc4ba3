// Warm start of the interior point on real MPC problems: consecutive QPs of a closed-loop run
// (tests/data/qp_mpc_turn_tick49.json and _tick50.json, MPC at 50 Hz on the nonlinear SRB
// simulator, turning at 0.3 rad/s). Started from the previous tick's solution, the solver used to
// cycle with the complementarity stuck and end at the iteration limit on tick 50, which is why the
// MPC kept warm start off (docs/qp.md, "MPC factorization and warm start").
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "stride/qp/qp.hpp"

namespace stride::qp {
namespace {

ProblemFile readData(const std::string& name) {
  return readProblemFile(std::string(STRIDE_SOURCE_DIR) + "/tests/data/" + name);
}

// the KKT conditions of `problem` at the point of `result`, recomputed independently
void expectKktPoint(const SparseQpProblem& problem, const QpResult& result, double tolerance) {
  QpResult check = result;
  evaluateKkt(problem, check);
  EXPECT_LE(check.relative_primal_residual, tolerance);
  EXPECT_LE(check.relative_dual_residual, tolerance);
  EXPECT_LE(check.relative_gap, tolerance);
}

TEST(QpWarmStart, PreviousMpcTicksSolutionWarmStartsTheNextTick) {
  const ProblemFile previous = readData("qp_mpc_turn_tick49.json");
  const ProblemFile next = readData("qp_mpc_turn_tick50.json");
  ASSERT_TRUE(previous.answer.has_value());
  // the warm point is a genuine solution of the previous tick (found by a warm-started solver
  // that had solved tick 48 before)
  expectKktPoint(previous.problem, *previous.answer, 1e-6);

  const QpResult cold = solveQp(next.problem);
  ASSERT_EQ(cold.status, QpStatus::kSolved) << cold.message;

  SparseQpSolver solver(next.problem);
  solver.settings().warm_start = true;
  solver.setWarmStart(previous.answer->x, previous.answer->y_eq, previous.answer->z_ineq,
                      previous.answer->z_bound);
  ASSERT_EQ(solver.solve(next.problem), QpStatus::kSolved)
      << solver.result().message << " after " << solver.result().iterations << " iterations";
  // before the re-centring of the warm start this took the full 60 iterations
  EXPECT_LE(solver.result().iterations, 2 * cold.iterations);
  expectKktPoint(next.problem, solver.result(), 1e-6);
  EXPECT_NEAR(solver.result().objective, cold.objective, 1e-5 * std::abs(cold.objective));
}

TEST(QpWarmStart, ChainedTicksAsTheMpcRunsThem) {
  // settings().warm_start = true on one solver: each solve starts from the previous one
  const ProblemFile previous = readData("qp_mpc_turn_tick49.json");
  const ProblemFile next = readData("qp_mpc_turn_tick50.json");
  SparseQpSolver solver(previous.problem);
  ASSERT_EQ(solver.solve(previous.problem), QpStatus::kSolved);
  solver.settings().warm_start = true;
  ASSERT_EQ(solver.solve(next.problem), QpStatus::kSolved) << solver.result().message;
  expectKktPoint(next.problem, solver.result(), 1e-6);
}

TEST(QpWarmStart, ASmallChangeStillSolvesInAFewIterations) {
  // the re-centring scales with the residual of the warm point: a ±0.1 % change of q (a 1 kHz
  // tick of the task-space controller) must keep the warm start's advantage
  for (const char* name : {"qp_mpc_from_planner.json", "qp_tsc_double_support.json"}) {
    SparseQpProblem problem = readData(name).problem;
    SparseQpSolver solver(problem);
    ASSERT_EQ(solver.solve(problem), QpStatus::kSolved) << name;
    const int cold_iterations = solver.result().iterations;
    solver.settings().warm_start = true;
    problem.q *= 1.001;
    ASSERT_EQ(solver.solve(problem), QpStatus::kSolved) << name;
    EXPECT_LE(solver.result().iterations, 3) << name;
    EXPECT_LT(solver.result().iterations, cold_iterations) << name;
  }
}

TEST(QpWarmStart, AWarmStartThatMakesNoProgressFallsBackToTheColdStart) {
  // a wild guess (every variable at 1e3, every multiplier at 1e4): the solve must still end
  // solved within the iteration limit, at the same answer as a cold solve
  const SparseQpProblem problem = readData("qp_mpc_from_planner.json").problem;
  const QpResult cold = solveQp(problem);
  ASSERT_EQ(cold.status, QpStatus::kSolved);
  const QpDimensions dims = problem.dimensions();
  SparseQpSolver solver(problem);
  solver.settings().warm_start = true;
  solver.setWarmStart(Eigen::VectorXd::Constant(dims.n, 1e3), Eigen::VectorXd::Zero(dims.n_eq),
                      Eigen::VectorXd::Constant(dims.n_ineq, 1e4), Eigen::VectorXd{});
  ASSERT_EQ(solver.solve(problem), QpStatus::kSolved)
      << solver.result().message << " after " << solver.result().iterations << " iterations";
  expectKktPoint(problem, solver.result(), 1e-6);
  EXPECT_NEAR(solver.result().objective, cold.objective, 1e-5 * std::abs(cold.objective));
}

}  // namespace
}  // namespace stride::qp
