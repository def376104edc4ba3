// Primal-dual interior-point core with Mehrotra's predictor-corrector, shared by the dense and the
// sparse solver; the linear algebra is a Backend (dense Schur complement or sparse LDLᵀ).
//
// Each side of a two-sided row gets a slack and a multiplier (Nocedal & Wright 2006, §16.6):
//   upper side:  c x + s_u = up,   lower side:  c x − s_l = lo,   s, λ ≥ 0,  s∘λ → 0,
// where the rows c are the rows of G followed by the identity (the bounds on x). Eliminating the
// slacks and multipliers from the Newton system leaves the quasi-definite reduced KKT system
//   [P + Cᵀ D C + ρI   Aᵀ ] [Δx]   [r_x]
//   [A                 −δI] [Δy] = [r_y],   D = λ_u/s_u + λ_l/s_l,
// which the Backend factorizes once per iteration and solves twice (predictor and corrector).
//
// The solve runs on the equilibrated problem (scaling.hpp); the solved test uses the KKT measures
// of kkt.hpp, which are those of the original problem, and the answer is reported in the original
// variables.
//
// Backend interface (Backend::Problem is the problem type it multiplies with):
//   void multiplyP(const VectorXd& x, VectorXd& out);   out = P x
//   void multiplyA(x, out); multiplyAt(y, out); multiplyG(x, out); multiplyGt(z, out)
//   bool factor(const VectorXd& d_ineq, const VectorXd& d_bound, double rho, double delta)
//   void solve(VectorXd& rx, VectorXd& ry)               overwrites the right-hand side with Δx, Δy
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "kkt.hpp"
#include "matrix_entries.hpp"
#include "scaling.hpp"
#include "stride/qp/types.hpp"

namespace stride::qp::detail {

/// STRIDE_QP_TRACE=1 prints one line per iteration to stderr (read once per process).
inline bool traceEnabled() {
  static const bool enabled = std::getenv("STRIDE_QP_TRACE") != nullptr;
  return enabled;
}

template <class Backend>
class InteriorPoint {
 public:
  using Problem = typename Backend::Problem;

  void resize(const QpDimensions& dims) {
    dims_ = dims;
    const int n = dims.n, me = dims.n_eq, mi = dims.n_ineq, m = mi + n;
    x_.setZero(n);
    y_.setZero(me);
    lo_.setZero(m);
    up_.setZero(m);
    has_lo_.setZero(m);
    has_up_.setZero(m);
    s_lo_.setZero(m);
    s_up_.setZero(m);
    lam_lo_.setZero(m);
    lam_up_.setZero(m);
    cx_.setZero(m);
    dcx_.setZero(m);
    ds_lo_.setZero(m);
    ds_up_.setZero(m);
    dlam_lo_.setZero(m);
    dlam_up_.setZero(m);
    r_lo_.setZero(m);
    r_up_.setZero(m);
    d_.setZero(m);
    e_.setZero(m);
    z_net_.setZero(m);
    px_.setZero(n);
    ax_.setZero(me);
    aty_.setZero(n);
    ctz_.setZero(n);
    tmp_n_.setZero(n);
    r_dual_.setZero(n);
    r_eq_.setZero(me);
    rx_.setZero(n);
    ry_.setZero(me);
    dx_.setZero(n);
    d_comp_up_.setZero(m);
    prev_y_.setZero(me);
    prev_lam_up_.setZero(m);
    prev_lam_lo_.setZero(m);
    prev_v_.setZero(n);
    v_.setZero(n);
    d_comp_lo_.setZero(m);
    stationarity_.setZero(n);
    warm_x_.setZero(n);
    warm_y_.setZero(me);
    warm_z_.setZero(m);
    kkt_.resize(dims);
    have_previous_ = false;
  }

  const QpDimensions& dimensions() const { return dims_; }

  /// Warm start from a primal point and net multipliers of the original problem (empty: no dual
  /// guess). Kept in the original units: the next solve maps it into its own scaling.
  void setWarmStart(const Eigen::VectorXd& x, const Eigen::VectorXd& y, const Eigen::VectorXd& z,
                    const Eigen::VectorXd& zb) {
    const int n = dims_.n, mi = dims_.n_ineq;
    if (x.size() != n) return;
    warm_x_ = x;
    if (y.size() == dims_.n_eq)
      warm_y_ = y;
    else
      warm_y_.setZero();
    for (int i = 0; i < mi + n; ++i) {
      warm_z_[i] = i < mi ? (z.size() == mi ? z[i] : 0.0) : (zb.size() == n ? zb[i - mi] : 0.0);
    }
    have_previous_ = true;
  }

  /// Runs the method on the (scaled) problem the backend is bound to, `pv`, whose scaling from the
  /// original problem is `scaling`; fills result (status, x, multipliers, residuals, iterations)
  /// for the original problem.
  void run(Backend& backend, const Problem& pv, const Scaling& scaling, const QpSettings& settings,
           QpResult& result) {
    const int n = dims_.n, mi = dims_.n_ineq, m = mi + n;
    scaling_ = &scaling;
    // sides of every row: G rows first, then the bounds on x
    for (int i = 0; i < m; ++i) {
      double lo, up;
      if (i < mi) {
        lo = pv.l[i];
        up = pv.u[i];
      } else {
        lo = pv.x_lower.size() ? pv.x_lower[i - mi] : -kInf;
        up = pv.x_upper.size() ? pv.x_upper[i - mi] : kInf;
      }
      has_lo_[i] = std::isfinite(lo) ? 1.0 : 0.0;
      has_up_[i] = std::isfinite(up) ? 1.0 : 0.0;
      lo_[i] = std::isfinite(lo) ? lo : 0.0;
      up_[i] = std::isfinite(up) ? up : 0.0;
    }
    num_sides_ = static_cast<int>(has_lo_.sum() + has_up_.sum());
    // ρ and δ act on the equilibrated problem, whose KKT rows and columns have norms near 1
    const double rho = settings.primal_regularization;
    const double delta = settings.dual_regularization;

    const bool warm = settings.warm_start && have_previous_;
    if (!initialize(backend, pv, rho, delta, warm)) {
      const double unknown = std::numeric_limits<double>::quiet_NaN();
      measures_ = {unknown, unknown, unknown, unknown, unknown, unknown, unknown, unknown};
      finish(result, QpStatus::kNumericalError, 0,
             "factorization of the initial KKT system failed");
      return;
    }

    QpStatus status = QpStatus::kMaxIterations;
    const char* message = "iteration limit reached";
    int iter = 0;
    bool warm_active = warm;
    int start_iter = 0;  // iteration of the (last) start, cold or warm
    for (;; ++iter) {
      computeResiduals(backend, pv);
      if (!std::isfinite(r_dual_norm_) || !std::isfinite(primal_norm_) || !std::isfinite(gap_)) {
        status = QpStatus::kNumericalError;
        message = "iterates became non-finite";
        break;
      }
      if (traceEnabled()) {
        std::fprintf(
            stderr,
            "it %2d  obj %+.6e  pres %.2e  dres %.2e  gap %.2e  (rel %.1e %.1e %.1e, rows %.1e)\n",
            iter, objective_, primal_norm_, r_dual_norm_, gap_, rel_primal_, rel_dual_, rel_gap_,
            rel_complementarity_);
      }
      if (rel_primal_ <= settings.primal_tolerance && rel_dual_ <= settings.dual_tolerance &&
          rel_gap_ <= settings.gap_tolerance && rel_complementarity_ <= settings.gap_tolerance) {
        status = QpStatus::kSolved;
        message = "";
        break;
      }
      // a warm start that makes no progress is abandoned for the cold start (the iteration count
      // goes on, so max_iterations still bounds the whole solve)
      const double merit = std::max({rel_primal_, rel_dual_, rel_gap_, rel_complementarity_});
      if (warm_active && iter - start_iter >= kStallWindow &&
          merit > kStallRatio * merit_history_[(iter - kStallWindow) % kStallWindow]) {
        if (traceEnabled()) std::fprintf(stderr, "       warm start stalled: cold restart\n");
        warm_active = false;
        start_iter = iter + 1;
        if (!initialize(backend, pv, rho, delta, false)) {
          status = QpStatus::kNumericalError;
          message = "factorization of the initial KKT system failed";
          break;
        }
        continue;
      }
      merit_history_[iter % kStallWindow] = merit;
      if (iter > start_iter &&
          (primalInfeasible(pv, settings.infeasibility_tolerance) ||
           primalInfeasibleByChange(backend, pv, settings.infeasibility_tolerance))) {
        status = QpStatus::kPrimalInfeasible;
        message = "a Farkas certificate of primal infeasibility holds";
        break;
      }
      if (iter > start_iter && dualInfeasible(backend, pv, settings.infeasibility_tolerance)) {
        status = QpStatus::kDualInfeasible;
        message = "a direction of unbounded descent exists";
        break;
      }
      if (iter >= settings.max_iterations) break;
      // multipliers and Aᵀy + Gᵀz + z_b of this iterate, for the certificate on their change
      prev_y_ = y_;
      prev_lam_up_ = lam_up_;
      prev_lam_lo_ = lam_lo_;
      prev_v_ = v_;

      // complementarity measure and the scaling D of the reduced system
      double mu = 0.0;
      for (int i = 0; i < m; ++i) {
        double d = 0.0;
        if (has_up_[i] != 0.0) {
          mu += s_up_[i] * lam_up_[i];
          d += lam_up_[i] / s_up_[i];
        }
        if (has_lo_[i] != 0.0) {
          mu += s_lo_[i] * lam_lo_[i];
          d += lam_lo_[i] / s_lo_[i];
        }
        d_[i] = d;
      }
      mu = num_sides_ > 0 ? mu / num_sides_ : 0.0;
      // a failed factorization is retried with stronger regularization before giving up
      bool factored = false;
      for (double boost = 1.0; !factored && boost <= kMaxRegularizationBoost; boost *= 1e3) {
        factored = backend.factor(d_.head(mi), d_.tail(n), boost * rho, boost * delta);
      }
      if (!factored) {
        status = QpStatus::kNumericalError;
        message = "KKT factorization failed";
        break;
      }
      // predictor (affine scaling) direction: target s∘λ = 0
      computeDirection(backend, 0.0, false);
      const double alpha_aff = maxStep();
      double mu_aff = 0.0;
      for (int i = 0; i < m; ++i) {
        mu_aff += has_up_[i] * (s_up_[i] + alpha_aff * ds_up_[i]) *
                      (lam_up_[i] + alpha_aff * dlam_up_[i]) +
                  has_lo_[i] * (s_lo_[i] + alpha_aff * ds_lo_[i]) *
                      (lam_lo_[i] + alpha_aff * dlam_lo_[i]);
      }
      mu_aff = num_sides_ > 0 ? mu_aff / num_sides_ : 0.0;
      const double ratio = mu > 0.0 ? mu_aff / mu : 0.0;
      const double sigma = std::clamp(ratio * ratio * ratio, 0.0, 1.0);
      // corrector: centring σμ plus the second-order term Δs_aff∘Δλ_aff
      computeDirection(backend, sigma * mu, true);
      const double alpha = std::min(1.0, kStepFraction * maxStep());
      if (!(alpha > 0.0)) {
        status = QpStatus::kNumericalError;
        message = "zero step length";
        break;
      }
      if (traceEnabled()) {
        std::fprintf(stderr, "       mu %.2e  sigma %.2e  step %.2e (predictor %.2e)\n", mu, sigma,
                     alpha, alpha_aff);
      }
      x_ += alpha * dx_;
      y_ += alpha * ry_;
      for (int i = 0; i < m; ++i) {
        if (has_up_[i] != 0.0) {
          s_up_[i] = std::max(s_up_[i] + alpha * ds_up_[i], kTiny);
          lam_up_[i] = std::max(lam_up_[i] + alpha * dlam_up_[i], kTiny);
        }
        if (has_lo_[i] != 0.0) {
          s_lo_[i] = std::max(s_lo_[i] + alpha * ds_lo_[i], kTiny);
          lam_lo_[i] = std::max(lam_lo_[i] + alpha * dlam_lo_[i], kTiny);
        }
      }
      last_dx_scale_ = alpha;
    }
    finish(result, status, iter, message);
    have_previous_ = true;
  }

 private:
  // Fraction of the step to the boundary. Measured over 484 closed-loop MPC QPs (walking and
  // turning runs): 0.995 → 7.51 mean / 12 p99 iterations, 0.999 → 7.05 / 10, with no failure
  // either way (docs/qp.md).
  static constexpr double kStepFraction = 0.999;
  static constexpr double kTiny = 1e-300;

  bool initialize(Backend& backend, const Problem& pv, double rho, double delta, bool warm) {
    const int n = dims_.n, mi = dims_.n_ineq, m = mi + n;
    if (warm) {
      // the warm point in this solve's scaling: x̃ = x/d, ỹ = c y/e, z̃ = c z/f, z̃_b = c d z_b
      const Scaling& sc = *scaling_;
      x_ = warm_x_.cwiseQuotient(sc.d);
      y_ = sc.c * warm_y_.cwiseQuotient(sc.e);
      for (int i = 0; i < m; ++i) {
        const double zi = i < mi ? sc.c * warm_z_[i] / sc.f[i] : sc.c * sc.d[i - mi] * warm_z_[i];
        lam_up_[i] = std::max(zi, 0.0);
        lam_lo_[i] = std::max(-zi, 0.0);
      }
      // keep x, y and the multipliers; push slacks and multipliers into the interior
      backend.multiplyG(x_, cx_.head(mi));
      cx_.tail(n) = x_;
      for (int i = 0; i < m; ++i) {
        s_up_[i] = has_up_[i] * std::max(up_[i] - cx_[i], kWarmFloor);
        s_lo_[i] = has_lo_[i] * std::max(cx_[i] - lo_[i], kWarmFloor);
        lam_up_[i] = has_up_[i] * std::max(lam_up_[i], kWarmFloor);
        lam_lo_[i] = has_lo_[i] * std::max(lam_lo_[i], kWarmFloor);
      }
      recentreWarmStart(backend, pv);
      return true;
    }
    // Mehrotra-style start: least-squares point with D = 1, i.e. minimize
    // ½xᵀPx + qᵀx + ½‖slack‖² subject to Ax = b, then shift slacks and multipliers inside.
    for (int i = 0; i < m; ++i) d_[i] = has_up_[i] + has_lo_[i];
    if (!backend.factor(d_.head(mi), d_.tail(n), rho, delta)) return false;
    for (int i = 0; i < m; ++i) e_[i] = has_up_[i] * up_[i] + has_lo_[i] * lo_[i];
    backend.multiplyGt(e_.head(mi), rx_);
    rx_ += e_.tail(n) - pv.q;
    ry_ = pv.b;
    backend.solve(rx_, ry_);
    x_ = rx_;
    y_ = ry_;
    backend.multiplyG(x_, cx_.head(mi));
    cx_.tail(n) = x_;
    double min_s = kInf;
    for (int i = 0; i < m; ++i) {
      s_up_[i] = has_up_[i] * (up_[i] - cx_[i]);
      s_lo_[i] = has_lo_[i] * (cx_[i] - lo_[i]);
      if (has_up_[i] != 0.0) min_s = std::min(min_s, s_up_[i]);
      if (has_lo_[i] != 0.0) min_s = std::min(min_s, s_lo_[i]);
    }
    if (num_sides_ == 0) return true;
    // slacks and multipliers start at the same values (λ = −raw residual of cvxopt's start would
    // also do); shift so both are positive, then balance them (Nocedal & Wright, §14.2)
    const double shift = std::max(-1.5 * min_s, 0.0);
    double dot = 0.0, sum = 0.0;
    for (int i = 0; i < m; ++i) {
      if (has_up_[i] != 0.0) {
        s_up_[i] += shift;
        lam_up_[i] = 1.0;
        dot += s_up_[i];
        sum += 1.0;
      }
      if (has_lo_[i] != 0.0) {
        s_lo_[i] += shift;
        lam_lo_[i] = 1.0;
        dot += s_lo_[i];
        sum += 1.0;
      }
    }
    const double s_mean = std::max(dot / sum, 1.0);
    for (int i = 0; i < m; ++i) {
      if (has_up_[i] != 0.0) {
        s_up_[i] = std::max(s_up_[i], 1e-2 * s_mean);
        lam_up_[i] = kInitialMultiplier;
      } else {
        s_up_[i] = lam_up_[i] = 0.0;
      }
      if (has_lo_[i] != 0.0) {
        s_lo_[i] = std::max(s_lo_[i], 1e-2 * s_mean);
        lam_lo_[i] = kInitialMultiplier;
      } else {
        s_lo_[i] = lam_lo_[i] = 0.0;
      }
    }
    return true;
  }

  // The previous solution is the end of the previous problem's central path: its pairs s_i λ_i are
  // near zero, far below what the new problem's residuals call for, and a few pairs are much
  // smaller than the rest. From such a point the predictor step is blocked at ~1e-3 and Mehrotra's
  // corrector (whose second-order term assumes the full step) can cycle with μ stuck: on a
  // closed-loop MPC sequence it ran into the iteration limit
  // (tests/common/qp/test_qp_warm_start.cpp). An infeasible path-following method keeps μ
  // proportional to the residuals, so every pair is raised to at least μ_w = κ · (mean slack) ·
  // min(1, relative residual of the warm point) — the cold start's centring level (mean slack with
  // unit multipliers) scaled by how far the new problem is from the previous one. Each raised pair
  // is multiplied by one factor on both s_i and λ_i, which keeps λ_i/s_i, the scaling D of the KKT
  // system that carries the previous active set.
  void recentreWarmStart(Backend& backend, const Problem& pv) {
    const int m = dims_.n_ineq + dims_.n;
    if (num_sides_ == 0) return;
    computeResiduals(backend, pv);
    double slack_sum = 0.0;
    for (int i = 0; i < m; ++i) slack_sum += has_up_[i] * s_up_[i] + has_lo_[i] * s_lo_[i];
    const double distance = std::min(1.0, std::max(rel_primal_, rel_dual_));
    const double floor = kWarmCentring * (slack_sum / num_sides_) * distance;
    const auto raise = [floor](double& s, double& lam) {
      const double product = s * lam;
      if (product < floor) {
        const double factor = std::sqrt(floor / product);
        s *= factor;
        lam *= factor;
      }
    };
    for (int i = 0; i < m; ++i) {
      if (has_up_[i] != 0.0) raise(s_up_[i], lam_up_[i]);
      if (has_lo_[i] != 0.0) raise(s_lo_[i], lam_lo_[i]);
    }
  }

  // residuals of the current iterate (scaled, for the Newton system) and the KKT measures of the
  // original problem (kkt.hpp), on which the solved test is judged
  void computeResiduals(Backend& backend, const Problem& pv) {
    const int n = dims_.n, mi = dims_.n_ineq, m = mi + n;
    backend.multiplyP(x_, px_);
    backend.multiplyA(x_, ax_);
    backend.multiplyAt(y_, aty_);
    backend.multiplyG(x_, cx_.head(mi));
    cx_.tail(n) = x_;
    z_net_ = lam_up_ - lam_lo_;
    backend.multiplyGt(z_net_.head(mi), ctz_);
    v_ = aty_ + ctz_ + z_net_.tail(n);
    r_dual_ = px_ + pv.q + v_;
    r_eq_ = ax_ - pv.b;
    for (int i = 0; i < m; ++i) {
      r_up_[i] = has_up_[i] * (cx_[i] + s_up_[i] - up_[i]);
      r_lo_[i] = has_lo_[i] * (cx_[i] - s_lo_[i] - lo_[i]);
    }
    // Complementarity is judged row by row as well as by the gap: the gap relative to the
    // objective's terms can hide one badly complementary row (on the MPC, whose objective is
    // dominated by the dropped constant ½ x_refᵀ Q x_ref of its tracking terms, one row was
    // complementary only to 1.6e-3 and late-horizon forces were 0.9 N off; docs/qp.md).
    measures_ = kkt_.evaluate(pv, *scaling_, x_, y_, z_net_.head(mi), z_net_.tail(n), px_, ax_,
                              cx_.head(mi), aty_, ctz_, stationarity_);
    r_dual_norm_ = measures_.dual;
    primal_norm_ = measures_.primal;
    gap_ = measures_.gap;
    objective_ = measures_.objective;
    rel_primal_ = measures_.rel_primal;
    rel_dual_ = measures_.rel_dual;
    rel_gap_ = measures_.rel_gap;
    rel_complementarity_ = measures_.rel_rows;
  }

  // Newton direction for complementarity target `target` (σμ); with `corrector`, the predictor's
  // Δs∘Δλ enters the complementarity residual (Mehrotra's second-order correction)
  void computeDirection(Backend& backend, double target, bool corrector) {
    const int n = dims_.n, mi = dims_.n_ineq, m = mi + n;
    for (int i = 0; i < m; ++i) {
      double e = 0.0;
      if (has_up_[i] != 0.0) {
        const double rc =
            s_up_[i] * lam_up_[i] - target + (corrector ? ds_up_[i] * dlam_up_[i] : 0.0);
        comp_up_tmp(i) = rc;
        e += (lam_up_[i] * r_up_[i] - rc) / s_up_[i];
      }
      if (has_lo_[i] != 0.0) {
        const double rc =
            s_lo_[i] * lam_lo_[i] - target + (corrector ? ds_lo_[i] * dlam_lo_[i] : 0.0);
        comp_lo_tmp(i) = rc;
        // lower side row is −c: its slack residual is −r_lo
        e -= (lam_lo_[i] * (-r_lo_[i]) - rc) / s_lo_[i];
      }
      e_[i] = e;
    }
    backend.multiplyGt(e_.head(mi), rx_);
    rx_ = -r_dual_ - rx_ - e_.tail(n);
    ry_ = -r_eq_;
    backend.solve(rx_, ry_);
    dx_ = rx_;
    backend.multiplyG(dx_, dcx_.head(mi));
    dcx_.tail(n) = dx_;
    for (int i = 0; i < m; ++i) {
      if (has_up_[i] != 0.0) {
        ds_up_[i] = -r_up_[i] - dcx_[i];
        dlam_up_[i] = (-comp_up_tmp(i) - lam_up_[i] * ds_up_[i]) / s_up_[i];
      } else {
        ds_up_[i] = dlam_up_[i] = 0.0;
      }
      if (has_lo_[i] != 0.0) {
        ds_lo_[i] = r_lo_[i] + dcx_[i];
        dlam_lo_[i] = (-comp_lo_tmp(i) - lam_lo_[i] * ds_lo_[i]) / s_lo_[i];
      } else {
        ds_lo_[i] = dlam_lo_[i] = 0.0;
      }
    }
  }

  double& comp_up_tmp(int i) { return d_comp_up_[i]; }
  double& comp_lo_tmp(int i) { return d_comp_lo_[i]; }

  // largest α ≤ 1 keeping every slack and multiplier non-negative
  double maxStep() const {
    double alpha = 1.0;
    const int m = dims_.n_ineq + dims_.n;
    for (int i = 0; i < m; ++i) {
      if (has_up_[i] != 0.0) {
        if (ds_up_[i] < 0.0) alpha = std::min(alpha, -s_up_[i] / ds_up_[i]);
        if (dlam_up_[i] < 0.0) alpha = std::min(alpha, -lam_up_[i] / dlam_up_[i]);
      }
      if (has_lo_[i] != 0.0) {
        if (ds_lo_[i] < 0.0) alpha = std::min(alpha, -s_lo_[i] / ds_lo_[i]);
        if (dlam_lo_[i] < 0.0) alpha = std::min(alpha, -lam_lo_[i] / dlam_lo_[i]);
      }
    }
    return alpha;
  }

  // Farkas: Aᵀy + Cᵀ(λ_u − λ_l) = 0 with bᵀy + upᵀλ_u − loᵀλ_l < 0, tested on the current
  // multipliers scaled to unit ∞-norm
  bool primalInfeasible(const Problem& pv, double tol) const {
    const int n = dims_.n, mi = dims_.n_ineq;
    double scale = y_.size() ? y_.lpNorm<Eigen::Infinity>() : 0.0;
    scale = std::max(scale, lam_up_.size() ? lam_up_.lpNorm<Eigen::Infinity>() : 0.0);
    scale = std::max(scale, lam_lo_.size() ? lam_lo_.lpNorm<Eigen::Infinity>() : 0.0);
    if (!(scale > 0.0)) return false;
    // ‖Aᵀy + Gᵀz + z_b‖ / scale
    double residual = 0.0;
    for (int j = 0; j < n; ++j) {
      residual = std::max(residual, std::abs(aty_[j] + ctz_[j] + z_net_[mi + j]));
    }
    double support = pv.b.dot(y_);
    for (int i = 0; i < mi + n; ++i) {
      support += has_up_[i] * up_[i] * lam_up_[i] - has_lo_[i] * lo_[i] * lam_lo_[i];
    }
    return residual <= tol * scale && support < -tol * scale * kCertificateMargin;
  }

  // the same certificate on the change of the multipliers over the last step (OSQP-style δy):
  // on an infeasible problem they diverge along a certificate, while the cost term Px + q that
  // dominates the multipliers themselves cancels out of the difference
  template <class B>
  bool primalInfeasibleByChange(B& backend, const Problem& pv, double tol) {
    const int n = dims_.n, mi = dims_.n_ineq, m = mi + n;
    // quick screen on the full change (its Aᵀδy + Gᵀδz + δz_b is v − v_prev, no products)
    double scale = 0.0, support = 0.0;
    for (int i = 0; i < dims_.n_eq; ++i) {
      const double dy = y_[i] - prev_y_[i];
      scale = std::max(scale, std::abs(dy));
      support += pv.b[i] * dy;
    }
    for (int i = 0; i < m; ++i) {
      const double du = lam_up_[i] - prev_lam_up_[i], dl = lam_lo_[i] - prev_lam_lo_[i];
      scale = std::max({scale, std::abs(du), std::abs(dl)});
      support += has_up_[i] * up_[i] * du - has_lo_[i] * lo_[i] * dl;
    }
    if (!(scale > 0.0) || !(support < -tol * scale)) return false;
    double residual = 0.0;
    for (int j = 0; j < n; ++j) residual = std::max(residual, std::abs(v_[j] - prev_v_[j]));
    if (residual > tol * scale) return false;
    // exact Farkas test on (δy, max(δλ, 0)), whose inequality part is non-negative as required
    ry_ = y_ - prev_y_;
    scale = ry_.size() ? ry_.lpNorm<Eigen::Infinity>() : 0.0;
    support = pv.b.dot(ry_);
    for (int i = 0; i < m; ++i) {
      const double du = has_up_[i] * std::max(lam_up_[i] - prev_lam_up_[i], 0.0);
      const double dl = has_lo_[i] * std::max(lam_lo_[i] - prev_lam_lo_[i], 0.0);
      e_[i] = du - dl;
      scale = std::max({scale, du, dl});
      support += up_[i] * du - lo_[i] * dl;
    }
    if (!(scale > 0.0) || !(support < -tol * scale * kCertificateMargin)) return false;
    backend.multiplyAt(ry_, tmp_n_);
    backend.multiplyGt(e_.head(mi), rx_);
    residual = (tmp_n_ + rx_ + e_.tail(n)).template lpNorm<Eigen::Infinity>();
    return residual <= tol * scale;
  }

  // unbounded direction: the last step Δx with PΔx = 0, AΔx = 0, CΔx within the open sides, qᵀΔx <
  // 0
  template <class B>
  bool dualInfeasible(B& backend, const Problem& pv, double tol) {
    const int n = dims_.n, mi = dims_.n_ineq;
    const double scale = dx_.size() ? dx_.lpNorm<Eigen::Infinity>() : 0.0;
    if (!(scale > 0.0)) return false;
    if (!(pv.q.dot(dx_) < -tol * scale * kCertificateMargin)) return false;
    backend.multiplyP(dx_, tmp_n_);
    if (tmp_n_.lpNorm<Eigen::Infinity>() > tol * scale) return false;
    if (dims_.n_eq > 0) {
      backend.multiplyA(dx_, ry_);
      if (ry_.lpNorm<Eigen::Infinity>() > tol * scale) return false;
    }
    backend.multiplyG(dx_, dcx_.head(mi));
    dcx_.tail(n) = dx_;
    for (int i = 0; i < mi + n; ++i) {
      if (has_up_[i] != 0.0 && dcx_[i] > tol * scale) return false;
      if (has_lo_[i] != 0.0 && dcx_[i] < -tol * scale) return false;
    }
    return true;
  }

  // the answer in the original variables (scaling.hpp), which is also the next warm start
  void finish(QpResult& result, QpStatus status, int iterations, const char* message) {
    const int n = dims_.n, mi = dims_.n_ineq;
    const Scaling& sc = *scaling_;
    result.status = status;
    result.x = sc.d.cwiseProduct(x_);
    result.y_eq = sc.e.cwiseProduct(y_) / sc.c;
    z_net_ = lam_up_ - lam_lo_;
    result.z_ineq = sc.f.cwiseProduct(z_net_.head(mi)) / sc.c;
    result.z_bound = z_net_.tail(n).cwiseQuotient(sc.d) / sc.c;
    copyMeasures(measures_, result);
    result.iterations = iterations;
    result.message.assign(message);
    if (result.x.allFinite() && result.y_eq.allFinite() && z_net_.allFinite()) {
      warm_x_ = result.x;
      warm_y_ = result.y_eq;
      warm_z_.head(mi) = result.z_ineq;
      warm_z_.tail(n) = result.z_bound;
    }
  }

  // The multipliers of the cold start, in the units of the equilibrated problem (rows of unit norm,
  // median curvature 1).
  static constexpr double kInitialMultiplier = 1.0;
  static constexpr double kWarmFloor = 1e-4;
  static constexpr double kWarmCentring = 1e-3;  // κ of recentreWarmStart()
  // A warm start has stalled when the largest relative KKT measure has not halved over the last
  // kStallWindow iterations.
  static constexpr int kStallWindow = 4;
  static constexpr double kStallRatio = 0.5;
  static constexpr double kMaxRegularizationBoost = 1e6;
  static constexpr double kCertificateMargin = 1.0;

  QpDimensions dims_{};
  int num_sides_{};
  bool have_previous_{false};
  double last_dx_scale_{};
  const Scaling* scaling_{};
  KktEvaluator<Problem> kkt_;
  KktMeasures measures_{};
  Eigen::VectorXd stationarity_;
  Eigen::VectorXd warm_x_, warm_y_, warm_z_;  // the warm point, original units
  Eigen::VectorXd x_, y_;
  Eigen::VectorXd lo_, up_, has_lo_, has_up_;  // (n_ineq + n) sides, 0 where absent
  Eigen::VectorXd s_lo_, s_up_, lam_lo_, lam_up_;
  Eigen::VectorXd cx_, dcx_, ds_lo_, ds_up_, dlam_lo_, dlam_up_, r_lo_, r_up_;
  Eigen::VectorXd d_, e_, z_net_;
  Eigen::VectorXd d_comp_up_, d_comp_lo_;
  Eigen::VectorXd prev_y_, prev_lam_up_, prev_lam_lo_, prev_v_, v_;
  Eigen::VectorXd px_, ax_, aty_, ctz_, tmp_n_, r_dual_, r_eq_, rx_, ry_, dx_;
  std::array<double, kStallWindow> merit_history_{};
  double r_dual_norm_{}, primal_norm_{}, gap_{}, objective_{};
  double rel_primal_{}, rel_dual_{}, rel_gap_{}, rel_complementarity_{};
};

}  // namespace stride::qp::detail
