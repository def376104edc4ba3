// Problem, settings, status and result types of stride's convex QP solvers.
//
// Every problem has the form
//
//   minimize    ½ xᵀ P x + qᵀ x
//   subject to  A x = b                      (n_eq rows)
//               l ≤ G x ≤ u                  (n_ineq rows, one- or two-sided, ±inf allowed)
//               x_lower ≤ x ≤ x_upper        (n entries, ±inf allowed; empty vectors mean
//               unbounded)
//
// with P symmetric positive semidefinite (both triangles stored). Multipliers follow the
// Lagrangian L = ½xᵀPx + qᵀx + yᵀ(Ax − b) + zᵀGx + z_boundᵀx, so at a solution
//
//   P x + q + Aᵀ y + Gᵀ z + z_bound = 0,
//   z_i ≥ 0 where the upper side u_i is active, z_i ≤ 0 where the lower side l_i is active, 0
//   otherwise.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace stride::qp {

/// Use for an absent side of a bound: l_i = -kInf, u_i = kInf.
inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// Sizes of a problem: n variables, n_eq equality rows, n_ineq rows of G.
struct QpDimensions {
  int n{};
  int n_eq{};
  int n_ineq{};
  bool operator==(const QpDimensions&) const = default;
};

/// The stage structure of an optimal-control QP, for SparseQpSolver::setStageStructure: controls
/// u_k (nu columns from u_start[k]) and states x_{k+1} (nx columns from x_start[k]), k = 0..N−1,
/// and np parameters shared by every stage (p_start; the MPC's footstep adjustments δc). Every
/// equality row must be a dynamics row of one stage (E_k x_{k+1} + F_k x_k + B_k u_k + C_k p, E_k
/// diagonal), a stage row (u_k, x_k, p) or a parameter row (p only); P and every row of G may
/// couple only x_k, u_k, p and x_{k+1} of one stage.
struct StageStructure {
  int nx{0};
  int nu{0};
  int np{0};
  std::vector<int> u_start;  // (N)
  std::vector<int> x_start;  // (N) first column of x_{k+1}
  int p_start{0};
};

/// A QP with dense matrices, for small problems such as the ~48-variable task-space QP.
struct DenseQpProblem {
  Eigen::MatrixXd P;        // (n x n) symmetric PSD, both triangles stored
  Eigen::VectorXd q;        // (n)
  Eigen::MatrixXd A;        // (n_eq x n)
  Eigen::VectorXd b;        // (n_eq)
  Eigen::MatrixXd G;        // (n_ineq x n)
  Eigen::VectorXd l;        // (n_ineq) lower side of G x, -kInf where absent
  Eigen::VectorXd u;        // (n_ineq) upper side of G x, +kInf where absent
  Eigen::VectorXd x_lower;  // (n) or empty (no lower bounds)
  Eigen::VectorXd x_upper;  // (n) or empty (no upper bounds)

  DenseQpProblem() = default;
  /// All-zero matrices and vectors of the given sizes, l = x_lower = -inf, u = x_upper = +inf.
  explicit DenseQpProblem(const QpDimensions& dims);
  [[nodiscard]] QpDimensions dimensions() const {
    return {static_cast<int>(q.size()), static_cast<int>(b.size()), static_cast<int>(l.size())};
  }
};

/// A QP with sparse (column-major) matrices, for the MPC's stage-wise problem.
struct SparseQpProblem {
  Eigen::SparseMatrix<double> P;  // (n x n) symmetric PSD, both triangles stored
  Eigen::VectorXd q;              // (n)
  Eigen::SparseMatrix<double> A;  // (n_eq x n)
  Eigen::VectorXd b;              // (n_eq)
  Eigen::SparseMatrix<double> G;  // (n_ineq x n)
  Eigen::VectorXd l;              // (n_ineq), -kInf where absent
  Eigen::VectorXd u;              // (n_ineq), +kInf where absent
  Eigen::VectorXd x_lower;        // (n) or empty
  Eigen::VectorXd x_upper;        // (n) or empty

  SparseQpProblem() = default;
  /// Empty (all-zero) matrices of the given sizes, l = x_lower = -inf, u = x_upper = +inf.
  explicit SparseQpProblem(const QpDimensions& dims);
  [[nodiscard]] QpDimensions dimensions() const {
    return {static_cast<int>(q.size()), static_cast<int>(b.size()), static_cast<int>(l.size())};
  }
};

/// Conversions between the two forms (exact zeros are dropped going to sparse).
[[nodiscard]] SparseQpProblem toSparse(const DenseQpProblem& problem);
[[nodiscard]] DenseQpProblem toDense(const SparseQpProblem& problem);

/// How DenseQpSolver factorizes its KKT system.
enum class DenseFactorization : std::uint8_t {
  kAuto,           // sparse LDLᵀ when P, A, G are less than half full (e.g. the task-space QP)
  kSchurCholesky,  // dense Cholesky of H = P + GᵀDG + D_b and of the Schur complement A H⁻¹ Aᵀ
  kSparseLdl,      // the nonzero pattern of the dense matrices through SparseQpSolver's LDLᵀ
};

/// Solver settings. The defaults give relative residuals ≤ 1e-6 (see QpResult for the definitions).
struct QpSettings {
  int max_iterations{60};
  double primal_tolerance{1e-6};  // relative (componentwise) primal residual of a solved problem
  double dual_tolerance{1e-6};    // relative (componentwise) dual residual of a solved problem
  // relative complementarity at which a problem is solved: both the relative gap and the row
  // complementarity (see QpResult) must be below it
  double gap_tolerance{1e-6};
  // A problem is declared primal (dual) infeasible when a certificate of infeasibility holds to
  // this relative tolerance; it is never declared solved unless the three tolerances above are met.
  double infeasibility_tolerance{1e-8};
  // Interior point: start from the previous solve's primal and dual point (same dimensions), or
  // from the point given by setWarmStart(); slacks and multipliers are re-centred, and a warm start
  // that stops making progress falls back to the cold start. Active set: try the previous active
  // set first.
  bool warm_start{false};
  // Check that P is positive semidefinite before solving (Cholesky, dense, or sparse LDLᵀ of
  // P + εI with ε = 1e-9·max(1, max|P|)); input size, NaN, symmetry and l ≤ u checks are always
  // done.
  bool check_convexity{true};
  // Primal and dual regularization of the KKT system (keeps it quasi-definite for redundant
  // equalities and a zero Hessian), in the units of the equilibrated problem (rows of unit norm,
  // median curvature 1). Each Newton direction is refined against the unregularized system; the
  // residuals are always those of the unregularized problem.
  double primal_regularization{1e-9};
  double dual_regularization{1e-9};
  // Interior point and active set: solve the equilibrated problem (every row of A and G to unit
  // ∞-norm, the median curvature of P to 1), so that no scaling of the rows or of the cost changes
  // the iterates; false solves the problem as given. The tolerances are judged on the original
  // problem either way.
  bool equilibrate{true};
  // Interior point: additional passes of Ruiz's equilibration of the KKT matrix, which also scales
  // the variables (after the rows, before the cost). Measured to cost iterations on the MPC, so 0.
  int ruiz_passes{0};
  // DenseQpSolver only. With the sparse LDLᵀ, the nonzero pattern of P, A, G is taken at the first
  // solve; a later nonzero outside it re-analyzes (allocates) once, then the pattern holds.
  DenseFactorization dense_factorization{DenseFactorization::kAuto};
};

/// What a solve ended with. Only kSolved means the tolerances were met.
enum class QpStatus : std::uint8_t {
  kSolved,            // all residuals within tolerance
  kMaxIterations,     // iteration limit reached, x is the last iterate (not a solution)
  kPrimalInfeasible,  // no x satisfies the constraints (certificate in the multipliers)
  kDualInfeasible,    // the objective is unbounded below on the feasible set
  kNumericalError,    // factorization failed or iterates became non-finite
  kInvalidInput,      // the problem failed validation, see QpResult::message
};

[[nodiscard]] std::string_view toString(QpStatus status);

/// Which method produced a result.
enum class QpAlgorithm : std::uint8_t {
  kInteriorPoint,  // DenseQpSolver, SparseQpSolver (and ActiveSetQpSolver's fallback)
  kActiveSet,      // ActiveSetQpSolver's Goldfarb–Idnani dual active-set method
};

[[nodiscard]] std::string_view toString(QpAlgorithm algorithm);

/// The answer of a solve, with the KKT residuals that justify its status.
///
///   primal_residual     = max(‖Ax − b‖∞, ‖dist(Gx, [l, u])‖∞, ‖dist(x, [x_lower, x_upper])‖∞)
///   dual_residual       = ‖Px + q + Aᵀy + Gᵀz + z_bound‖∞
///   complementarity_gap = Σ over active bound sides of |multiplier · slack|
/// (absolute, in the caller's units). The relative measures, on which kSolved is judged, divide
/// each row's residual by the magnitudes of its own terms (componentwise), so that no positive
/// scaling of the rows, the variables or the cost changes them:
///   relative_primal_residual = max over rows i of |r_i| / (|a_i||x| + |b_i| + κ‖a_i‖∞‖x‖∞)
///     (a_i a row of A, G or the identity, b_i its right-hand side or the bound it violates);
///   relative_dual_residual = max over variables j of |(Px + q + Aᵀy + Gᵀz + z_bound)_j| /
///     ((|P||x| + |q| + |A|ᵀ|y| + |G|ᵀ|z| + |z_bound|)_j + κ·(the largest of those terms));
///   relative_row_complementarity = max over rows i of G and the bounds of
///     min(distance_i / (|g_i||x| + |side_i| + κ‖g_i‖∞‖x‖∞), |z_i| · max_j |g_ij| / dual scale_j):
///     each row is on the side its multiplier belongs to, relative to the row's own terms, or its
///     multiplier is negligible in the stationarity of every variable it touches;
///   relative_gap = gap / (½|x|ᵀ|P||x| + |q|ᵀ|x| + Σ |z_i|(|g_i||x| + |side_i|)).
/// κ = 1e-4 is the absolute part: it keeps a measure finite where every term of a row vanishes.
/// kSolved requires relative_primal ≤ primal_tolerance, relative_dual ≤ dual_tolerance, and
/// relative_gap and relative_row_complementarity ≤ gap_tolerance.
struct QpResult {
  QpStatus status{QpStatus::kInvalidInput};
  Eigen::VectorXd x;        // (n) the solution, or the last iterate when not solved
  Eigen::VectorXd y_eq;     // (n_eq) multipliers of A x = b
  Eigen::VectorXd z_ineq;   // (n_ineq) multipliers of l ≤ G x ≤ u (sign convention above)
  Eigen::VectorXd z_bound;  // (n) multipliers of x_lower ≤ x ≤ x_upper
  double objective{};       // ½xᵀPx + qᵀx at x
  double primal_residual{};
  double dual_residual{};
  double complementarity_gap{};
  double relative_primal_residual{};
  double relative_dual_residual{};
  double relative_gap{};
  double relative_row_complementarity{};
  int iterations{};  // interior point: iterations; active set: constraint additions and drops
  QpAlgorithm algorithm{QpAlgorithm::kInteriorPoint};
  int active_constraints{};  // active set: the size of the final active set (0 otherwise)
  double solve_time_s{};     // wall time of solve(), validation included
  std::string message;       // why the problem is invalid or unsolved; empty when solved
};

/// Outcome of validate(): ok, or a message naming the field, index and value at fault.
struct ValidationReport {
  bool ok{true};
  std::string message;
  explicit operator bool() const { return ok; }
};

/// Checks sizes, finiteness (NaN/inf in P, q, A, b, G; NaN in bounds), l ≤ u, x_lower ≤ x_upper,
/// symmetry of P and, when check_convexity, that P is positive semidefinite.
[[nodiscard]] ValidationReport validate(const DenseQpProblem& problem, bool check_convexity = true);
[[nodiscard]] ValidationReport validate(const SparseQpProblem& problem,
                                        bool check_convexity = true);

/// The residuals and objective of a candidate primal-dual point (fills every field of result except
/// status, iterations, solve_time_s and message). Used by the solvers and by tests as the KKT
/// check.
void evaluateKkt(const DenseQpProblem& problem, QpResult& result);
void evaluateKkt(const SparseQpProblem& problem, QpResult& result);

}  // namespace stride::qp
