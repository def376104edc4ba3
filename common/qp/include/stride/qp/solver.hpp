// stride's QP solvers: a primal-dual interior-point method with Mehrotra's predictor-corrector
// (Mehrotra 1992; Nocedal & Wright 2006, §16.6), on a dense or a sparse KKT factorization.
//
// A solver is sized once: the constructor (or setup()) allocates the whole workspace, and solve()
// on a problem of the same dimensions (and, for the sparse solver, the same sparsity pattern)
// does no heap allocation. A problem of other dimensions is accepted too; the solver then resizes
// itself first, which allocates.
//
//   stride::qp::DenseQpSolver solver(problem.dimensions());
//   if (solver.solve(problem) != stride::qp::QpStatus::kSolved) { /* caller's fallback */ }
//   const Eigen::VectorXd& x = solver.result().x;
#pragma once

#include <memory>
#include <string>

#include "stride/qp/types.hpp"

namespace stride::qp {

/// Dense path: problems given as dense matrices (the task-space QP). The KKT system is factorized
/// by dense Cholesky + Schur complement, or, for matrices that are mostly zeros (the TSC), through
/// the sparse LDLᵀ on their nonzero pattern; see QpSettings::dense_factorization.
class DenseQpSolver {
 public:
  explicit DenseQpSolver(const QpDimensions& dims, const QpSettings& settings = {});
  ~DenseQpSolver();
  DenseQpSolver(DenseQpSolver&&) noexcept;
  DenseQpSolver& operator=(DenseQpSolver&&) noexcept;

  /// Solves the problem; the answer is in result(). Never throws for bad input: an invalid
  /// problem returns kInvalidInput with result().message naming the field and index.
  [[nodiscard]] QpStatus solve(const DenseQpProblem& problem);

  /// Starting point for the next solve when settings().warm_start (sizes must match the problem;
  /// empty multiplier vectors mean "no dual guess").
  void setWarmStart(const Eigen::VectorXd& x, const Eigen::VectorXd& y_eq = {},
                    const Eigen::VectorXd& z_ineq = {}, const Eigen::VectorXd& z_bound = {});

  [[nodiscard]] const QpResult& result() const;
  [[nodiscard]] const QpSettings& settings() const;
  [[nodiscard]] QpSettings& settings();
  [[nodiscard]] const QpDimensions& dimensions() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/// Structure-exploiting path: the KKT system is assembled on a fixed sparsity pattern, ordered once
/// by approximate minimum degree (AMD) and factorized by a sparse LDLᵀ each iteration, so the cost
/// follows the stage-wise structure of the MPC problem (banded blocks plus the δc columns).
class SparseQpSolver {
 public:
  SparseQpSolver();
  /// Analyzes the sparsity pattern of pattern.P, .A, .G (values are not used) and sizes the
  /// workspace.
  explicit SparseQpSolver(const SparseQpProblem& pattern, const QpSettings& settings = {});
  ~SparseQpSolver();
  SparseQpSolver(SparseQpSolver&&) noexcept;
  SparseQpSolver& operator=(SparseQpSolver&&) noexcept;

  /// Re-analyzes for a new pattern (allocates).
  void setup(const SparseQpProblem& pattern);

  /// Solves the problem. If its pattern differs from the analyzed one, setup() runs first.
  [[nodiscard]] QpStatus solve(const SparseQpProblem& problem);

  void setWarmStart(const Eigen::VectorXd& x, const Eigen::VectorXd& y_eq = {},
                    const Eigen::VectorXd& z_ineq = {}, const Eigen::VectorXd& z_bound = {});

  /// Solves each Newton system by a Riccati recursion over the stages of `structure` (dense stage
  /// blocks, the parameters carried as constant states) instead of the sparse LDLᵀ; the interior
  /// point itself is unchanged. Checked against the pattern analyzed (call after the constructor or
  /// setup()); returns "" or why the pattern does not have that structure, in which case the
  /// solver stays on the sparse LDLᵀ. A later re-analysis (new pattern) checks it again.
  std::string setStageStructure(const StageStructure& structure);
  /// Back to the sparse LDLᵀ.
  void clearStageStructure();
  /// True while the Riccati recursion solves the Newton systems.
  [[nodiscard]] bool usesRiccati() const;

  [[nodiscard]] const QpResult& result() const;
  [[nodiscard]] const QpSettings& settings() const;
  [[nodiscard]] QpSettings& settings();
  [[nodiscard]] const QpDimensions& dimensions() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/// Dense active-set path for small, strictly convex problems solved at a high rate (the 1 kHz
/// task-space QP). The equalities are eliminated by a null-space basis (column singletons of A,
/// such as joint torques that appear in one dynamics row only, are eliminated directly; the other
/// rows by a column-pivoted Householder QR), and the inequalities and bounds of the reduced problem
/// are solved by the dual active-set method of Goldfarb & Idnani (1983), which is exact once the
/// active set is right and needs no interior starting point.
///
/// The method needs the Hessian reduced to the null space of A to be positive definite. A problem
/// without that (an LP, a zero-curvature direction), one that it finds infeasible, or one whose
/// answer misses the tolerances is solved again by the interior point (DenseQpSolver), and that
/// answer is reported: result().algorithm says which method answered, and fallbacks() counts the
/// hand-overs. So the status has the same meaning, and the same certificates, as DenseQpSolver's.
///
/// With settings().warm_start, the constraints active at the previous solve are tried first.
/// Sized once like the other solvers: solve() on a problem of the same dimensions and nonzero
/// pattern does no heap allocation (a fallback to the interior point may allocate on its first
/// use).
class ActiveSetQpSolver {
 public:
  explicit ActiveSetQpSolver(const QpDimensions& dims, const QpSettings& settings = {});
  ~ActiveSetQpSolver();
  ActiveSetQpSolver(ActiveSetQpSolver&&) noexcept;
  ActiveSetQpSolver& operator=(ActiveSetQpSolver&&) noexcept;

  /// Solves the problem; the answer is in result(). Never throws for bad input.
  [[nodiscard]] QpStatus solve(const DenseQpProblem& problem);

  [[nodiscard]] const QpResult& result() const;
  [[nodiscard]] const QpSettings& settings() const;
  [[nodiscard]] QpSettings& settings();
  [[nodiscard]] const QpDimensions& dimensions() const;
  /// Solves handed to the interior point so far, and why the last one was.
  [[nodiscard]] long fallbacks() const;
  [[nodiscard]] const std::string& lastFallbackReason() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/// One-shot conveniences (allocate a solver each call): for tools and tests, not for control loops.
[[nodiscard]] QpResult solveQp(const DenseQpProblem& problem, const QpSettings& settings = {});
[[nodiscard]] QpResult solveQp(const SparseQpProblem& problem, const QpSettings& settings = {});

}  // namespace stride::qp
