// The dense and the structure-exploiting path on the committed MPC-shaped problem, and the
// allocation-free solve of both paths.
#include <gtest/gtest.h>

#include "no_allocation.hpp"
#include "random_qp.hpp"
#include "stride/qp/qp.hpp"

namespace stride::qp {
namespace {

using testing::g_allocations;
using testing::NoAllocationScope;

const ProblemFile& mpc() {
  static const ProblemFile f =
      readProblemFile(std::string(STRIDE_SOURCE_DIR) + "/tests/data/qp_mpc_midstance.json");
  return f;
}

TEST(QpStructure, DenseAndSparsePathsAgreeOnTheMpcProblem) {
  QpSettings tight;
  tight.primal_tolerance = tight.dual_tolerance = tight.gap_tolerance = 1e-9;
  const QpResult sparse = solveQp(mpc().problem, tight);
  const QpResult dense = solveQp(toDense(mpc().problem), tight);
  ASSERT_EQ(sparse.status, QpStatus::kSolved) << sparse.message;
  ASSERT_EQ(dense.status, QpStatus::kSolved) << dense.message;
  EXPECT_NEAR(sparse.objective, dense.objective, 1e-8 * std::abs(dense.objective));
  // same solution (forces in N, states in m and rad)
  EXPECT_LT((sparse.x - dense.x).lpNorm<Eigen::Infinity>(), 1e-4);
  // the answer is a KKT point of the problem
  QpResult check = sparse;
  evaluateKkt(mpc().problem, check);
  EXPECT_LE(check.relative_primal_residual, 1e-9);
  EXPECT_LE(check.relative_dual_residual, 1e-9);
}

TEST(QpStructure, BothKktOrderingsGiveTheSameMpcSolution) {
  // the stage-wise order (the benchmarks' alternative to AMD, chosen by STRIDE_QP_KKT_ORDER at
  // setup) factorizes the same KKT matrix: same answer to the (tight) tolerance
  QpSettings tight;
  tight.primal_tolerance = tight.dual_tolerance = tight.gap_tolerance = 1e-9;
  for (const char* name : {"qp_mpc_midstance.json", "qp_mpc_from_planner.json"}) {
    const SparseQpProblem problem =
        readProblemFile(std::string(STRIDE_SOURCE_DIR) + "/tests/data/" + name).problem;
    setenv("STRIDE_QP_KKT_ORDER", "amd", 1);
    SparseQpSolver amd(problem, tight);
    setenv("STRIDE_QP_KKT_ORDER", "stagewise", 1);
    SparseQpSolver stage_wise(problem, tight);
    unsetenv("STRIDE_QP_KKT_ORDER");
    ASSERT_EQ(amd.solve(problem), QpStatus::kSolved) << name;
    ASSERT_EQ(stage_wise.solve(problem), QpStatus::kSolved) << name;
    EXPECT_NEAR(stage_wise.result().iterations, amd.result().iterations, 1) << name;
    EXPECT_LT((stage_wise.result().x - amd.result().x).lpNorm<Eigen::Infinity>(), 1e-4) << name;
  }
}

TEST(QpStructure, InfeasibleControllerProblemsAreReportedPrimalInfeasible) {
  // the MPC with the terrain plane 1 m above the stance foot: |δc_z| ≤ 0.3 m cannot reach it
  SparseQpProblem mpc_bad = mpc().problem;
  mpc_bad.b[mpc_bad.b.size() - 1] = 1.0;
  EXPECT_EQ(solveQp(mpc_bad).status, QpStatus::kPrimalInfeasible);
  QpSettings schur;
  schur.dense_factorization = DenseFactorization::kSchurCholesky;
  EXPECT_EQ(solveQp(toDense(mpc_bad), schur).status, QpStatus::kPrimalInfeasible);
  // the TSC with a base acceleration the bounded wrench cones cannot produce
  SparseQpProblem tsc_bad =
      readProblemFile(std::string(STRIDE_SOURCE_DIR) + "/tests/data/qp_tsc_double_support.json")
          .problem;
  tsc_bad.x_lower[2] = 150.0;
  EXPECT_EQ(solveQp(tsc_bad).status, QpStatus::kPrimalInfeasible);
}

TEST(QpStructure, SolveDoesNotAllocate) {
  // sparse path, MPC problem: the solver is sized at construction
  SparseQpSolver sparse(mpc().problem);
  {
    NoAllocationScope scope;
    ASSERT_EQ(sparse.solve(mpc().problem), QpStatus::kSolved);
    EXPECT_EQ(g_allocations.load(), 0);
  }
  // dense path, a task-space-sized random problem, cold and warm
  const DenseQpProblem p = testing::randomQp({.n = 48, .n_eq = 30, .n_ineq = 60, .seed = 3});
  DenseQpSolver dense(p.dimensions());
  {
    NoAllocationScope scope;
    ASSERT_EQ(dense.solve(p), QpStatus::kSolved);
    dense.settings().warm_start = true;
    ASSERT_EQ(dense.solve(p), QpStatus::kSolved);
    EXPECT_EQ(g_allocations.load(), 0);
  }
}

TEST(QpStructure, DenseSolverOnTheTscProblemTakesTheSparseRouteWithoutAllocating) {
  const ProblemFile tsc =
      readProblemFile(std::string(STRIDE_SOURCE_DIR) + "/tests/data/qp_tsc_double_support.json");
  const DenseQpProblem p = toDense(tsc.problem);
  DenseQpSolver solver(p.dimensions());
  ASSERT_EQ(solver.solve(p), QpStatus::kSolved);  // first solve takes the pattern (allocates)
  const Eigen::VectorXd x_first = solver.result().x;
  {
    NoAllocationScope scope;
    ASSERT_EQ(solver.solve(p), QpStatus::kSolved);
    EXPECT_EQ(g_allocations.load(), 0);
  }
  // the Schur-complement route gives the same answer
  DenseQpSolver schur(p.dimensions());
  schur.settings().dense_factorization = DenseFactorization::kSchurCholesky;
  ASSERT_EQ(schur.solve(p), QpStatus::kSolved);
  EXPECT_LT((schur.result().x - x_first).lpNorm<Eigen::Infinity>(), 1e-4);
  EXPECT_NEAR(schur.result().objective, solver.result().objective,
              1e-6 * (1 + std::abs(solver.result().objective)));
}

TEST(QpStructure, SparseRouteFollowsAGrowingPattern) {
  // a new nonzero outside the first pattern is picked up (re-analysis), never silently dropped
  // x = 0 is feasible: b = 0 and −1 ≤ G x ≤ 1, with G zero in its left half at first
  DenseQpProblem p = testing::randomQp({.n = 30, .n_eq = 6, .n_ineq = 20, .seed = 12});
  p.b.setZero();
  p.G.leftCols(15).setZero();
  p.l.setConstant(-1.0);
  p.u.setConstant(1.0);
  p.x_lower.setConstant(-kInf);
  p.x_upper.setConstant(kInf);
  DenseQpSolver solver(p.dimensions());
  solver.settings().dense_factorization = DenseFactorization::kSparseLdl;
  ASSERT_EQ(solver.solve(p), QpStatus::kSolved);
  p.G(3, 2) = 0.7;
  p.G(5, 9) = -1.3;
  ASSERT_EQ(solver.solve(p), QpStatus::kSolved);
  const QpResult reference = solveQp(toSparse(p));
  ASSERT_EQ(reference.status, QpStatus::kSolved);
  EXPECT_LT((solver.result().x - reference.x).lpNorm<Eigen::Infinity>(), 1e-5);
  QpResult check = solver.result();
  evaluateKkt(p, check);
  EXPECT_LE(check.relative_primal_residual, 1e-6);
  EXPECT_LE(check.relative_dual_residual, 1e-6);
}

}  // namespace
}  // namespace stride::qp
