// Scale robustness (issue #18 §2): every committed problem file, with P and q multiplied by 1e-3,
// 1, 1e3, 1e6 and the rows of A, b, G, l, u by 1e-3, 1, 1e3, has the same solution x; every solver
// must find it, and a `solved` must meet the tolerances on the original problem. Before the
// equilibration and the componentwise solved test, qp_mpc_from_planner.json with the cost ×1e3 and
// the rows ×1e-3 was reported solved 41 away from its answer, and the cost ×1e4 ended in
// numerical_error (docs/qp.md, "Scale-robust solves").
#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "stride/qp/qp.hpp"

namespace stride::qp {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> committedProblems() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(fs::path(STRIDE_SOURCE_DIR) / "tests/data")) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("qp_", 0) == 0 && entry.path().extension() == ".json") {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

// the problem with the cost times `cost` and row i of A (G) times row_eq[i] (row_ineq[i])
SparseQpProblem scaled(const SparseQpProblem& p, double cost, const Eigen::VectorXd& row_eq,
                       const Eigen::VectorXd& row_ineq) {
  SparseQpProblem s = p;
  s.P *= cost;
  s.q *= cost;
  s.A = row_eq.asDiagonal() * p.A;
  s.b = row_eq.cwiseProduct(p.b);
  s.G = row_ineq.asDiagonal() * p.G;
  s.l = row_ineq.cwiseProduct(p.l);
  s.u = row_ineq.cwiseProduct(p.u);
  s.A.makeCompressed();
  s.G.makeCompressed();
  return s;
}

// the multipliers of the scaled problem mapped back to the original one (y = E ỹ / c, ...)
QpResult inOriginalUnits(const QpResult& r, double cost, const Eigen::VectorXd& row_eq,
                         const Eigen::VectorXd& row_ineq) {
  QpResult o = r;
  o.y_eq = row_eq.cwiseProduct(r.y_eq) / cost;
  o.z_ineq = row_ineq.cwiseProduct(r.z_ineq) / cost;
  o.z_bound = r.z_bound / cost;
  return o;
}

struct Variant {
  double cost{1.0};
  Eigen::VectorXd row_eq, row_ineq;
  std::string name;
};

// 4 cost factors × 3 uniform row factors, and two seeded row-by-row scalings in [1e-3, 1e3]
std::vector<Variant> variants(const QpDimensions& dims) {
  std::vector<Variant> out;
  for (double cost : {1e-3, 1.0, 1e3, 1e6}) {
    for (double rows : {1e-3, 1.0, 1e3}) {
      out.push_back({cost, Eigen::VectorXd::Constant(dims.n_eq, rows),
                     Eigen::VectorXd::Constant(dims.n_ineq, rows),
                     "cost x" + std::to_string(cost) + ", rows x" + std::to_string(rows)});
    }
  }
  std::mt19937 rng(18);
  std::uniform_real_distribution<double> exponent(-3.0, 3.0);
  for (int k = 0; k < 2; ++k) {
    Variant v{k == 0 ? 1.0 : 1e6, Eigen::VectorXd(dims.n_eq), Eigen::VectorXd(dims.n_ineq),
              "rows x 10^U(-3, 3), seed 18 draw " + std::to_string(k)};
    for (Eigen::Index i = 0; i < v.row_eq.size(); ++i) v.row_eq[i] = std::pow(10.0, exponent(rng));
    for (Eigen::Index i = 0; i < v.row_ineq.size(); ++i)
      v.row_ineq[i] = std::pow(10.0, exponent(rng));
    out.push_back(std::move(v));
  }
  return out;
}

// Each variant is solved (all of them are, measured), to the same x as the unscaled problem's
// solve at 1e-10, and its answer meets the tolerances as a point of the original problem.
template <class Solve>
void expectScaleRobust(const char* solver_name, Solve&& solve, double x_tolerance,
                       const std::vector<fs::path>& files = committedProblems()) {
  for (const fs::path& path : files) {
    SCOPED_TRACE(std::string(solver_name) + " on " + path.filename().string());
    const SparseQpProblem original = readProblemFile(path).problem;
    QpSettings tight;
    tight.primal_tolerance = tight.dual_tolerance = tight.gap_tolerance = 1e-10;
    tight.max_iterations = 200;
    const QpResult reference = solveQp(original, tight);
    ASSERT_EQ(reference.status, QpStatus::kSolved) << reference.message;
    int unscaled_iterations = -1;
    for (const Variant& v : variants(original.dimensions())) {
      SCOPED_TRACE(v.name);
      const QpResult r = solve(scaled(original, v.cost, v.row_eq, v.row_ineq));
      ASSERT_EQ(r.status, QpStatus::kSolved) << r.message;
      EXPECT_LE((r.x - reference.x).lpNorm<Eigen::Infinity>(), x_tolerance);
      QpResult check = inOriginalUnits(r, v.cost, v.row_eq, v.row_ineq);
      evaluateKkt(original, check);
      const QpSettings defaults;
      EXPECT_LE(check.relative_primal_residual, defaults.primal_tolerance);
      EXPECT_LE(check.relative_dual_residual, defaults.dual_tolerance);
      EXPECT_LE(check.relative_gap, defaults.gap_tolerance);
      EXPECT_LE(check.relative_row_complementarity, defaults.gap_tolerance);
      // the equilibrated problem is the same whatever the scaling: so are the iterates
      if (unscaled_iterations < 0) unscaled_iterations = r.iterations;
      EXPECT_NEAR(r.iterations, unscaled_iterations, 1);
    }
  }
}

TEST(QpScaling, SparseInteriorPointGivesTheSameAnswerAtEveryScale) {
  // measured: at most 6.0e-5 from the 1e-10 solve (qp_mpc_turn_tick49.json)
  expectScaleRobust(
      "SparseQpSolver", [](const SparseQpProblem& p) { return solveQp(p); }, 1.2e-4);
}

TEST(QpScaling, DenseInteriorPointGivesTheSameAnswerAtEveryScale) {
  // the dense Schur route (a baseline; 300 × 300 Cholesky factorizations on the MPC) on the two
  // benchmark problems only, to keep the test near a second
  QpSettings schur;
  schur.dense_factorization = DenseFactorization::kSchurCholesky;
  const fs::path data = fs::path(STRIDE_SOURCE_DIR) / "tests/data";
  expectScaleRobust("DenseQpSolver (Schur)",
                    [&](const SparseQpProblem& p) { return solveQp(toDense(p), schur); }, 1.2e-4,
                    {data / "qp_mpc_midstance.json", data / "qp_tsc_double_support.json"});
}

TEST(QpScaling, ActiveSetGivesTheSameAnswerAtEveryScale) {
  // where the active set answers itself (every file but qp_mpc_midstance.json) it is exact
  // (measured 6e-9 from the 1e-10 interior-point solve); on qp_mpc_midstance.json it hands over to
  // the interior point (one δc component has no curvature), for every scaling alike
  expectScaleRobust(
      "ActiveSetQpSolver",
      [](const SparseQpProblem& p) {
        ActiveSetQpSolver solver(p.dimensions());
        (void)solver.solve(toDense(p));
        return solver.result();
      },
      1.2e-4);
}

TEST(QpScaling, ActiveSetAnswersTheTaskSpaceProblemItselfAtEveryScale) {
  const SparseQpProblem original =
      readProblemFile(fs::path(STRIDE_SOURCE_DIR) / "tests/data/qp_tsc_double_support.json")
          .problem;
  for (const Variant& v : variants(original.dimensions())) {
    SCOPED_TRACE(v.name);
    const DenseQpProblem p = toDense(scaled(original, v.cost, v.row_eq, v.row_ineq));
    ActiveSetQpSolver solver(p.dimensions());
    ASSERT_EQ(solver.solve(p), QpStatus::kSolved);
    EXPECT_EQ(solver.result().algorithm, QpAlgorithm::kActiveSet) << solver.lastFallbackReason();
  }
}

}  // namespace
}  // namespace stride::qp
