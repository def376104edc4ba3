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

  [[nodiscard]] const QpResult& result() const;
  [[nodiscard]] const QpSettings& settings() const;
  [[nodiscard]] QpSettings& settings();
  [[nodiscard]] const QpDimensions& dimensions() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/// One-shot conveniences (allocate a solver each call): for tools and tests, not for control loops.
[[nodiscard]] QpResult solveQp(const DenseQpProblem& problem, const QpSettings& settings = {});
[[nodiscard]] QpResult solveQp(const SparseQpProblem& problem, const QpSettings& settings = {});

}  // namespace stride::qp
