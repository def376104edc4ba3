// The dense active-set solver (Goldfarb–Idnani on the equality-reduced problem): its answers
// against the KKT conditions and the interior point, its degenerate cases, its hand-over to the
// interior point where it cannot answer, warm starts, and its allocation-free solve.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "no_allocation.hpp"
#include "random_qp.hpp"
#include "stride/qp/qp.hpp"

namespace stride::qp {
namespace {

using testing::g_allocations;
using testing::NoAllocationScope;
using testing::randomQp;
using testing::RandomQpOptions;

// the KKT conditions, checked independently by evaluateKkt (not by the solver's bookkeeping)
void expectKkt(const DenseQpProblem& p, const QpResult& r, double tol = 1e-9) {
  QpResult check = r;
  evaluateKkt(p, check);
  EXPECT_LE(check.relative_primal_residual, tol);
  EXPECT_LE(check.relative_dual_residual, tol);
  EXPECT_LE(check.relative_gap, tol);
  EXPECT_LE(check.relative_row_complementarity, tol);
  EXPECT_NEAR(check.relative_row_complementarity, r.relative_row_complementarity, 1e-12);
  EXPECT_NEAR(check.objective, r.objective, 1e-9 * (1 + std::abs(check.objective)));
}

// solved by the active set itself, not by its fallback
void expectSolvedByActiveSet(const ActiveSetQpSolver& solver) {
  EXPECT_EQ(solver.result().status, QpStatus::kSolved) << solver.result().message;
  EXPECT_EQ(solver.result().algorithm, QpAlgorithm::kActiveSet) << solver.lastFallbackReason();
}

// the interior point's answer to compare with: at tight tolerances where it gets there (it is the
// less exact of the two), else at its defaults
QpResult interiorPoint(const DenseQpProblem& p) {
  QpSettings s;
  s.primal_tolerance = s.dual_tolerance = s.gap_tolerance = 1e-10;
  s.max_iterations = 200;
  const QpResult tight = solveQp(p, s);
  return tight.status == QpStatus::kSolved ? tight : solveQp(p);
}

// A task-space-shaped problem: variables [a (k), τ (m)], rows M a − τ = h (τ appears in one row
// each: the column singletons), rows C a = c, a PD cost on a only, box bounds on a and τ and
// random two-sided rows on a. τ has no cost, as in the task-space QP.
DenseQpProblem torqueShapedQp(int k, int m, int n_contact, int n_ineq, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const int n = k + m;
  DenseQpProblem p(QpDimensions{n, m + n_contact, n_ineq});
  Eigen::MatrixXd W(k, k);
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j) W(i, j) = gauss(rng);
  p.P.topLeftCorner(k, k) = W.transpose() * W + 0.1 * Eigen::MatrixXd::Identity(k, k);
  for (int i = 0; i < k; ++i) p.q[i] = 10.0 * gauss(rng);
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < k; ++j) p.A(i, j) = gauss(rng);
    p.A(i, k + i) = -1.0;
    p.b[i] = gauss(rng);
  }
  for (int i = 0; i < n_contact; ++i) {
    for (int j = 0; j < k; ++j) p.A(m + i, j) = gauss(rng);
    p.b[m + i] = 0.1 * gauss(rng);
  }
  for (int i = 0; i < n_ineq; ++i) {
    for (int j = 0; j < k; ++j) p.G(i, j) = gauss(rng);
    p.l[i] = -1.0 - std::abs(gauss(rng));
    p.u[i] = 1.0 + std::abs(gauss(rng));
  }
  p.x_lower.head(k).setConstant(-0.5);
  p.x_upper.head(k).setConstant(0.5);
  p.x_lower.tail(m).setConstant(-3.0);
  p.x_upper.tail(m).setConstant(3.0);
  return p;
}

struct Case {
  int n, n_eq, n_ineq;
  double condition;
  bool bounds;
};

class ActiveSetRandomQp : public ::testing::TestWithParam<Case> {};

TEST_P(ActiveSetRandomQp, MeetsTheKktConditionsAndAgreesWithTheInteriorPoint) {
  const Case c = GetParam();
  for (unsigned seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const DenseQpProblem p = randomQp({.n = c.n,
                                       .n_eq = c.n_eq,
                                       .n_ineq = c.n_ineq,
                                       .condition = c.condition,
                                       .bounds = c.bounds,
                                       .seed = seed});
    ActiveSetQpSolver solver(p.dimensions());
    ASSERT_EQ(solver.solve(p), QpStatus::kSolved) << solver.result().message;
    expectSolvedByActiveSet(solver);
    expectKkt(p, solver.result(), 1e-8);
    const QpResult ipm = interiorPoint(p);
    ASSERT_EQ(ipm.status, QpStatus::kSolved);
    // a strictly convex problem has one solution; the interior point's error in x grows with the
    // square root of P's conditioning
    EXPECT_LT((solver.result().x - ipm.x).lpNorm<Eigen::Infinity>(),
              1e-5 * std::sqrt(c.condition) * (1.0 + ipm.x.lpNorm<Eigen::Infinity>()));
    EXPECT_NEAR(solver.result().objective, ipm.objective, 1e-6 * (1.0 + std::abs(ipm.objective)));
    // and it is the better of the two
    EXPECT_LE(solver.result().objective, ipm.objective + 1e-9 * (1.0 + std::abs(ipm.objective)));
  }
}

INSTANTIATE_TEST_SUITE_P(SizesAndConditionings, ActiveSetRandomQp,
                         ::testing::Values(Case{5, 1, 4, 1.0, true}, Case{20, 5, 15, 1e2, true},
                                           Case{48, 30, 60, 1e4, true},
                                           Case{60, 10, 80, 1e6, false}, Case{30, 0, 40, 1e2, true},
                                           Case{100, 40, 120, 1e3, true}));

TEST(ActiveSet, TorqueShapedProblemsUseTheSingletonColumns) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const DenseQpProblem p = torqueShapedQp(24, 18, 12, 20, seed);
    ActiveSetQpSolver solver(p.dimensions());
    ASSERT_EQ(solver.solve(p), QpStatus::kSolved) << solver.result().message;
    expectSolvedByActiveSet(solver);
    expectKkt(p, solver.result());
    const QpResult ipm = interiorPoint(p);
    ASSERT_EQ(ipm.status, QpStatus::kSolved);
    EXPECT_LT((solver.result().x - ipm.x).lpNorm<Eigen::Infinity>(), 1e-5);
    EXPECT_GT(solver.result().active_constraints, 0);  // the bounds are meant to bite
  }
}

TEST(ActiveSet, CommittedTaskSpaceProblemMatchesTheStoredAnswer) {
  const ProblemFile file =
      readProblemFile(std::string(STRIDE_SOURCE_DIR) + "/tests/data/qp_tsc_double_support.json");
  const DenseQpProblem p = toDense(file.problem);
  ActiveSetQpSolver solver(p.dimensions());
  ASSERT_EQ(solver.solve(p), QpStatus::kSolved);
  expectSolvedByActiveSet(solver);
  expectKkt(p, solver.result(), 1e-12);
  ASSERT_TRUE(file.answer.has_value());
  // the stored answer is the interior point's, exact to its 1e-6 tolerances
  EXPECT_LT((solver.result().x - file.answer->x).lpNorm<Eigen::Infinity>(), 1e-3);
  EXPECT_LE(solver.result().objective, file.answer->objective + 1e-4);
}

TEST(ActiveSet, RedundantEqualitiesAreSolvedByTheActiveSet) {
  const DenseQpProblem p = randomQp({.n = 12, .n_eq = 4, .n_ineq = 6, .seed = 3});
  DenseQpProblem r = p;
  r.A.conservativeResize(7, Eigen::NoChange);
  r.b.conservativeResize(7);
  r.A.row(4) = p.A.row(0);
  r.b[4] = p.b[0];
  r.A.row(5) = 2.0 * p.A.row(1) - p.A.row(2);
  r.b[5] = 2.0 * p.b[1] - p.b[2];
  r.A.row(6) = p.A.row(3);
  r.b[6] = p.b[3];
  ActiveSetQpSolver a(p.dimensions()), b(r.dimensions());
  ASSERT_EQ(a.solve(p), QpStatus::kSolved);
  ASSERT_EQ(b.solve(r), QpStatus::kSolved);
  expectSolvedByActiveSet(b);
  expectKkt(r, b.result());
  EXPECT_LT((a.result().x - b.result().x).lpNorm<Eigen::Infinity>(), 1e-9);
}

TEST(ActiveSet, LinearlyDependentActiveConstraintsTakeADualStep) {
  // minimize ½‖x‖² s.t. x0 ≥ 1, x1 ≥ 1, x0 + x1 ≥ 3 (the third normal is the sum of the other
  // two). Warm-started with {x0 ≥ 1, x1 ≥ 1} active, the third constraint enters while both are
  // active, so the method must drop one by a pure dual step. Answer (1.5, 1.5), only row 2
  // active.
  DenseQpProblem p(QpDimensions{2, 0, 3});
  p.P.setIdentity();
  p.G << 1.0, 0.0, 0.0, 1.0, 1.0, 1.0;
  p.l << 1.0, 1.0, 1.0;  // first with the third row loose: the active set is rows 0, 1
  ActiveSetQpSolver solver(p.dimensions());
  ASSERT_EQ(solver.solve(p), QpStatus::kSolved);
  EXPECT_EQ(solver.result().active_constraints, 2);
  solver.settings().warm_start = true;
  p.l[2] = 3.0;
  ASSERT_EQ(solver.solve(p), QpStatus::kSolved);
  expectSolvedByActiveSet(solver);
  EXPECT_NEAR((solver.result().x - Eigen::Vector2d(1.5, 1.5)).norm(), 0.0, 1e-12);
  EXPECT_EQ(solver.result().active_constraints, 1);
  EXPECT_NEAR(solver.result().z_ineq[2], -1.5, 1e-12);  // lower side active: z ≤ 0
  expectKkt(p, solver.result());
}

TEST(ActiveSet, ActiveBoundsAtTheUnconstrainedMinimumGiveTheRightSigns) {
  DenseQpProblem p(QpDimensions{3, 0, 0});
  p.P.setIdentity();
  p.q << -2.0, 2.0, -0.5;
  p.x_lower.setZero();
  p.x_upper.setOnes();
  ActiveSetQpSolver solver(p.dimensions());
  ASSERT_EQ(solver.solve(p), QpStatus::kSolved);
  expectSolvedByActiveSet(solver);
  EXPECT_NEAR((solver.result().x - Eigen::Vector3d(1.0, 0.0, 0.5)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(solver.result().z_bound[0], 1.0, 1e-12);   // upper bound active: z ≥ 0
  EXPECT_NEAR(solver.result().z_bound[1], -2.0, 1e-12);  // lower bound active: z ≤ 0
  EXPECT_EQ(solver.result().z_bound[2], 0.0);
  expectKkt(p, solver.result());
}

TEST(ActiveSet, EqualitiesThatFixEveryVariable) {
  DenseQpProblem p(QpDimensions{2, 2, 1});
  p.P.setIdentity();
  p.A << 1.0, 1.0, 1.0, -1.0;
  p.b << 1.0, 0.0;
  p.G << 1.0, 0.0;
  p.u << 2.0;
  ActiveSetQpSolver solver(p.dimensions());
  ASSERT_EQ(solver.solve(p), QpStatus::kSolved);
  expectSolvedByActiveSet(solver);
  EXPECT_NEAR((solver.result().x - Eigen::Vector2d(0.5, 0.5)).norm(), 0.0, 1e-12);
  expectKkt(p, solver.result());
  // the fixed point violates x0 ≤ 0.2: infeasible, and said so by the interior point
  p.u << 0.2;
  EXPECT_EQ(solver.solve(p), QpStatus::kPrimalInfeasible);
  EXPECT_EQ(solver.result().algorithm, QpAlgorithm::kInteriorPoint);
}

TEST(ActiveSet, InfeasibleProblemsAreHandedToTheInteriorPointWhichProvesIt) {
  // inequalities that contradict each other: x0 + x1 ≥ 2 and x0 + x1 ≤ 1
  DenseQpProblem g(QpDimensions{2, 0, 2});
  g.P.setIdentity();
  g.G << 1.0, 1.0, 1.0, 1.0;
  g.l << 2.0, -kInf;
  g.u << kInf, 1.0;
  ActiveSetQpSolver solver(g.dimensions());
  EXPECT_EQ(solver.solve(g), QpStatus::kPrimalInfeasible);
  EXPECT_EQ(solver.result().algorithm, QpAlgorithm::kInteriorPoint);
  EXPECT_NE(solver.lastFallbackReason().find("infeasible"), std::string::npos)
      << solver.lastFallbackReason();
  EXPECT_EQ(solver.fallbacks(), 1);
  // an equality against the bounds: x0 + x1 = 3 with 0 ≤ x ≤ 1
  DenseQpProblem p(QpDimensions{2, 1, 0});
  p.P.setIdentity();
  p.A << 1.0, 1.0;
  p.b << 3.0;
  p.x_lower.setZero();
  p.x_upper.setOnes();
  ActiveSetQpSolver bounded(p.dimensions());
  EXPECT_EQ(bounded.solve(p), QpStatus::kPrimalInfeasible);
  // inconsistent equalities
  DenseQpProblem e(QpDimensions{3, 2, 0});
  e.P.setIdentity();
  e.A << 1.0, 1.0, 0.0, 1.0, 1.0, 0.0;
  e.b << 1.0, 2.0;
  ActiveSetQpSolver inconsistent(e.dimensions());
  EXPECT_EQ(inconsistent.solve(e), QpStatus::kPrimalInfeasible);
  EXPECT_NE(inconsistent.lastFallbackReason().find("equalities"), std::string::npos)
      << inconsistent.lastFallbackReason();
}

TEST(ActiveSet, ProblemsWithoutCurvatureGoToTheInteriorPoint) {
  // an LP: minimize −x0 − 2 x1  s.t.  x0 + x1 ≤ 4, x0 + 3 x1 ≤ 6, x ≥ 0 → (3, 1)
  DenseQpProblem lp(QpDimensions{2, 0, 2});
  lp.q << -1.0, -2.0;
  lp.G << 1.0, 1.0, 1.0, 3.0;
  lp.u << 4.0, 6.0;
  lp.x_lower.setZero();
  ActiveSetQpSolver solver(lp.dimensions());
  ASSERT_EQ(solver.solve(lp), QpStatus::kSolved);
  EXPECT_EQ(solver.result().algorithm, QpAlgorithm::kInteriorPoint);
  EXPECT_NE(solver.lastFallbackReason().find("positive definite"), std::string::npos);
  EXPECT_NEAR(solver.result().x[0], 3.0, 1e-6);
  EXPECT_NEAR(solver.result().x[1], 1.0, 1e-6);
  // unbounded below: minimize −x0 + ½x1² with x0 ≥ 0
  DenseQpProblem u(QpDimensions{2, 0, 1});
  u.P(1, 1) = 1.0;
  u.q << -1.0, 0.0;
  u.G << 1.0, 0.0;
  u.l << 0.0;
  ActiveSetQpSolver unbounded(u.dimensions());
  EXPECT_EQ(unbounded.solve(u), QpStatus::kDualInfeasible);
}

TEST(ActiveSet, CurvatureOnlyInTheNullSpaceIsEnough) {
  // P is singular (no cost on x2), but x2 = x0 + x1 is fixed by the equality, so the reduced
  // Hessian is positive definite and the active set answers
  DenseQpProblem p(QpDimensions{3, 1, 0});
  p.P.diagonal() << 1.0, 2.0, 0.0;
  p.q << -1.0, 0.0, 0.0;
  p.A << 1.0, 1.0, -1.0;
  p.x_upper << 0.5, kInf, kInf;
  ActiveSetQpSolver solver(p.dimensions());
  ASSERT_EQ(solver.solve(p), QpStatus::kSolved);
  expectSolvedByActiveSet(solver);
  EXPECT_NEAR((solver.result().x - Eigen::Vector3d(0.5, 0.0, 0.5)).norm(), 0.0, 1e-12);
  expectKkt(p, solver.result());
}

TEST(ActiveSet, WarmStartsAlongASequenceGiveTheColdAnswers) {
  DenseQpProblem p = torqueShapedQp(24, 18, 12, 20, 11);
  const Eigen::VectorXd q0 = p.q;
  const Eigen::MatrixXd A0 = p.A;
  ActiveSetQpSolver warm(p.dimensions()), cold(p.dimensions());
  warm.settings().warm_start = true;
  std::mt19937 rng(5);
  std::normal_distribution<double> gauss(0.0, 1.0);
  int total_warm = 0, total_cold = 0;
  for (int tick = 0; tick < 200; ++tick) {
    // the references and the configuration drift as they do from one control tick to the next
    for (int i = 0; i < p.q.size(); ++i) p.q[i] = q0[i] * (1.0 + 0.3 * std::sin(0.05 * tick + i));
    for (int i = 0; i < 18; ++i) p.A(i, i % 24) = A0(i, i % 24) + 0.2 * std::sin(0.03 * tick);
    ASSERT_EQ(warm.solve(p), QpStatus::kSolved) << "tick " << tick;
    ASSERT_EQ(cold.solve(p), QpStatus::kSolved) << "tick " << tick;
    ASSERT_EQ(warm.result().algorithm, QpAlgorithm::kActiveSet) << warm.lastFallbackReason();
    EXPECT_LT((warm.result().x - cold.result().x).lpNorm<Eigen::Infinity>(), 1e-9)
        << "tick " << tick;
    total_warm += warm.result().iterations;
    total_cold += cold.result().iterations;
  }
  EXPECT_LE(total_warm, total_cold);
}

TEST(ActiveSet, BadInputGivesAClearError) {
  DenseQpProblem p(QpDimensions{2, 0, 0});
  p.P.setIdentity();
  p.q << 1.0, std::nan("");
  ActiveSetQpSolver solver(p.dimensions());
  EXPECT_EQ(solver.solve(p), QpStatus::kInvalidInput);
  EXPECT_NE(solver.result().message.find("q[1]"), std::string::npos) << solver.result().message;
  DenseQpProblem indefinite(QpDimensions{2, 0, 0});
  indefinite.P.diagonal() << 1.0, -1.0;
  EXPECT_EQ(solver.solve(indefinite), QpStatus::kInvalidInput);
  EXPECT_NE(solver.result().message.find("positive semidefinite"), std::string::npos)
      << solver.result().message;
}

TEST(ActiveSet, SolveDoesNotAllocate) {
  const ProblemFile file =
      readProblemFile(std::string(STRIDE_SOURCE_DIR) + "/tests/data/qp_tsc_double_support.json");
  DenseQpProblem p = toDense(file.problem);
  ActiveSetQpSolver solver(p.dimensions());
  solver.settings().check_convexity =
      false;  // the convexity check is validate()'s, which allocates
  ASSERT_EQ(solver.solve(p), QpStatus::kSolved);  // the first solve takes the patterns
  const Eigen::VectorXd q0 = p.q;
  {
    NoAllocationScope scope;
    for (int tick = 0; tick < 20; ++tick) {
      solver.settings().warm_start = tick % 2 == 1;
      p.q = q0 * (1.0 + 1e-2 * std::sin(tick));
      ASSERT_EQ(solver.solve(p), QpStatus::kSolved);
      ASSERT_EQ(solver.result().algorithm, QpAlgorithm::kActiveSet);
    }
    EXPECT_EQ(g_allocations.load(), 0);
  }
}

}  // namespace
}  // namespace stride::qp
