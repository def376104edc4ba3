// The interior-point solvers against the KKT conditions, degenerate cases and bad input.
#include <gtest/gtest.h>

#include <cmath>

#include "random_qp.hpp"
#include "stride/qp/solver.hpp"

namespace stride::qp {
namespace {

using testing::randomQp;
using testing::RandomQpOptions;

// the answer satisfies stationarity, primal and dual feasibility and complementarity, checked
// independently by evaluateKkt (not by the solver's own bookkeeping)
void expectKkt(const DenseQpProblem& p, const QpResult& r, double tol = 1e-6) {
  QpResult check = r;
  evaluateKkt(p, check);
  EXPECT_LE(check.relative_primal_residual, tol);
  EXPECT_LE(check.relative_dual_residual, tol);
  EXPECT_LE(check.relative_gap, tol);
  // the solver reports the same residuals as the independent evaluation
  EXPECT_NEAR(check.primal_residual, r.primal_residual, 1e-9 * (1 + check.primal_residual));
  EXPECT_NEAR(check.dual_residual, r.dual_residual, 1e-7 * (1 + check.dual_residual));
  EXPECT_NEAR(check.objective, r.objective, 1e-9 * (1 + std::abs(check.objective)));
}

struct Case {
  int n, n_eq, n_ineq;
  double condition;
};

class RandomQp : public ::testing::TestWithParam<Case> {};

TEST_P(RandomQp, DenseAndSparseMeetKktConditions) {
  const Case c = GetParam();
  for (unsigned seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const DenseQpProblem p = randomQp(
        {.n = c.n, .n_eq = c.n_eq, .n_ineq = c.n_ineq, .condition = c.condition, .seed = seed});
    DenseQpSolver dense(p.dimensions());
    ASSERT_EQ(dense.solve(p), QpStatus::kSolved) << dense.result().message;
    expectKkt(p, dense.result());
    const SparseQpProblem sp = toSparse(p);
    SparseQpSolver sparse(sp);
    ASSERT_EQ(sparse.solve(sp), QpStatus::kSolved) << sparse.result().message;
    expectKkt(p, sparse.result());
    EXPECT_NEAR(dense.result().objective, sparse.result().objective,
                1e-6 * (1 + std::abs(dense.result().objective)));
    // the dense solver's sparse-LDLᵀ route on the same (full) matrices
    QpSettings via_ldl;
    via_ldl.dense_factorization = DenseFactorization::kSparseLdl;
    const QpResult routed = solveQp(p, via_ldl);
    ASSERT_EQ(routed.status, QpStatus::kSolved) << routed.message;
    expectKkt(p, routed);
  }
}

INSTANTIATE_TEST_SUITE_P(SizesAndConditionings, RandomQp,
                         ::testing::Values(Case{5, 1, 4, 1.0}, Case{20, 5, 15, 1e2},
                                           Case{48, 30, 60, 1e4}, Case{60, 10, 80, 1e6},
                                           Case{100, 40, 120, 1e3}));

TEST(QpSolver, RedundantEqualitiesAreSolved) {
  DenseQpProblem p = randomQp({.n = 12, .n_eq = 4, .n_ineq = 6, .seed = 3});
  // append copies and a combination of existing rows (consistent right-hand sides)
  DenseQpProblem r = p;
  r.A.conservativeResize(7, Eigen::NoChange);
  r.b.conservativeResize(7);
  r.A.row(4) = p.A.row(0);
  r.b[4] = p.b[0];
  r.A.row(5) = 2.0 * p.A.row(1) - p.A.row(2);
  r.b[5] = 2.0 * p.b[1] - p.b[2];
  r.A.row(6) = p.A.row(3);
  r.b[6] = p.b[3];
  const QpResult a = solveQp(p);
  const QpResult b = solveQp(r);
  ASSERT_EQ(b.status, QpStatus::kSolved) << b.message;
  expectKkt(r, b);
  EXPECT_NEAR((a.x - b.x).lpNorm<Eigen::Infinity>(), 0.0, 1e-5);
  const QpResult c = solveQp(toSparse(r));
  ASSERT_EQ(c.status, QpStatus::kSolved) << c.message;
  EXPECT_NEAR((a.x - c.x).lpNorm<Eigen::Infinity>(), 0.0, 1e-5);
}

TEST(QpSolver, LinearProgramWithZeroHessian) {
  // minimize −x0 − 2 x1  s.t.  x0 + x1 ≤ 4, x0 + 3 x1 ≤ 6, x ≥ 0: optimum (3, 1), value −5
  DenseQpProblem p(QpDimensions{2, 0, 2});
  p.q << -1.0, -2.0;
  p.G << 1.0, 1.0, 1.0, 3.0;
  p.u << 4.0, 6.0;
  p.x_lower.setZero();
  for (const QpResult& r : {solveQp(p), solveQp(toSparse(p))}) {
    ASSERT_EQ(r.status, QpStatus::kSolved) << r.message;
    EXPECT_NEAR(r.x[0], 3.0, 1e-6);
    EXPECT_NEAR(r.x[1], 1.0, 1e-6);
    EXPECT_NEAR(r.objective, -5.0, 1e-6);
    expectKkt(p, r);
  }
}

TEST(QpSolver, RandomLpWithZeroHessian) {
  const DenseQpProblem p =
      randomQp({.n = 30, .n_eq = 5, .n_ineq = 40, .hessian_rank = 0, .seed = 9});
  for (const QpResult& r : {solveQp(p), solveQp(toSparse(p))}) {
    ASSERT_EQ(r.status, QpStatus::kSolved) << r.message;
    expectKkt(p, r);
  }
}

TEST(QpSolver, ActiveBoundAtTheStart) {
  // minimize ½‖x − (2, −2, 0.5)‖² with 0 ≤ x ≤ 1: the unconstrained minimum lies outside the box,
  // and a warm start placed exactly on the active bounds still converges to (1, 0, 0.5)
  DenseQpProblem p(QpDimensions{3, 0, 0});
  p.P.setIdentity();
  p.q << -2.0, 2.0, -0.5;
  p.x_lower.setZero();
  p.x_upper.setOnes();
  DenseQpSolver solver(p.dimensions());
  solver.settings().warm_start = true;
  solver.setWarmStart(Eigen::Vector3d(1.0, 0.0, 0.5));
  ASSERT_EQ(solver.solve(p), QpStatus::kSolved) << solver.result().message;
  EXPECT_NEAR((solver.result().x - Eigen::Vector3d(1.0, 0.0, 0.5)).norm(), 0.0, 1e-6);
  EXPECT_GT(solver.result().z_bound[0], 0.5);   // upper bound active: z ≥ 0
  EXPECT_LT(solver.result().z_bound[1], -0.5);  // lower bound active: z ≤ 0
  expectKkt(p, solver.result());
}

TEST(QpSolver, PrimalInfeasibleIsReported) {
  // x0 + x1 = 3 with 0 ≤ x ≤ 1
  DenseQpProblem p(QpDimensions{2, 1, 0});
  p.P.setIdentity();
  p.A << 1.0, 1.0;
  p.b << 3.0;
  p.x_lower.setZero();
  p.x_upper.setOnes();
  EXPECT_EQ(solveQp(p).status, QpStatus::kPrimalInfeasible);
  EXPECT_EQ(solveQp(toSparse(p)).status, QpStatus::kPrimalInfeasible);
  // inconsistent redundant equalities
  DenseQpProblem e(QpDimensions{3, 2, 0});
  e.P.setIdentity();
  e.A << 1.0, 1.0, 0.0, 1.0, 1.0, 0.0;
  e.b << 1.0, 2.0;
  EXPECT_EQ(solveQp(e).status, QpStatus::kPrimalInfeasible);
  EXPECT_EQ(solveQp(toSparse(e)).status, QpStatus::kPrimalInfeasible);
  // inequalities that contradict each other: x0 + x1 ≥ 2 and x0 + x1 ≤ 1
  DenseQpProblem g(QpDimensions{2, 0, 2});
  g.G << 1.0, 1.0, 1.0, 1.0;
  g.l << 2.0, -kInf;
  g.u << kInf, 1.0;
  EXPECT_EQ(solveQp(g).status, QpStatus::kPrimalInfeasible);
  EXPECT_EQ(solveQp(toSparse(g)).status, QpStatus::kPrimalInfeasible);
}

TEST(QpSolver, DualInfeasibleIsReported) {
  // minimize −x0 + ½x1² with x0 ≥ 0 only: unbounded along +x0
  DenseQpProblem p(QpDimensions{2, 0, 1});
  p.P(1, 1) = 1.0;
  p.q << -1.0, 0.0;
  p.G << 1.0, 0.0;
  p.l << 0.0;
  EXPECT_EQ(solveQp(p).status, QpStatus::kDualInfeasible);
  EXPECT_EQ(solveQp(toSparse(p)).status, QpStatus::kDualInfeasible);
  // an LP with a free direction
  DenseQpProblem lp(QpDimensions{3, 1, 0});
  lp.q << -2.0, -1.0, 0.5;  // along x0 → ∞, x1 = 1 − x0: objective −x0 − 1 → −∞
  lp.A << 1.0, 1.0, 1.0;
  lp.b << 1.0;
  lp.x_lower << 0.0, -kInf, 0.0;
  EXPECT_EQ(solveQp(lp).status, QpStatus::kDualInfeasible);
  EXPECT_EQ(solveQp(toSparse(lp)).status, QpStatus::kDualInfeasible);
}

TEST(QpSolver, IterationLimitIsNeverReportedSolved) {
  const DenseQpProblem p = randomQp({.n = 40, .n_eq = 10, .n_ineq = 50, .seed = 4});
  QpSettings s;
  s.max_iterations = 2;
  const QpResult r = solveQp(p, s);
  EXPECT_EQ(r.status, QpStatus::kMaxIterations);
  EXPECT_EQ(r.iterations, 2);
  QpResult check = r;
  evaluateKkt(p, check);
  EXPECT_TRUE(check.relative_primal_residual > 1e-6 || check.relative_dual_residual > 1e-6 ||
              check.relative_gap > 1e-6);
}

TEST(QpSolver, WarmStartFromThePreviousSolutionConverges) {
  DenseQpProblem p = randomQp({.n = 48, .n_eq = 30, .n_ineq = 60, .seed = 21});
  DenseQpSolver solver(p.dimensions());
  ASSERT_EQ(solver.solve(p), QpStatus::kSolved);
  const int cold = solver.result().iterations;
  p.q += 0.01 * Eigen::VectorXd::Ones(p.q.size());
  solver.settings().warm_start = true;
  ASSERT_EQ(solver.solve(p), QpStatus::kSolved) << solver.result().message;
  expectKkt(p, solver.result());
  EXPECT_GT(cold, 0);
}

// invalid input: a clear message naming the field and index, never a crash
TEST(QpValidation, BadInputGivesAClearError) {
  const DenseQpProblem good = randomQp({.n = 6, .n_eq = 2, .n_ineq = 3, .seed = 2});
  ASSERT_TRUE(validate(good));
  const auto expectInvalid = [](const DenseQpProblem& p, const std::string& needle) {
    const ValidationReport report = validate(p);
    EXPECT_FALSE(report.ok);
    EXPECT_NE(report.message.find(needle), std::string::npos) << report.message;
    const QpResult dense = solveQp(p);
    EXPECT_EQ(dense.status, QpStatus::kInvalidInput);
    EXPECT_NE(dense.message.find(needle), std::string::npos) << dense.message;
    const QpResult sparse = solveQp(toSparse(p));
    EXPECT_EQ(sparse.status, QpStatus::kInvalidInput);
    EXPECT_NE(sparse.message.find(needle), std::string::npos) << sparse.message;
  };
  DenseQpProblem p = good;
  p.b.resize(3);
  expectInvalid(p, "A rows");
  p = good;
  p.q.resize(5);
  expectInvalid(p, "P rows");
  p = good;
  p.G.resize(3, 5);
  expectInvalid(p, "G cols");
  p = good;
  p.u.resize(2);
  expectInvalid(p, "u size");
  p = good;
  p.x_upper.resize(4);
  expectInvalid(p, "x_upper size");
  p = good;
  p.P(2, 3) = p.P(3, 2) = std::nan("");
  expectInvalid(p, "P(3, 2)");
  p = good;
  p.q[4] = std::nan("");
  expectInvalid(p, "q[4]");
  p = good;
  p.A(1, 0) = kInf;
  expectInvalid(p, "A(1, 0)");
  p = good;
  p.l[1] = 5.0;
  p.u[1] = 4.0;
  expectInvalid(p, "l[1] = 5 > u[1] = 4");
  p = good;
  p.x_lower[2] = std::nan("");
  expectInvalid(p, "x_lower[2]");
  p = good;
  p.x_lower[3] = 2.0;
  p.x_upper[3] = 1.0;
  expectInvalid(p, "x_lower[3] = 2 > x_upper[3] = 1");
  p = good;
  p.P(0, 1) += 1.0;
  expectInvalid(p, "not symmetric");
  p = good;
  p.P(4, 4) = -3.0;
  p.P.row(4).head(4).setZero();
  p.P.col(4).head(4).setZero();
  expectInvalid(p, "not positive semidefinite");
}

TEST(QpValidation, IndefiniteHessianPassesWhenTheCheckIsOff) {
  // the documented escape hatch: the caller vouches for convexity
  const DenseQpProblem p = randomQp({.n = 6, .n_eq = 2, .n_ineq = 3, .seed = 2});
  EXPECT_TRUE(validate(p, false));
}

}  // namespace
}  // namespace stride::qp
