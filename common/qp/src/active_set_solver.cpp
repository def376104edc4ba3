// Dense active-set path: null-space elimination of the equalities, then the dual active-set method
// of Goldfarb & Idnani (1983) on the reduced, strictly convex problem.
//
// 1. Equalities. A column of A with a single nonzero (the joint torques of the task-space QP appear
//    only in their own row of the dynamics) becomes the basic variable of its row S; the other rows
//    R are reduced by a column-pivoted Householder QR of A_RCᵀ over the remaining columns C,
//    A_RCᵀΠ = Q[T; 0]. Every x with Ax = b is then x = x_p + Z w with
//       x_C = x_C^p + Q₂ w,   x_S = D⁻¹(b_S − A_SC x_C),
//    where Q₂ holds the null-space columns of Q and D the singleton pivots.
// 2. Reduced problem: minimize ½wᵀH w + gᵀw with H = ZᵀPZ, g = Zᵀ(P x_p + q), subject to the rows
// of
//    G and the bounds on x, as rows c_k w + c0_k ∈ [lo_k, up_k].
// 3. Goldfarb–Idnani. Each one-sided constraint is written nᵀw ≥ β. Start at the unconstrained
//    minimum (dual feasible), add the most violated constraint by a primal-dual step, drop active
//    constraints whose multiplier would turn negative, until none is violated. The factors are
//    J = L⁻ᵀQ_A and R_A with H = LLᵀ and L⁻¹N_A = Q_A[R_A; 0]: then J₂J₂ᵀ is the reduced inverse
//    Hessian on the active set and R_A⁻¹J₁ᵀ its multiplier map, both kept up to date by Givens
//    rotations as constraints enter and leave.
#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "kkt.hpp"
#include "stride/qp/solver.hpp"
#include "validation.hpp"

namespace stride::qp {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// A singleton pivot smaller than this fraction of its row's largest entry is not used (the basis
// would be badly scaled); such rows go to the QR instead.
constexpr double kSingletonPivotRatio = 1e-3;
// Relative rank threshold of the QR of A_RCᵀ.
constexpr double kRankThreshold = 1e-10;
// A constraint normal whose component outside the span of the active normals (in the H⁻¹ metric)
// is below this fraction of its length is taken as linearly dependent on them.
constexpr double kDependenceRatio = 1e-10;

// The nonzero pattern of a dense matrix by rows, with the values gathered each solve; a nonzero
// outside the pattern is found by the gather, and the pattern then grows (allocates once).
class RowPattern {
 public:
  // true when every nonzero of m lies in the pattern (values are then gathered)
  bool gather(const MatrixXd& m) {
    if (mask_.size() != static_cast<std::size_t>(m.size())) return false;
    const double* v = m.data();
    for (Eigen::Index i = 0; i < m.size(); ++i) {
      if (v[i] != 0.0 && !mask_[static_cast<std::size_t>(i)]) return false;
    }
    for (std::size_t k = 0; k < col_.size(); ++k) value_[k] = m(row_of_[k], col_[k]);
    return true;
  }
  void grow(const MatrixXd& m) {
    if (mask_.size() != static_cast<std::size_t>(m.size())) mask_.assign(m.size(), 0);
    const double* v = m.data();
    for (Eigen::Index i = 0; i < m.size(); ++i) {
      if (v[i] != 0.0) mask_[static_cast<std::size_t>(i)] = 1;
    }
    row_start_.assign(static_cast<std::size_t>(m.rows()) + 1, 0);
    col_.clear();
    row_of_.clear();
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
      for (Eigen::Index c = 0; c < m.cols(); ++c) {
        if (mask_[static_cast<std::size_t>(c * m.rows() + r)]) {
          col_.push_back(static_cast<int>(c));
          row_of_.push_back(static_cast<int>(r));
        }
      }
      row_start_[static_cast<std::size_t>(r) + 1] = static_cast<int>(col_.size());
    }
    value_.assign(col_.size(), 0.0);
    (void)gather(m);
  }
  // out.row(r) = Σ_c m(r, c) in.row(c) over the first `width` columns of the row-major in and
  // out (out has m.rows() rows)
  void multiplyRows(const RowMatrixXd& in, RowMatrixXd& out, Eigen::Index width) const {
    const Eigen::Index rows = static_cast<Eigen::Index>(row_start_.size()) - 1;
    for (Eigen::Index r = 0; r < rows; ++r) {
      double* o = out.data() + r * out.cols();
      std::fill(o, o + width, 0.0);
      for (int k = row_start_[static_cast<std::size_t>(r)];
           k < row_start_[static_cast<std::size_t>(r) + 1]; ++k) {
        const double v = value_[static_cast<std::size_t>(k)];
        const double* x = in.data() + col_[static_cast<std::size_t>(k)] * in.cols();
        for (Eigen::Index i = 0; i < width; ++i) o[i] += v * x[i];
      }
    }
  }
  // out = m x
  void multiplyVector(const VectorXd& x, VectorXd& out) const {
    const Eigen::Index rows = static_cast<Eigen::Index>(row_start_.size()) - 1;
    for (Eigen::Index r = 0; r < rows; ++r) {
      double sum = 0.0;
      for (int k = row_start_[static_cast<std::size_t>(r)];
           k < row_start_[static_cast<std::size_t>(r) + 1]; ++k) {
        sum += value_[static_cast<std::size_t>(k)] * x[col_[static_cast<std::size_t>(k)]];
      }
      out[r] = sum;
    }
  }

 private:
  std::vector<char> mask_;  // column-major, like the dense matrix
  std::vector<int> row_start_, col_, row_of_;
  std::vector<double> value_;
};

// Givens rotation (c, s) with c a + s b = hypot(a, b) and −s a + c b = 0.
struct Givens {
  double c{1.0}, s{0.0};
  static Givens zeroing(double a, double b) {
    const double h = std::sqrt(a * a + b * b);  // entries are O(1)..O(1e4): no overflow
    if (h == 0.0) return {};
    return {a / h, b / h};
  }
  // (x, y) ← (c x + s y, −s x + c y), elementwise
  template <class X, class Y>
  void apply(X&& x, Y&& y) const {
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      const double xi = x[i], yi = y[i];
      x[i] = c * xi + s * yi;
      y[i] = -s * xi + c * yi;
    }
  }
};

}  // namespace

struct ActiveSetQpSolver::Impl {
  QpSettings settings;
  QpDimensions dims;
  QpResult result;
  long fallbacks{0};
  std::string fallback_reason;
  DenseQpSolver fallback{QpDimensions{}};

  // --- structure of A (rows S solved by their singleton column, rows R and columns C by QR) ---
  bool analyzed{false};
  std::vector<int> basic_col;  // per row of A: its singleton column, or −1 for a row of R
  std::vector<int> s_rows, s_cols, r_rows, c_cols;
  std::vector<char> is_basic;  // per variable: a singleton column of S
  Eigen::ColPivHouseholderQR<MatrixXd> qr;
  MatrixXd a_rc_t;        // nc × nr, A_RCᵀ
  MatrixXd a_sc;          // ns × nc
  MatrixXd s_block;       // ns × nz, A_SC Q₂
  VectorXd s_pivot;       // ns
  VectorXd qr_workspace;  // for applying the reflectors of Q
  MatrixXd q2;            // nc × nz, null-space columns of Q
  RowPattern p_pattern, g_pattern;
  int rank{0}, nz{0};
  Eigen::Index reflectors{0};

  // dst ← Q dst and dst ← Qᵀ dst, reflector by reflector (Eigen's blocked path would allocate)
  template <class Dst>
  void applyQ(Dst&& dst) {
    const Eigen::Index nc = qr.matrixQR().rows();
    for (Eigen::Index k = reflectors - 1; k >= 0; --k) {
      dst.bottomRows(nc - k).applyHouseholderOnTheLeft(qr.matrixQR().col(k).tail(nc - k - 1),
                                                       qr.hCoeffs().coeff(k), qr_workspace.data());
    }
  }
  template <class Dst>
  void applyQt(Dst&& dst) {
    const Eigen::Index nc = qr.matrixQR().rows();
    for (Eigen::Index k = 0; k < reflectors; ++k) {
      dst.bottomRows(nc - k).applyHouseholderOnTheLeft(qr.matrixQR().col(k).tail(nc - k - 1),
                                                       qr.hCoeffs().coeff(k), qr_workspace.data());
    }
  }

  // --- reduced problem ---
  RowMatrixXd z;    // n × nz
  VectorXd x_p;     // n
  RowMatrixXd pz;   // n × nz, P Z
  RowMatrixXd gz;   // n_ineq × nz, G Z
  MatrixXd h;       // nz × nz, then its Cholesky factor
  VectorXd g;       // nz
  RowMatrixXd c_r;  // rows × nz, the constrained rows of G Z, then of Z
  VectorXd c0, lo, up, row_norm, row_value;
  std::vector<int> row_source;          // < n_ineq: a row of G; else n_ineq + variable index
  std::vector<signed char> row_active;  // 0, +1 (lower side active), −1 (upper side active)
  int rows{0};

  // --- Goldfarb–Idnani state ---
  MatrixXd J;  // nz × nz
  MatrixXd R;  // nz × nz, upper triangular in its first q columns
  VectorXd w, d, step, r_mult, u_mult, beta_active, tmp_nz;
  std::vector<int> active_row;
  std::vector<signed char> active_side;
  int q{0};
  std::vector<int> previous_row;
  std::vector<signed char> previous_side;
  int previous_count{0};

  // --- answer in the original variables and its residuals ---
  VectorXd rho, t_c, px, ax, gx, aty, gtz, stationarity, y_work;
  // the problem is solved equilibrated (scaling.hpp); the measures are those of the original
  detail::Equilibration<DenseQpProblem> equilibration;
  DenseQpProblem scaled;
  detail::KktEvaluator<DenseQpProblem> kkt;

  void resize(const QpDimensions& d_in) {
    dims = d_in;
    const int n = dims.n, me = dims.n_eq, mi = dims.n_ineq;
    analyzed = false;
    basic_col.assign(static_cast<std::size_t>(me), -1);
    s_rows.reserve(static_cast<std::size_t>(me));
    s_cols.reserve(static_cast<std::size_t>(me));
    r_rows.reserve(static_cast<std::size_t>(me));
    c_cols.reserve(static_cast<std::size_t>(n));
    is_basic.assign(static_cast<std::size_t>(n), 0);
    s_pivot.setZero(me);
    z.setZero(n, n);
    x_p.setZero(n);
    pz.setZero(n, n);
    gz.setZero(mi, n);
    h.setZero(n, n);
    g.setZero(n);
    c_r.setZero(mi + n, n);
    c0.setZero(mi + n);
    lo.setZero(mi + n);
    up.setZero(mi + n);
    row_norm.setZero(mi + n);
    row_value.setZero(mi + n);
    row_source.assign(static_cast<std::size_t>(mi + n), 0);
    row_active.assign(static_cast<std::size_t>(mi + n), 0);
    J.setZero(n, n);
    R.setZero(n, n);
    w.setZero(n);
    d.setZero(n);
    step.setZero(n);
    r_mult.setZero(n);
    u_mult.setZero(n);
    beta_active.setZero(n);
    tmp_nz.setZero(n);
    active_row.assign(static_cast<std::size_t>(n), 0);
    active_side.assign(static_cast<std::size_t>(n), 0);
    previous_row.assign(static_cast<std::size_t>(n), 0);
    previous_side.assign(static_cast<std::size_t>(n), 0);
    previous_count = 0;
    rho.setZero(n);
    t_c.setZero(n);
    px.setZero(n);
    ax.setZero(me);
    gx.setZero(mi);
    aty.setZero(n);
    gtz.setZero(n);
    stationarity.setZero(n);
    y_work.setZero(me);
    equilibration.resize(dims);
    scaled = DenseQpProblem(dims);
    kkt.resize(dims);
    result.x.setZero(n);
    result.y_eq.setZero(me);
    result.z_ineq.setZero(mi);
    result.z_bound.setZero(n);
    result.message.reserve(256);
    fallback_reason.reserve(256);
  }

  // ---------------------------------------------------------------- structure of A

  // the largest |A(i, ·)| and whether column j is zero outside row i
  static double rowMax(const MatrixXd& A, int i) { return A.row(i).cwiseAbs().maxCoeff(); }
  static bool onlyInRow(const MatrixXd& A, int i, int j) {
    for (Eigen::Index k = 0; k < A.rows(); ++k) {
      if (k != i && A(k, j) != 0.0) return false;
    }
    return A(i, j) != 0.0;
  }

  bool structureHolds(const MatrixXd& A) const {
    for (std::size_t k = 0; k < s_rows.size(); ++k) {
      const int i = s_rows[k], j = s_cols[k];
      if (!onlyInRow(A, i, j) || std::abs(A(i, j)) < kSingletonPivotRatio * rowMax(A, i))
        return false;
    }
    // a column of C that gained a nonzero in a row of S is fine (it is in A_SC); nothing else to
    // check: the QR below sees whatever the rows of R now hold
    return true;
  }

  void analyze(const MatrixXd& A) {
    const int me = dims.n_eq, n = dims.n;
    s_rows.clear();
    s_cols.clear();
    r_rows.clear();
    c_cols.clear();
    std::fill(basic_col.begin(), basic_col.end(), -1);
    for (int j = 0; j < n; ++j) {
      int row = -1, count = 0;
      for (int i = 0; i < me && count < 2; ++i) {
        if (A(i, j) != 0.0) {
          row = i;
          ++count;
        }
      }
      if (count != 1 || basic_col[static_cast<std::size_t>(row)] >= 0) continue;
      if (std::abs(A(row, j)) < kSingletonPivotRatio * rowMax(A, row)) continue;
      basic_col[static_cast<std::size_t>(row)] = j;
    }
    std::fill(is_basic.begin(), is_basic.end(), 0);
    for (int i = 0; i < me; ++i) {
      const int j = basic_col[static_cast<std::size_t>(i)];
      if (j >= 0) {
        is_basic[static_cast<std::size_t>(j)] = 1;
        s_rows.push_back(i);
        s_cols.push_back(j);
      } else {
        r_rows.push_back(i);
      }
    }
    for (int j = 0; j < n; ++j) {
      if (!is_basic[static_cast<std::size_t>(j)]) c_cols.push_back(j);
    }
    const auto ns = static_cast<Eigen::Index>(s_rows.size());
    const auto nr = static_cast<Eigen::Index>(r_rows.size());
    const auto nc = static_cast<Eigen::Index>(c_cols.size());
    a_rc_t.setZero(nc, nr);
    a_sc.setZero(ns, nc);
    s_block.setZero(ns, nc);
    qr = Eigen::ColPivHouseholderQR<MatrixXd>(nc, nr);
    qr.setThreshold(kRankThreshold);
    qr_workspace.setZero(std::max<Eigen::Index>(nc, 1));
    reflectors = std::min(nc, nr);
    q2.setZero(nc, nc);
    analyzed = true;
  }

  // x = x_p + Z w for every x with Ax = b; false (with the reason) when Ax = b has no solution
  bool eliminateEqualities(const DenseQpProblem& p) {
    const int n = dims.n;
    const auto ns = static_cast<Eigen::Index>(s_rows.size());
    const auto nr = static_cast<Eigen::Index>(r_rows.size());
    const auto nc = static_cast<Eigen::Index>(c_cols.size());
    for (Eigen::Index k = 0; k < ns; ++k) s_pivot[k] = p.A(s_rows[k], s_cols[k]);
    for (Eigen::Index c = 0; c < nc; ++c) {
      for (Eigen::Index k = 0; k < nr; ++k) a_rc_t(c, k) = p.A(r_rows[k], c_cols[c]);
      for (Eigen::Index k = 0; k < ns; ++k) a_sc(k, c) = p.A(s_rows[k], c_cols[c]);
    }
    // null space and particular solution of A_RC x_C = b_R
    auto xc_p = t_c.head(nc);
    if (nr > 0) {
      qr.compute(a_rc_t);
      rank = static_cast<int>(qr.rank());
      // x_C^p = Q [T₁₁⁻ᵀ (Πᵀ b_R)₁; 0]
      auto rhs = y_work.head(nr);
      for (Eigen::Index k = 0; k < nr; ++k) rhs[k] = p.b[r_rows[qr.colsPermutation().indices()[k]]];
      xc_p.setZero();
      xc_p.head(rank) = rhs.head(rank);
      qr.matrixQR()
          .topLeftCorner(rank, rank)
          .template triangularView<Eigen::Upper>()
          .transpose()
          .solveInPlace(xc_p.head(rank));
      applyQ(xc_p);
      // the rows beyond the rank must be met too (redundant rows are fine, inconsistent ones not)
      double worst = 0.0;
      for (Eigen::Index k = 0; k < nr; ++k) {
        const double resid = a_rc_t.col(k).dot(xc_p) - p.b[r_rows[k]];
        worst = std::max(worst, std::abs(resid) / (1.0 + std::abs(p.b[r_rows[k]]) +
                                                   a_rc_t.col(k).cwiseAbs().maxCoeff() *
                                                       xc_p.cwiseAbs().maxCoeff()));
      }
      if (worst > 1e-3 * settings.primal_tolerance) {
        fallback_reason = "the equalities have no solution (rank " + std::to_string(rank) + " of " +
                          std::to_string(nr) + " rows, relative residual " + std::to_string(worst) +
                          ")";
        return false;
      }
      nz = static_cast<int>(nc) - rank;
      auto basis = q2.leftCols(nz);
      basis.setZero();
      basis.bottomRows(nz).setIdentity();
      applyQ(basis);
    } else {
      rank = 0;
      nz = static_cast<int>(nc);
      xc_p.setZero();
      q2.leftCols(nz).setIdentity();
    }
    (void)n;
    // the rows of Z and x_p, variable by variable
    for (Eigen::Index c = 0; c < nc; ++c) {
      z.row(c_cols[c]).head(nz) = q2.row(c).head(nz);
      x_p[c_cols[c]] = xc_p[c];
    }
    if (ns > 0 && nz > 0) s_block.topLeftCorner(ns, nz).noalias() = a_sc * q2.leftCols(nz);
    for (Eigen::Index k = 0; k < ns; ++k) {
      const int j = s_cols[k];
      const double inv = 1.0 / s_pivot[k];
      x_p[j] = inv * (p.b[s_rows[k]] - a_sc.row(k).dot(xc_p));
      z.row(j).head(nz) = -inv * s_block.row(k).head(nz);
    }
    return true;
  }

  // H = ZᵀPZ, g = Zᵀ(P x_p + q), and the constrained rows; false when H is not positive definite
  bool reduce(const DenseQpProblem& p) {
    const int n = dims.n, mi = dims.n_ineq;
    auto Z = z.leftCols(nz);
    p_pattern.multiplyRows(z, pz, nz);
    auto H = h.topLeftCorner(nz, nz);
    H.template triangularView<Eigen::Lower>() = Z.transpose() * pz.leftCols(nz);
    p_pattern.multiplyVector(x_p, px);
    rho = px + p.q;
    g.head(nz).noalias() = Z.transpose() * rho;
    if (nz > 0 && Eigen::internal::llt_inplace<double, Eigen::Lower>::blocked(H) >= 0) {
      fallback_reason =
          "the Hessian reduced to the null space of A is not positive definite (an LP, or a "
          "direction of zero curvature)";
      return false;
    }
    // constrained rows: rows of G with a finite side, then bounded variables
    rows = 0;
    g_pattern.multiplyVector(x_p, gx);
    auto add_row = [&](int source, double value, double lower, double upper) {
      row_source[static_cast<std::size_t>(rows)] = source;
      c0[rows] = value;
      lo[rows] = lower;
      up[rows] = upper;
      row_active[static_cast<std::size_t>(rows)] = 0;
      ++rows;
    };
    for (int i = 0; i < mi; ++i) {
      if (p.l[i] > -kInf || p.u[i] < kInf) add_row(i, gx[i], p.l[i], p.u[i]);
    }
    const int g_rows = rows;
    const bool has_lower = p.x_lower.size() == n, has_upper = p.x_upper.size() == n;
    for (int j = 0; j < n; ++j) {
      const double lower = has_lower ? p.x_lower[j] : -kInf;
      const double upper = has_upper ? p.x_upper[j] : kInf;
      if (lower > -kInf || upper < kInf) add_row(mi + j, x_p[j], lower, upper);
    }
    // G Z by the rows of G's pattern (all rows, then keep the constrained ones)
    if (g_rows > 0) {
      g_pattern.multiplyRows(z, gz, nz);
      for (int k = 0; k < g_rows; ++k) c_r.row(k).head(nz) = gz.row(row_source[k]).head(nz);
    }
    for (int k = g_rows; k < rows; ++k) c_r.row(k).head(nz) = Z.row(row_source[k] - mi);
    for (int k = 0; k < rows; ++k) row_norm[k] = std::max(c_r.row(k).head(nz).norm(), 1e-300);
    return true;
  }

  // ---------------------------------------------------------------- Goldfarb–Idnani

  // the one-sided constraint (row k, side): nᵀw ≥ β with n = side·c_k, β = side·(bound − c0_k)
  double beta(int k, int side) const { return side > 0 ? lo[k] - c0[k] : -(up[k] - c0[k]); }

  // d = Jᵀ n for the one-sided constraint (row k, side)
  void normalTimesJ(int k, int side) {
    auto dn = d.head(nz);
    dn.noalias() = J.topLeftCorner(nz, nz).transpose() * c_r.row(k).head(nz).transpose();
    if (side < 0) dn = -dn;
  }

  // adds the constraint whose d = Jᵀn is in d: rotates d[q+1..] into d[q] within J₂
  void addToFactors(int k, int side, double multiplier) {
    for (int i = nz - 1; i > q; --i) {
      const Givens rot = Givens::zeroing(d[i - 1], d[i]);
      d[i - 1] = rot.c * d[i - 1] + rot.s * d[i];
      d[i] = 0.0;
      rot.apply(J.col(i - 1).head(nz), J.col(i).head(nz));
    }
    R.col(q).head(q + 1) = d.head(q + 1);
    active_row[static_cast<std::size_t>(q)] = k;
    active_side[static_cast<std::size_t>(q)] = static_cast<signed char>(side);
    u_mult[q] = multiplier;
    row_active[static_cast<std::size_t>(k)] = static_cast<signed char>(side);
    ++q;
  }

  // removes the active constraint at position l, restoring R to triangular form
  void dropFromFactors(int l) {
    row_active[static_cast<std::size_t>(active_row[static_cast<std::size_t>(l)])] = 0;
    for (int k = l; k < q - 1; ++k) {
      R.col(k).head(k + 2) = R.col(k + 1).head(k + 2);
      active_row[static_cast<std::size_t>(k)] = active_row[static_cast<std::size_t>(k) + 1];
      active_side[static_cast<std::size_t>(k)] = active_side[static_cast<std::size_t>(k) + 1];
      u_mult[k] = u_mult[k + 1];
    }
    --q;
    for (int k = l; k < q; ++k) {
      const Givens rot = Givens::zeroing(R(k, k), R(k + 1, k));
      R(k, k) = rot.c * R(k, k) + rot.s * R(k + 1, k);
      R(k + 1, k) = 0.0;
      if (k + 1 < q) {
        rot.apply(R.row(k).segment(k + 1, q - k - 1), R.row(k + 1).segment(k + 1, q - k - 1));
      }
      rot.apply(J.col(k).head(nz), J.col(k + 1).head(nz));
    }
    R.col(q).head(q + 1).setZero();
  }

  // value c_k w + c0_k of every constrained row
  void evaluateRows() {
    row_value.head(rows).noalias() = c_r.topLeftCorner(rows, nz) * w.head(nz);
    row_value.head(rows) += c0.head(rows);
  }

  // the most violated one-sided constraint among the inactive rows (preferring the constraints of
  // the previous active set when warm), or false when none is violated beyond the tolerance
  bool mostViolated(int& best_row, int& best_side, bool prefer_previous) {
    const double tol = 1e-3 * settings.primal_tolerance;
    double best = 0.0;
    best_row = -1;
    const auto consider = [&](int k) {
      if (row_active[static_cast<std::size_t>(k)] != 0) return;
      const double v = row_value[k];
      if (lo[k] > -kInf) {
        const double viol = lo[k] - v;
        if (viol > tol * (1.0 + std::abs(lo[k])) && viol / row_norm[k] > best) {
          best = viol / row_norm[k];
          best_row = k;
          best_side = 1;
        }
      }
      if (up[k] < kInf) {
        const double viol = v - up[k];
        if (viol > tol * (1.0 + std::abs(up[k])) && viol / row_norm[k] > best) {
          best = viol / row_norm[k];
          best_row = k;
          best_side = -1;
        }
      }
    };
    if (prefer_previous) {
      for (int i = 0; i < previous_count; ++i) {
        const int k = previous_row[static_cast<std::size_t>(i)];
        if (k < rows) consider(k);
      }
      if (best_row >= 0) return true;
    }
    for (int k = 0; k < rows; ++k) consider(k);
    return best_row >= 0;
  }

  // the dual active-set iterations; false (with the reason) when the problem is infeasible or the
  // change limit is reached
  bool goldfarbIdnani(int& changes) {
    auto L = h.topLeftCorner(nz, nz);
    // J = L⁻ᵀ, w = −H⁻¹g
    auto Jn = J.topLeftCorner(nz, nz);
    Jn.setIdentity();
    L.template triangularView<Eigen::Lower>().transpose().solveInPlace(Jn);
    w.head(nz) = -g.head(nz);
    L.template triangularView<Eigen::Lower>().solveInPlace(w.head(nz));
    L.template triangularView<Eigen::Lower>().transpose().solveInPlace(w.head(nz));
    R.topLeftCorner(nz, nz).setZero();
    q = 0;
    const int change_limit = std::max(settings.max_iterations, 4 * (nz + rows) + 10);
    const bool warm = settings.warm_start && previous_count > 0;
    changes = 0;
    int k = -1, side = 0;
    while (true) {
      evaluateRows();
      if (!mostViolated(k, side, warm)) return true;
      double u_plus = 0.0;
      while (true) {
        if (++changes > change_limit) {
          fallback_reason =
              "active-set change limit (" + std::to_string(change_limit) + ") reached";
          return false;
        }
        normalTimesJ(k, side);
        const int free_dims = nz - q;
        auto d2 = d.segment(q, free_dims);
        auto z_step = step.head(nz);
        z_step.noalias() = J.block(0, q, nz, free_dims) * d2;
        auto r = r_mult.head(q);
        r = d.head(q);
        R.topLeftCorner(q, q).template triangularView<Eigen::Upper>().solveInPlace(r);
        // partial step: the first active multiplier to reach zero
        double t2 = kInf;
        int leaving = -1;
        const double r_tol = 1e-14 * std::max(1.0, q > 0 ? r.cwiseAbs().maxCoeff() : 0.0);
        for (int j = 0; j < q; ++j) {
          if (r[j] > r_tol && u_mult[j] / r[j] < t2) {
            t2 = u_mult[j] / r[j];
            leaving = j;
          }
        }
        // full step: the constraint becomes active (t₁ = −slack / zᵀn, zᵀn = ‖d₂‖²)
        const double d2_sq = d2.squaredNorm();
        const bool dependent =
            d2_sq <= kDependenceRatio * kDependenceRatio * d.head(nz).squaredNorm();
        const double slack = side * c_r.row(k).head(nz).dot(w.head(nz)) - beta(k, side);
        const double t1 = dependent ? kInf : std::max(0.0, -slack / d2_sq);
        const double t = std::min(t1, t2);
        if (t == kInf) {
          fallback_reason = "constraint " + std::to_string(row_source[k]) +
                            " cannot be met together with the active ones (infeasible)";
          return false;
        }
        u_mult.head(q) -= t * r;
        u_plus += t;
        if (!dependent) w.head(nz) += t * z_step;
        if (t == t1) {
          addToFactors(k, side, u_plus);
          break;
        }
        dropFromFactors(leaving);
      }
    }
  }

  // w and the multipliers from the equality-constrained problem on the final active set (removes
  // the drift of the updates): Rᵀy₁ = β_A, w = J₁y₁ − J₂J₂ᵀg, u = R⁻¹(y₁ + J₁ᵀg)
  void polish() {
    if (nz == 0) return;
    auto y1 = beta_active.head(q);
    for (int i = 0; i < q; ++i)
      y1[i] =
          beta(active_row[static_cast<std::size_t>(i)], active_side[static_cast<std::size_t>(i)]);
    R.topLeftCorner(q, q).template triangularView<Eigen::Upper>().transpose().solveInPlace(y1);
    auto jtg = tmp_nz.head(nz);
    jtg.noalias() = J.topLeftCorner(nz, nz).transpose() * g.head(nz);
    w.head(nz).noalias() = J.topLeftCorner(nz, q) * y1;
    w.head(nz).noalias() -= J.block(0, q, nz, nz - q) * jtg.tail(nz - q);
    auto u = u_mult.head(q);
    u = y1 + jtg.head(q);
    R.topLeftCorner(q, q).template triangularView<Eigen::Upper>().solveInPlace(u);
    for (int i = 0; i < q; ++i) u[i] = std::max(u[i], 0.0);
  }

  // x, the multipliers of the original problem, and the residuals
  void recover(const DenseQpProblem& p) {
    const int n = dims.n, mi = dims.n_ineq;
    QpResult& r = result;
    r.x = x_p;
    if (nz > 0) r.x.noalias() += z.leftCols(nz) * w.head(nz);
    r.z_ineq.setZero();
    r.z_bound.setZero();
    for (int i = 0; i < q; ++i) {
      const int k = active_row[static_cast<std::size_t>(i)];
      const int src = row_source[static_cast<std::size_t>(k)];
      // lower side active: z ≤ 0; upper side: z ≥ 0 (types.hpp)
      const double zk = active_side[static_cast<std::size_t>(i)] > 0 ? -u_mult[i] : u_mult[i];
      if (src < mi) {
        r.z_ineq[src] = zk;
      } else {
        r.z_bound[src - mi] = zk;
      }
    }
    // Aᵀy = −(Px + q + Gᵀz + z_bound): the S rows from their pivots, the R rows by the QR
    p_pattern.multiplyVector(r.x, px);
    gtz.noalias() = p.G.transpose() * r.z_ineq;
    rho = px + p.q + gtz + r.z_bound;
    r.y_eq.setZero();
    const auto ns = static_cast<Eigen::Index>(s_rows.size());
    const auto nr = static_cast<Eigen::Index>(r_rows.size());
    const auto nc = static_cast<Eigen::Index>(c_cols.size());
    for (Eigen::Index k = 0; k < ns; ++k) r.y_eq[s_rows[k]] = -rho[s_cols[k]] / s_pivot[k];
    if (nr > 0) {
      // A_RCᵀ y_R = t with t = −ρ_C − A_SCᵀ y_S; A_RCᵀ = Q[T; 0]Πᵀ, so y_R = Π T⁻¹ (Qᵀt)₁
      auto t = t_c.head(nc);
      for (Eigen::Index c = 0; c < nc; ++c) t[c] = -rho[c_cols[c]];
      for (Eigen::Index k = 0; k < ns; ++k) t -= r.y_eq[s_rows[k]] * a_sc.row(k).transpose();
      applyQt(t);
      auto yr = y_work.head(nr);
      yr.setZero();
      yr.head(rank) = t.head(rank);
      qr.matrixQR()
          .topLeftCorner(rank, rank)
          .template triangularView<Eigen::Upper>()
          .solveInPlace(yr.head(rank));
      for (Eigen::Index k = 0; k < nr; ++k)
        r.y_eq[r_rows[qr.colsPermutation().indices()[k]]] = yr[k];
    }
    ax.noalias() = p.A * r.x;
    g_pattern.multiplyVector(r.x, gx);
    aty.noalias() = p.A.transpose() * r.y_eq;
    const detail::Scaling& sc = equilibration.scaling();
    detail::copyMeasures(
        kkt.evaluate(p, sc, r.x, r.y_eq, r.z_ineq, r.z_bound, px, ax, gx, aty, gtz, stationarity),
        r);
    // the answer in the original variables
    r.x.array() *= sc.d.array();
    r.y_eq.array() *= sc.e.array() / sc.c;
    r.z_ineq.array() *= sc.f.array() / sc.c;
    r.z_bound.array() /= sc.d.array() * sc.c;
    (void)n;
  }

  bool meetsTolerances() const {
    const QpResult& r = result;
    return r.x.allFinite() && r.relative_primal_residual <= settings.primal_tolerance &&
           r.relative_dual_residual <= settings.dual_tolerance &&
           r.relative_gap <= settings.gap_tolerance &&
           r.relative_row_complementarity <= settings.gap_tolerance;
  }

  void rememberActiveSet() {
    previous_count = q;
    for (int i = 0; i < q; ++i) {
      previous_row[static_cast<std::size_t>(i)] = active_row[static_cast<std::size_t>(i)];
      previous_side[static_cast<std::size_t>(i)] = active_side[static_cast<std::size_t>(i)];
    }
  }
};

ActiveSetQpSolver::ActiveSetQpSolver(const QpDimensions& dims, const QpSettings& settings)
    : impl_(std::make_unique<Impl>()) {
  impl_->settings = settings;
  impl_->resize(dims);
}
ActiveSetQpSolver::~ActiveSetQpSolver() = default;
ActiveSetQpSolver::ActiveSetQpSolver(ActiveSetQpSolver&&) noexcept = default;
ActiveSetQpSolver& ActiveSetQpSolver::operator=(ActiveSetQpSolver&&) noexcept = default;

QpStatus ActiveSetQpSolver::solve(const DenseQpProblem& problem) {
  const auto start = std::chrono::steady_clock::now();
  Impl& s = *impl_;
  QpResult& r = s.result;
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  r.algorithm = QpAlgorithm::kActiveSet;
  r.active_constraints = 0;
  const ValidationReport report = detail::checkShapesAndValues(problem);
  if (!report) {
    r.status = QpStatus::kInvalidInput;
    r.message = report.message;
    r.iterations = 0;
    r.solve_time_s = elapsed();
    return r.status;
  }
  if (!(problem.dimensions() == s.dims)) s.resize(problem.dimensions());
  if (s.settings.check_convexity) {
    const ValidationReport convex = detail::checkPositiveSemidefinite(problem.P, s.h);
    if (!convex) {
      r.status = QpStatus::kInvalidInput;
      r.message = convex.message;
      r.iterations = 0;
      r.solve_time_s = elapsed();
      return r.status;
    }
  }
  s.equilibration.compute(problem, s.settings.equilibrate, 0, s.scaled);
  const DenseQpProblem& scaled = s.scaled;
  if (!s.analyzed || !s.structureHolds(scaled.A)) s.analyze(scaled.A);
  if (!s.p_pattern.gather(scaled.P)) s.p_pattern.grow(scaled.P);
  if (!s.g_pattern.gather(scaled.G)) s.g_pattern.grow(scaled.G);

  int changes = 0;
  bool ok = s.eliminateEqualities(scaled) && s.reduce(scaled);
  if (ok) {
    if (s.nz > 0) {
      ok = s.goldfarbIdnani(changes);
    } else {
      // x is fixed by the equalities: it is the answer if it meets the inequalities
      s.q = 0;
      s.evaluateRows();
      int k = 0, side = 0;
      if (s.mostViolated(k, side, false)) {
        s.fallback_reason = "the equalities fix x and it violates an inequality";
        ok = false;
      }
    }
  }
  if (ok) {
    s.polish();
    s.recover(scaled);
    if (!s.meetsTolerances()) {
      s.fallback_reason = "the active-set answer misses the tolerances (relative primal " +
                          std::to_string(r.relative_primal_residual) + ", dual " +
                          std::to_string(r.relative_dual_residual) + ", gap " +
                          std::to_string(r.relative_gap) + ")";
      ok = false;
    }
  }
  if (ok) {
    s.rememberActiveSet();
    r.status = QpStatus::kSolved;
    r.message.clear();
    r.iterations = changes;
    r.active_constraints = s.q;
    r.solve_time_s = elapsed();
    return r.status;
  }

  // hand the problem to the interior point, whose status is certificate-backed
  ++s.fallbacks;
  s.previous_count = 0;
  s.fallback.settings() = s.settings;
  s.fallback.settings().check_convexity = false;  // done above when asked for
  (void)s.fallback.solve(problem);
  r = s.fallback.result();
  r.algorithm = QpAlgorithm::kInteriorPoint;
  r.solve_time_s = elapsed();
  return r.status;
}

const QpResult& ActiveSetQpSolver::result() const { return impl_->result; }
const QpSettings& ActiveSetQpSolver::settings() const { return impl_->settings; }
QpSettings& ActiveSetQpSolver::settings() { return impl_->settings; }
const QpDimensions& ActiveSetQpSolver::dimensions() const { return impl_->dims; }
long ActiveSetQpSolver::fallbacks() const { return impl_->fallbacks; }
const std::string& ActiveSetQpSolver::lastFallbackReason() const { return impl_->fallback_reason; }

}  // namespace stride::qp
