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

/// The diagonal scalings of a problem (all ones and c = 1: the identity).
struct Scaling {
  Eigen::VectorXd d;  // (n) variables: x = d ∘ x̃
  Eigen::VectorXd e;  // (n_eq) rows of A
  Eigen::VectorXd f;  // (n_ineq) rows of G
  double c{1.0};      // the cost

  void setIdentity(const QpDimensions& dims) {
    d.setOnes(dims.n);
    e.setOnes(dims.n_eq);
    f.setOnes(dims.n_ineq);
    c = 1.0;
  }
};

/// Computes the scaling of a problem and writes the scaled problem into a preallocated copy (same
/// dimensions and, for sparse matrices, the same patterns: no allocation then).
template <class Problem>
class Equilibration {
 public:
  void resize(const QpDimensions& dims) {
    scaling_.setIdentity(dims);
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
    double c = 1.0;
    if (equilibrate) {
      // 1. each constraint row to unit ∞-norm
      rowNorms(p);
      for (Eigen::Index i = 0; i < e.size(); ++i) e[i] = row_a_[i] > 0.0 ? 1.0 / row_a_[i] : 1.0;
      for (Eigen::Index i = 0; i < f.size(); ++i) f[i] = row_g_[i] > 0.0 ? 1.0 / row_g_[i] : 1.0;
      // 2. Ruiz passes over the columns and rows of K (the cost is normalized after them)
      for (int pass = 0; pass < ruiz_passes; ++pass) {
        col_.setZero();
        forEachEntry(p.P, [&](int i, int j, double v) {
          col_[j] = std::max(col_[j], c * d[i] * d[j] * std::abs(v));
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
      forEachEntry(p.P, [&](int i, int j, double v) {
        if (i == j && v > 0.0) diagonal_[count++] = d[j] * d[j] * v;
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
    scaleEntries(p.P, scaled.P, [&](int i, int j) { return c * d[i] * d[j]; });
    scaleEntries(p.A, scaled.A, [&](int i, int j) { return e[i] * d[j]; });
    scaleEntries(p.G, scaled.G, [&](int i, int j) { return f[i] * d[j]; });
    scaled.q = c * d.cwiseProduct(p.q);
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

  Scaling scaling_;
  Eigen::VectorXd col_, row_a_, row_g_, diagonal_;
};

}  // namespace stride::qp::detail
