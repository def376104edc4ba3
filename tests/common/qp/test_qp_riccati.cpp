// The Riccati path of SparseQpSolver (setStageStructure) against the sparse LDLᵀ path on the
// committed MPC problems: same status, same answer to near the solver tolerance, no allocation.
#include <gtest/gtest.h>

#include <string>

#include "no_allocation.hpp"
#include "stride/qp/qp.hpp"

namespace stride::qp {
namespace {

using testing::g_allocations;
using testing::NoAllocationScope;

// the MPC's layout: z = [u_0, x_1, u_1, x_2, …, u_{N−1}, x_N, δc_1, δc_2], nx = 15, nu = 6
StageStructure mpcStructure(int N) {
  StageStructure s;
  s.nx = 15;
  s.nu = 6;
  s.np = 6;
  for (int k = 0; k < N; ++k) {
    s.u_start.push_back(k * 21);
    s.x_start.push_back(k * 21 + 6);
  }
  s.p_start = N * 21;
  return s;
}

SparseQpProblem load(const char* name) {
  return readProblemFile(std::string(STRIDE_SOURCE_DIR) + "/tests/data/" + name).problem;
}

constexpr const char* kMpcFiles[] = {"qp_mpc_midstance.json", "qp_mpc_from_planner.json",
                                     "qp_mpc_turn_tick49.json", "qp_mpc_turn_tick50.json"};

TEST(QpRiccati, AcceptsTheMpcStructureAndRejectsAWrongOne) {
  const SparseQpProblem p = load("qp_mpc_midstance.json");
  SparseQpSolver solver(p);
  EXPECT_FALSE(solver.usesRiccati());
  StageStructure wrong = mpcStructure(14);
  wrong.x_start[3] += 1;  // overlaps u_4's columns
  EXPECT_FALSE(solver.setStageStructure(wrong).empty());
  EXPECT_FALSE(solver.usesRiccati());
  EXPECT_EQ(solver.setStageStructure(mpcStructure(14)), "");
  EXPECT_TRUE(solver.usesRiccati());
  solver.clearStageStructure();
  EXPECT_FALSE(solver.usesRiccati());
}

// Measured (20:5x UTC): the two paths' answers differ by at most ~1e-7 in x (N, m, rad) at the
// MPC's tolerance 1e-6, with the same iteration count ±1; bounded at 1e-5.
TEST(QpRiccati, SameAnswersAsTheSparseLdlOnTheCommittedMpcProblems) {
  QpSettings settings;
  settings.check_convexity = false;
  for (const char* name : kMpcFiles) {
    const SparseQpProblem p = load(name);
    SparseQpSolver ldl(p, settings);
    SparseQpSolver riccati(p, settings);
    ASSERT_EQ(riccati.setStageStructure(mpcStructure(14)), "") << name;
    ASSERT_EQ(ldl.solve(p), QpStatus::kSolved) << name;
    ASSERT_EQ(riccati.solve(p), QpStatus::kSolved) << name << ": " << riccati.result().message;
    const QpResult& a = ldl.result();
    const QpResult& b = riccati.result();
    EXPECT_LT((a.x - b.x).lpNorm<Eigen::Infinity>(), 1e-5) << name;
    EXPECT_NEAR(a.objective, b.objective, 1e-7 * std::abs(a.objective)) << name;
    EXPECT_NEAR(a.iterations, b.iterations, 1) << name;
    EXPECT_LE(b.relative_primal_residual, settings.primal_tolerance) << name;
    EXPECT_LE(b.relative_dual_residual, settings.dual_tolerance) << name;
  }
}

TEST(QpRiccati, TightToleranceAgreesWithTheLdl) {
  // at 1e-9 both paths converge to the same point: the difference is the solver's, not the path's
  QpSettings tight;
  tight.primal_tolerance = tight.dual_tolerance = tight.gap_tolerance = 1e-9;
  for (const char* name : kMpcFiles) {
    const SparseQpProblem p = load(name);
    SparseQpSolver ldl(p, tight);
    SparseQpSolver riccati(p, tight);
    ASSERT_EQ(riccati.setStageStructure(mpcStructure(14)), "") << name;
    ASSERT_EQ(ldl.solve(p), QpStatus::kSolved) << name;
    ASSERT_EQ(riccati.solve(p), QpStatus::kSolved) << name << ": " << riccati.result().message;
    EXPECT_LT((ldl.result().x - riccati.result().x).lpNorm<Eigen::Infinity>(), 1e-6) << name;
  }
}

TEST(QpRiccati, InfeasibleMpcIsReportedInfeasible) {
  // the terrain plane 1 m above the stance foot: |δc_z| ≤ 0.3 m cannot reach it
  SparseQpProblem bad = load("qp_mpc_midstance.json");
  bad.b[bad.b.size() - 1] = 1.0;
  SparseQpSolver riccati(bad);
  ASSERT_EQ(riccati.setStageStructure(mpcStructure(14)), "");
  EXPECT_EQ(riccati.solve(bad), QpStatus::kPrimalInfeasible);
}

TEST(QpRiccati, SolveDoesNotAllocate) {
  const SparseQpProblem p = load("qp_mpc_from_planner.json");
  SparseQpSolver riccati(p);
  ASSERT_EQ(riccati.setStageStructure(mpcStructure(14)), "");
  {
    NoAllocationScope scope;
    ASSERT_EQ(riccati.solve(p), QpStatus::kSolved);
    EXPECT_EQ(g_allocations.load(), 0);
  }
}

}  // namespace
}  // namespace stride::qp
