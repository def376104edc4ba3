// The KKT measures of a primal-dual point (definitions in types.hpp), computed from a possibly
// scaled problem (scaling.hpp) and reported for the original one. Every solver's solved test and
// evaluateKkt use this one implementation.
//
// The relative measures are componentwise: each row's residual is divided by the magnitudes of the
// terms that make it up (|A_i||x| + |b_i| for an equality row, |P||x| + |q| + |A|ᵀ|y| + |G|ᵀ|z| +
// |z_b| for a stationarity component). They are therefore invariant under any positive scaling of
// the rows, of the variables and of the cost, so the scaled problem and the original give the same
// relative measures (up to rounding) and `solved` means the same whatever units the caller chose. A
// small normwise floor (kNormwiseFloor) keeps the measure finite where every term of a row
// vanishes.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

#include "matrix_entries.hpp"
#include "scaling.hpp"
#include "stride/qp/types.hpp"

namespace stride::qp::detail {

/// The measures of types.hpp, for the original (unscaled) problem.
struct KktMeasures {
  double objective{};
  double primal{};  // absolute, unscaled
  double dual{};
  double gap{};
  double rel_primal{};  // componentwise relative, scale invariant
  double rel_dual{};
  double rel_gap{};
  double rel_rows{};
};

inline void copyMeasures(const KktMeasures& m, QpResult& r) {
  r.objective = m.objective;
  r.primal_residual = m.primal;
  r.dual_residual = m.dual;
  r.complementarity_gap = m.gap;
  r.relative_primal_residual = m.rel_primal;
  r.relative_dual_residual = m.rel_dual;
  r.relative_gap = m.rel_gap;
  r.relative_row_complementarity = m.rel_rows;
}

/// A row whose terms all vanish is measured against this fraction of ‖row‖∞·‖x‖∞ (primal) or of
/// the largest dual term (dual): the absolute part of the test, relative to the problem's own
/// magnitudes so that it scales with them.
inline constexpr double kNormwiseFloor = 1e-4;

template <class Problem>
class KktEvaluator {
 public:
  void resize(const QpDimensions& dims) {
    abs_px_.setZero(dims.n);
    abs_aty_.setZero(dims.n);
    abs_gtz_.setZero(dims.n);
    dual_weight_.setZero(dims.n);
    abs_ax_.setZero(dims.n_eq);
    abs_gx_.setZero(dims.n_ineq);
    row_dual_.setZero(dims.n_ineq);
  }

  /// Measures of the point (x, y, z, z_b) of the (scaled) problem p, z and z_b the net multipliers
  /// of types.hpp, with the products Px, Ax, Gx, Aᵀy, Gᵀz of p given; reported for the original
  /// problem. `stationarity` (n) returns Px + q + Aᵀy + Gᵀz + z_b of p.
  using V = Eigen::Ref<const Eigen::VectorXd>;
  KktMeasures evaluate(const Problem& p, const Scaling& s, const V& x, const V& y, const V& z,
                       const V& zb, const V& px, const V& ax, const V& gx, const V& aty,
                       const V& gtz, Eigen::Ref<Eigen::VectorXd> stationarity) {
    const Eigen::Index n = x.size(), me = y.size(), mi = z.size();
    const bool has_lower = p.x_lower.size() == n, has_upper = p.x_upper.size() == n;
    KktMeasures m;
    const double c = s.c;
    double x_norm = 0.0;  // ‖x‖∞ of the original variables
    for (Eigen::Index j = 0; j < n; ++j) x_norm = std::max(x_norm, std::abs(s.d[j] * x[j]));

    // |P||x|, |A||x|, |A|ᵀ|y|, |G||x|, |G|ᵀ|z|
    absProduct(p.P, x, abs_px_);
    absProducts(p.A, x, y, abs_ax_, abs_aty_);
    absProducts(p.G, x, z, abs_gx_, abs_gtz_);

    // primal: each row against its own terms
    double primal = 0.0, rel_primal = 0.0;
    for (Eigen::Index i = 0; i < me; ++i) {
      const double r = std::abs(ax[i] - p.b[i]);
      primal = std::max(primal, r / s.e[i]);
      const double scale =
          abs_ax_[i] + std::abs(p.b[i]) + kNormwiseFloor * s.e[i] * s.a_norm[i] * x_norm;
      rel_primal = std::max(rel_primal, ratio(r, scale));
    }
    for (Eigen::Index i = 0; i < mi; ++i) {
      const double lo = p.l[i], up = p.u[i], v = gx[i];
      const double r = std::max({lo - v, v - up, 0.0});
      if (r > 0.0) {
        primal = std::max(primal, r / s.f[i]);
        const double side = lo - v > 0.0 ? lo : up;
        rel_primal = std::max(rel_primal, ratio(r, rowScale(i, side, x_norm, s)));
      }
    }
    for (Eigen::Index j = 0; j < n; ++j) {
      const double lo = has_lower ? p.x_lower[j] : -kInf, up = has_upper ? p.x_upper[j] : kInf;
      const double r = std::max({lo - x[j], x[j] - up, 0.0});
      if (r > 0.0) {
        primal = std::max(primal, r * s.d[j]);
        const double side = lo - x[j] > 0.0 ? lo : up;
        rel_primal = std::max(rel_primal, ratio(r, boundScale(j, side, x[j], x_norm, s)));
      }
    }

    // dual: each stationarity component against its own terms, with a floor at a fraction of the
    // largest dual term of the original problem
    double dual_terms = 0.0;
    for (Eigen::Index j = 0; j < n; ++j) {
      const double to_original = 1.0 / (c * s.d[j]);
      dual_terms = std::max({dual_terms, std::abs(px[j]) * to_original,
                             std::abs(p.q[j]) * to_original, std::abs(aty[j]) * to_original,
                             std::abs(gtz[j]) * to_original, std::abs(zb[j]) * to_original});
    }
    double dual = 0.0, rel_dual = 0.0;
    for (Eigen::Index j = 0; j < n; ++j) {
      stationarity[j] = px[j] + p.q[j] + aty[j] + gtz[j] + zb[j];
      const double r = std::abs(stationarity[j]);
      dual = std::max(dual, r / (c * s.d[j]));
      const double scale = abs_px_[j] + std::abs(p.q[j]) + abs_aty_[j] + abs_gtz_[j] +
                           std::abs(zb[j]) + kNormwiseFloor * c * s.d[j] * dual_terms;
      dual_weight_[j] = scale > 0.0 ? 1.0 / scale : kInf;
      rel_dual = std::max(rel_dual, ratio(r, scale));
    }
    // the weight of each multiplier of G in the stationarity of the variables its row touches:
    // max_j |G_ij| / (dual scale)_j, so that |z_i| · row_dual_i ≤ ε means "z_i could be zero"
    rowWeightedAbsMax(p.G, dual_weight_, row_dual_);

    // complementarity, row by row: the row is on its multiplier's side (relative to the row's
    // terms) or its multiplier is negligible in stationarity (relative to the dual terms); a
    // multiplier for a side that does not exist is a dual residual
    double gap = 0.0, rows = 0.0, gap_scale = 0.0;
    const auto pair = [&](double zi, double lo, double up, double v, double row_scale_lo,
                          double row_scale_up, double weight, double to_original_z) {
      if (zi == 0.0) return;
      const bool upper = zi > 0.0;
      const double side = upper ? up : lo;
      const double negligible = std::abs(zi) * weight;
      if (!std::isfinite(side)) {
        dual = std::max(dual, std::abs(zi) * to_original_z);
        rel_dual = std::max(rel_dual, negligible);
        return;
      }
      const double distance = std::abs(v - side);
      const double row_scale = upper ? row_scale_up : row_scale_lo;
      gap += std::abs(zi) * distance;
      gap_scale += std::abs(zi) * row_scale;
      rows = std::max(rows, std::min(ratio(distance, row_scale), negligible));
    };
    for (Eigen::Index i = 0; i < mi; ++i) {
      pair(z[i], p.l[i], p.u[i], gx[i], rowScale(i, p.l[i], x_norm, s),
           rowScale(i, p.u[i], x_norm, s), row_dual_[i], s.f[i] / c);
    }
    for (Eigen::Index j = 0; j < n; ++j) {
      const double lo = has_lower ? p.x_lower[j] : -kInf, up = has_upper ? p.x_upper[j] : kInf;
      pair(zb[j], lo, up, x[j], boundScale(j, lo, x[j], x_norm, s),
           boundScale(j, up, x[j], x_norm, s), dual_weight_[j], 1.0 / (c * s.d[j]));
    }
    double obj_scale = 0.0, objective = 0.0;
    for (Eigen::Index j = 0; j < n; ++j) {
      obj_scale += 0.5 * std::abs(x[j]) * abs_px_[j] + std::abs(p.q[j] * x[j]);
      objective += x[j] * (0.5 * px[j] + p.q[j]);
    }
    m.objective = objective / c;
    m.primal = primal;
    m.dual = dual;
    m.gap = gap / c;
    m.rel_primal = rel_primal;
    m.rel_dual = rel_dual;
    m.rel_gap = ratio(gap, obj_scale + gap_scale);
    m.rel_rows = rows;
    return m;
  }

 private:
  static double ratio(double a, double b) {
    if (a == 0.0) return 0.0;
    return b > 0.0 ? a / b : kInf;
  }
  // the terms of row i of G with the side `side`: |G_i||x| + |side| + the floor
  double rowScale(Eigen::Index i, double side, double x_norm, const Scaling& s) const {
    const double bound = std::isfinite(side) ? std::abs(side) : 0.0;
    return abs_gx_[i] + bound + kNormwiseFloor * s.f[i] * s.g_norm[i] * x_norm;
  }
  // the same for the bound row x_j (a row of the identity, scaled by 1/d_j)
  static double boundScale(Eigen::Index j, double side, double xj, double x_norm,
                           const Scaling& s) {
    const double bound = std::isfinite(side) ? std::abs(side) : 0.0;
    return std::abs(xj) + bound + kNormwiseFloor * x_norm / s.d[j];
  }

  Eigen::VectorXd abs_px_, abs_aty_, abs_gtz_, dual_weight_, abs_ax_, abs_gx_, row_dual_;
};

}  // namespace stride::qp::detail
