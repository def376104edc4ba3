// Equilibration of a QP before it is solved, so that the solve does not depend on the units the
// caller chose for the constraint rows and the cost.
//
// The scaled problem is the original under the change of variables x = D x̃ and a positive
// scaling of every row and of the cost:
//
//   P̃ = c D P D,  q̃ = c D q,  Ã = E A D,  b̃ = E b,  G̃ = F G D,  l̃ = F l,  ũ = F u,
//   x̃_lower = D⁻¹ x_lower,  x̃_upper = D⁻¹ x_upper,
//
// with D = diag(d), E = diag(e), F = diag(f) and c > 0. Its multipliers map back by
//   y = E ỹ / c,   z = F z̃ / c,   z_bound = D⁻¹ z̃_bound / c,
// and the objective by ½xᵀPx + qᵀx = (½x̃ᵀP̃x̃ + q̃ᵀx̃) / c.
//
// What is computed (docs/qp.md, "Scale-robust solves", has the measurements behind each choice):
//  1. every row of A and of G is divided by its ∞-norm, which removes any scaling of the rows
//     exactly, uniform or row by row;
//  2. optionally, `ruiz_passes` passes of Ruiz's equilibration of the KKT matrix
//     K = [P Aᵀ Gᵀ; A 0 0; G 0 0] (Ruiz 2001): every column (variable) and row divided by the
//     square root of its ∞-norm. Off by default: on the MPC problems it cost 1–4 interior-point
//     iterations and, with OSQP's cost scaling, failed solves after one Table I weight was raised;
//  3. the cost is divided by the median of the positive diagonal entries of P̃ (by ‖q̃‖∞ when P
//     has none), which removes a scaling of P and q exactly while keeping the problem's own
//     balance between its weights. Normalizing the largest entry of P or q instead (OSQP) pushes
//     the small weights below the regularization and was measured to fail.
// Steps 1 and 3 make the scaled problem, and so every iterate, the same whatever positive factors
// the caller multiplied the rows and the cost by (up to rounding).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "matrix_entries.hpp"
#include "stride/qp/types.hpp"

namespace stride::qp::detail {

/// The diagonal scalings of a problem (all ones and c = 1: the identity), and the ∞-norms of the
/// original rows, which the KKT measures use for their floors.
struct Scaling {
  Eigen::VectorXd d;       // (n) variables: x = d ∘ x̃
  Eigen::VectorXd e;       // (n_eq) rows of A
  Eigen::VectorXd f;       // (n_ineq) rows of G
  double c{1.0};           // the cost
  Eigen::VectorXd a_norm;  // (n_eq) ‖A_i‖∞ of the original problem
  Eigen::VectorXd g_norm;  // (n_ineq) ‖G_i‖∞ of the original problem

  void resize(const QpDimensions& dims) {
    d.setOnes(dims.n);
    e.setOnes(dims.n_eq);
    f.setOnes(dims.n_ineq);
    c = 1.0;
    a_norm.setZero(dims.n_eq);
    g_norm.setZero(dims.n_ineq);
  }
  /// The identity scaling of problem p (its row norms computed).
  template <class Problem>
  void setIdentity(const Problem& p) {
    resize(p.dimensions());
    rowAbsMax(p.A, a_norm);
    rowAbsMax(p.G, g_norm);
  }
};

/// Computes the scaling of a problem and writes the scaled problem into a preallocated copy (same
/// dimensions and, for sparse matrices, the same patterns: no allocation then).
template <class Problem>
class Equilibration {
 public:
  void resize(const QpDimensions& dims) {
    scaling_.resize(dims);
    col_.setZero(dims.n);
    row_a_.setZero(dims.n_eq);
    row_g_.setZero(dims.n_ineq);
    diagonal_.setZero(dims.n);
  }

  const Scaling& scaling() const { return scaling_; }

  /// equilibrate = false leaves the problem as given (the identity scaling).
  void compute(const Problem& p, bool equilibrate, int ruiz_passes, Problem& scaled) {
    Eigen::VectorXd& d = scaling_.d;
    Eigen::VectorXd& e = scaling_.e;
    Eigen::VectorXd& f = scaling_.f;
    d.setOnes();
    e.setOnes();
    f.setOnes();
    rowAbsMax(p.A, scaling_.a_norm);
    rowAbsMax(p.G, scaling_.g_norm);
    double c = 1.0;
    const bool scale_variables = equilibrate && ruiz_passes > 0;
    if (equilibrate) {
      // 1. each constraint row to unit ∞-norm
      for (Eigen::Index i = 0; i < e.size(); ++i) {
        e[i] = scaling_.a_norm[i] > 0.0 ? 1.0 / scaling_.a_norm[i] : 1.0;
      }
      for (Eigen::Index i = 0; i < f.size(); ++i) {
        f[i] = scaling_.g_norm[i] > 0.0 ? 1.0 / scaling_.g_norm[i] : 1.0;
      }
      // 2. Ruiz passes over the columns and rows of K (the cost is normalized after them)
      for (int pass = 0; pass < ruiz_passes; ++pass) {
        col_.setZero();
        forEachEntry(p.P, [&](int i, int j, double v) {
          col_[j] = std::max(col_[j], d[i] * d[j] * std::abs(v));
        });
        rowNorms(p);
        forEachEntry(p.A, [&](int i, int j, double v) {
          col_[j] = std::max(col_[j], e[i] * d[j] * std::abs(v));
        });
        forEachEntry(p.G, [&](int i, int j, double v) {
          col_[j] = std::max(col_[j], f[i] * d[j] * std::abs(v));
        });
        for (Eigen::Index j = 0; j < d.size(); ++j) d[j] /= std::sqrt(limited(col_[j]));
        for (Eigen::Index i = 0; i < e.size(); ++i) e[i] /= std::sqrt(limited(row_a_[i]));
        for (Eigen::Index i = 0; i < f.size(); ++i) f[i] /= std::sqrt(limited(row_g_[i]));
      }
      // 3. the median curvature to 1
      Eigen::Index count = 0;
      forEachDiagonal(p.P, [&](Eigen::Index j, double v) {
        if (v > 0.0) diagonal_[count++] = d[j] * d[j] * v;
      });
      double typical = 0.0;
      if (count > 0) {
        double* begin = diagonal_.data();
        std::nth_element(begin, begin + count / 2, begin + count);
        typical = begin[count / 2];
      } else {
        for (Eigen::Index j = 0; j < d.size(); ++j)
          typical = std::max(typical, std::abs(d[j] * p.q[j]));
      }
      c = typical > 0.0 && std::isfinite(typical) ? 1.0 / typical : 1.0;
    }
    scaling_.c = c;
    const Eigen::VectorXd* columns = scale_variables ? &d : nullptr;
    if (scale_variables)
      scaleMatrix(p.P, d, columns, c, scaled.P);
    else
      scaleMatrix(p.P, c, scaled.P);
    scaleMatrix(p.A, e, columns, 1.0, scaled.A);
    scaleMatrix(p.G, f, columns, 1.0, scaled.G);
    if (scale_variables)
      scaled.q = c * d.cwiseProduct(p.q);
    else
      scaled.q = c * p.q;
    scaled.b = e.cwiseProduct(p.b);
    scaled.l = f.cwiseProduct(p.l);  // ±inf stay ±inf (f > 0)
    scaled.u = f.cwiseProduct(p.u);
    // (same sizes as the previous solve: no allocation)
    if (p.x_lower.size())
      scaled.x_lower = p.x_lower.cwiseQuotient(d);
    else
      scaled.x_lower.resize(0);
    if (p.x_upper.size())
      scaled.x_upper = p.x_upper.cwiseQuotient(d);
    else
      scaled.x_upper.resize(0);
  }

 private:
  // ∞-norms of the rows of the currently scaled A and G
  void rowNorms(const Problem& p) {
    const Eigen::VectorXd& d = scaling_.d;
    const Eigen::VectorXd& e = scaling_.e;
    const Eigen::VectorXd& f = scaling_.f;
    row_a_.setZero();
    row_g_.setZero();
    forEachEntry(p.A, [&](int i, int j, double v) {
      row_a_[i] = std::max(row_a_[i], e[i] * d[j] * std::abs(v));
    });
    forEachEntry(p.G, [&](int i, int j, double v) {
      row_g_[i] = std::max(row_g_[i], f[i] * d[j] * std::abs(v));
    });
  }
  // a Ruiz pass leaves a row or column with a norm too small to mean anything alone, and never
  // scales by more than 1e4 (OSQP's limits)
  static double limited(double norm) {
    if (!(norm >= kMinNorm)) return 1.0;
    return std::min(norm, kMaxNorm);
  }
  static constexpr double kMinNorm = 1e-4;
  static constexpr double kMaxNorm = 1e4;

  // f(j, P_jj) for the diagonal of P
  template <class F>
  static void forEachDiagonal(const Eigen::SparseMatrix<double>& m, F&& f) {
    forEachEntry(m, [&](int i, int j, double v) {
      if (i == j) f(j, v);
    });
  }
  template <class F>
  static void forEachDiagonal(const Eigen::MatrixXd& m, F&& f) {
    for (Eigen::Index j = 0; j < m.rows(); ++j) f(j, m(j, j));
  }

  Scaling scaling_;
  Eigen::VectorXd col_, row_a_, row_g_, diagonal_;
};

}  // namespace stride::qp::detail
