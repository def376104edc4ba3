// Dense path: the reduced KKT system by Schur complement. H = P + GᵀD_G G + D_b + ρI is factorized
// by Cholesky (H = LLᵀ), then S = A H⁻¹ Aᵀ + δI = VᵀV + δI with V = L⁻¹Aᵀ by a second Cholesky.
#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "interior_point.hpp"
#include "problem_products.hpp"
#include "scaling.hpp"
#include "stride/qp/solver.hpp"
#include "validation.hpp"

namespace stride::qp {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using VecRef = Eigen::Ref<VectorXd>;
using ConstVecRef = Eigen::Ref<const VectorXd>;

class DenseBackend : public detail::ProblemProducts<DenseQpProblem> {
 public:
  void resize(const QpDimensions& d) {
    h_.setZero(d.n, d.n);
    scaled_g_.setZero(d.n_ineq, d.n);
    v_.setZero(d.n, d.n_eq);
    s_.setZero(d.n_eq, d.n_eq);
    sqrt_d_.setZero(d.n_ineq);
    t_.setZero(d.n);
    w_.setZero(d.n_eq);
    d_ineq_.setZero(d.n_ineq);
    d_bound_.setZero(d.n);
    rhs_x_.setZero(d.n);
    rhs_y_.setZero(d.n_eq);
    res_x_.setZero(d.n);
    res_y_.setZero(d.n_eq);
    corr_x_.setZero(d.n);
    corr_y_.setZero(d.n_eq);
    gx_.setZero(d.n_ineq);
  }
  void bind(const DenseQpProblem& p) { p_ = &p; }

  // P ⪰ 0, with H's storage as the workspace
  ValidationReport checkConvexity() { return detail::checkPositiveSemidefinite(p_->P, h_); }

  bool factor(ConstVecRef d_ineq, ConstVecRef d_bound, double rho, double delta) {
    const Eigen::Index n = h_.rows(), me = s_.rows();
    d_ineq_ = d_ineq;
    d_bound_ = d_bound;
    h_.triangularView<Eigen::Lower>() = p_->P;
    if (d_ineq.size()) {
      sqrt_d_ = d_ineq.cwiseSqrt();
      scaled_g_.noalias() = sqrt_d_.asDiagonal() * p_->G;
      h_.selfadjointView<Eigen::Lower>().rankUpdate(scaled_g_.transpose());
    }
    h_.diagonal() += d_bound;
    h_.diagonal().array() += rho;
    if (n > 0 && Eigen::internal::llt_inplace<double, Eigen::Lower>::blocked(h_) >= 0) return false;
    if (me > 0) {
      v_ = p_->A.transpose();
      h_.triangularView<Eigen::Lower>().solveInPlace(v_);
      s_.setZero();
      s_.diagonal().setConstant(delta);
      s_.selfadjointView<Eigen::Lower>().rankUpdate(v_.transpose());
      if (Eigen::internal::llt_inplace<double, Eigen::Lower>::blocked(s_) >= 0) return false;
    }
    return true;
  }

  // Solves [H Aᵀ; A 0][dx; dy] = [rx; ry] (H = P + GᵀD_G G + D_b) with the factorization of the
  // regularized matrix, refined against the unregularized one while the residual keeps shrinking.
  void solve(VecRef rx, VecRef ry) {
    rhs_x_ = rx;
    rhs_y_ = ry;
    const double rhs_norm = std::max(infNorm(rhs_x_), infNorm(rhs_y_));
    solveFactored(rx, ry);
    double previous = kInf;
    for (int step = 0;; ++step) {
      residual(rx, ry);
      const double norm = std::max(infNorm(res_x_), infNorm(res_y_));
      if (norm > kRefinementProgress * previous) {
        rx -= corr_x_;
        ry -= corr_y_;
        break;
      }
      if (norm <= kRefinementTolerance * rhs_norm || step == kMaxRefinementSteps) break;
      previous = norm;
      corr_x_ = res_x_;
      corr_y_ = res_y_;
      solveFactored(corr_x_, corr_y_);
      rx += corr_x_;
      ry += corr_y_;
    }
  }

 private:
  static constexpr double kRefinementTolerance = 1e-13;
  static constexpr int kMaxRefinementSteps = 5;
  static constexpr double kRefinementProgress = 0.5;

  static double infNorm(const VectorXd& v) { return v.size() ? v.lpNorm<Eigen::Infinity>() : 0.0; }

  // [H Aᵀ; A −δI][dx; dy] = [rx; ry]:  S dy = A H⁻¹ rx − ry,  dx = H⁻¹(rx − Aᵀdy)
  void solveFactored(VecRef rx, VecRef ry) {
    t_ = rx;
    h_.triangularView<Eigen::Lower>().solveInPlace(t_);
    if (s_.rows() > 0) {
      w_.noalias() = v_.transpose() * t_;
      w_ -= ry;
      s_.triangularView<Eigen::Lower>().solveInPlace(w_);
      s_.triangularView<Eigen::Lower>().transpose().solveInPlace(w_);
      ry = w_;
      t_.noalias() -= v_ * w_;
    }
    h_.triangularView<Eigen::Lower>().transpose().solveInPlace(t_);
    rx = t_;
  }

  // res = rhs − K [dx; dy] with the unregularized K
  void residual(ConstVecRef dx, ConstVecRef dy) {
    res_x_.noalias() = p_->P * dx;
    if (d_ineq_.size()) {
      gx_.noalias() = p_->G * dx;
      gx_.array() *= d_ineq_.array();
      res_x_.noalias() += p_->G.transpose() * gx_;
    }
    res_x_.array() += d_bound_.array() * dx.array();
    if (dy.size()) res_x_.noalias() += p_->A.transpose() * dy;
    res_x_ = rhs_x_ - res_x_;
    if (dy.size()) {
      res_y_.noalias() = p_->A * dx;
      res_y_ = rhs_y_ - res_y_;
    }
  }

  MatrixXd h_, scaled_g_, v_, s_;
  VectorXd sqrt_d_, t_, w_;
  VectorXd d_ineq_, d_bound_, rhs_x_, rhs_y_, res_x_, res_y_, corr_x_, corr_y_, gx_;
};

// The nonzero pattern of a dense problem as a SparseQpProblem whose values are gathered each solve.
class SparseShadow {
 public:
  // true when every nonzero of p lies in the current pattern (the values are then gathered)
  bool gather(const DenseQpProblem& p) {
    if (!covers(p.P, mask_p_) || !covers(p.A, mask_a_) || !covers(p.G, mask_g_)) return false;
    copyValues(p.P, shadow_.P);
    copyValues(p.A, shadow_.A);
    copyValues(p.G, shadow_.G);
    shadow_.q = p.q;
    shadow_.b = p.b;
    shadow_.l = p.l;
    shadow_.u = p.u;
    shadow_.x_lower = p.x_lower;
    shadow_.x_upper = p.x_upper;
    return true;
  }
  // a new pattern: the union of the old one and the nonzeros of p (allocates)
  void grow(const DenseQpProblem& p) {
    if (mask_p_.size() != static_cast<std::size_t>(p.P.size()) ||
        mask_a_.size() != static_cast<std::size_t>(p.A.size()) ||
        mask_g_.size() != static_cast<std::size_t>(p.G.size())) {
      mask_p_.assign(p.P.size(), 0);
      mask_a_.assign(p.A.size(), 0);
      mask_g_.assign(p.G.size(), 0);
    }
    shadow_.P = build(p.P, mask_p_, true);
    shadow_.A = build(p.A, mask_a_, false);
    shadow_.G = build(p.G, mask_g_, false);
    (void)gather(p);
    needs_setup_ = true;
  }
  SparseQpProblem& problem() { return shadow_; }
  bool takeSetupFlag() {
    const bool f = needs_setup_;
    needs_setup_ = false;
    return f;
  }

 private:
  static bool covers(const MatrixXd& m, const std::vector<char>& mask) {
    if (mask.size() != static_cast<std::size_t>(m.size())) return false;
    const double* v = m.data();
    for (Eigen::Index i = 0; i < m.size(); ++i) {
      if (v[i] != 0.0 && !mask[i]) return false;
    }
    return true;
  }
  // the pattern (column-major, rows sorted) of mask ∪ nonzeros; P gets its diagonal and symmetry
  static Eigen::SparseMatrix<double> build(const MatrixXd& m, std::vector<char>& mask,
                                           bool square) {
    const double* v = m.data();
    for (Eigen::Index i = 0; i < m.size(); ++i) {
      if (v[i] != 0.0) mask[i] = 1;
    }
    if (square) {
      for (Eigen::Index c = 0; c < m.cols(); ++c) {
        for (Eigen::Index r = 0; r < m.rows(); ++r) {
          if (mask[c * m.rows() + r]) mask[r * m.rows() + c] = 1;
        }
      }
    }
    std::vector<Eigen::Triplet<double>> t;
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      for (Eigen::Index r = 0; r < m.rows(); ++r) {
        if (mask[c * m.rows() + r]) t.emplace_back(static_cast<int>(r), static_cast<int>(c), 1.0);
      }
    }
    Eigen::SparseMatrix<double> out(m.rows(), m.cols());
    out.setFromTriplets(t.begin(), t.end());
    out.makeCompressed();
    return out;
  }
  static void copyValues(const MatrixXd& m, Eigen::SparseMatrix<double>& s) {
    double* val = s.valuePtr();
    const int* outer = s.outerIndexPtr();
    const int* inner = s.innerIndexPtr();
    for (int c = 0; c < s.outerSize(); ++c) {
      for (int k = outer[c]; k < outer[c + 1]; ++k) val[k] = m(inner[k], c);
    }
  }

  SparseQpProblem shadow_;
  std::vector<char> mask_p_, mask_a_, mask_g_;
  bool needs_setup_{true};
};

bool preferSparse(const DenseQpProblem& p) {
  const auto count = [](const MatrixXd& m) { return (m.array() != 0.0).count(); };
  const double total = static_cast<double>(p.P.size() + p.A.size() + p.G.size());
  return total > 0.0 && static_cast<double>(count(p.P) + count(p.A) + count(p.G)) < 0.5 * total;
}

}  // namespace

struct DenseQpSolver::Impl {
  QpSettings settings;
  QpDimensions dims;
  DenseBackend backend;
  detail::InteriorPoint<DenseBackend> ipm;
  detail::Equilibration<DenseQpProblem> equilibration;
  DenseQpProblem scaled;  // the problem after equilibration
  QpResult result;
  // the sparse-LDLᵀ route (DenseFactorization::kSparseLdl, or kAuto on a sparse problem)
  bool use_sparse{false};
  bool route_decided{false};
  SparseShadow shadow;
  SparseQpSolver sparse;

  void resize(const QpDimensions& d) {
    dims = d;
    backend.resize(d);
    ipm.resize(d);
    equilibration.resize(d);
    scaled = DenseQpProblem(d);
    result.x.setZero(d.n);
    result.y_eq.setZero(d.n_eq);
    result.z_ineq.setZero(d.n_ineq);
    result.z_bound.setZero(d.n);
    result.message.reserve(256);
  }
};

DenseQpSolver::DenseQpSolver(const QpDimensions& dims, const QpSettings& settings)
    : impl_(std::make_unique<Impl>()) {
  impl_->settings = settings;
  impl_->resize(dims);
}
DenseQpSolver::~DenseQpSolver() = default;
DenseQpSolver::DenseQpSolver(DenseQpSolver&&) noexcept = default;
DenseQpSolver& DenseQpSolver::operator=(DenseQpSolver&&) noexcept = default;

QpStatus DenseQpSolver::solve(const DenseQpProblem& problem) {
  const auto start = std::chrono::steady_clock::now();
  Impl& s = *impl_;
  QpResult& r = s.result;
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const ValidationReport report = detail::checkShapesAndValues(problem);
  if (!report) {
    r.status = QpStatus::kInvalidInput;
    r.message = report.message;
    r.iterations = 0;
    r.solve_time_s = elapsed();
    return r.status;
  }
  if (!(problem.dimensions() == s.dims)) {
    s.resize(problem.dimensions());
    s.route_decided = false;
  }
  if (!s.route_decided) {
    s.use_sparse =
        s.settings.dense_factorization == DenseFactorization::kSparseLdl ||
        (s.settings.dense_factorization == DenseFactorization::kAuto && preferSparse(problem));
    s.route_decided = true;
  }
  if (s.use_sparse) {
    if (!s.shadow.gather(problem)) s.shadow.grow(problem);
    if (s.shadow.takeSetupFlag()) s.sparse.setup(s.shadow.problem());
    s.sparse.settings() = s.settings;
    (void)s.sparse.solve(s.shadow.problem());
    r = s.sparse.result();  // same sizes: no allocation (message has capacity reserved)
    r.solve_time_s = elapsed();
    return r.status;
  }
  s.backend.bind(problem);
  if (s.settings.check_convexity) {
    const ValidationReport convex = s.backend.checkConvexity();
    if (!convex) {
      r.status = QpStatus::kInvalidInput;
      r.message = convex.message;
      r.iterations = 0;
      r.solve_time_s = elapsed();
      return r.status;
    }
  }
  s.equilibration.compute(problem, s.settings.equilibrate, s.settings.ruiz_passes, s.scaled);
  s.backend.bind(s.scaled);
  s.ipm.run(s.backend, s.scaled, s.equilibration.scaling(), s.settings, r);
  r.solve_time_s = elapsed();
  return r.status;
}

void DenseQpSolver::setWarmStart(const Eigen::VectorXd& x, const Eigen::VectorXd& y_eq,
                                 const Eigen::VectorXd& z_ineq, const Eigen::VectorXd& z_bound) {
  impl_->ipm.setWarmStart(x, y_eq, z_ineq, z_bound);
  impl_->sparse.setWarmStart(x, y_eq, z_ineq, z_bound);
}
const QpResult& DenseQpSolver::result() const { return impl_->result; }
const QpSettings& DenseQpSolver::settings() const { return impl_->settings; }
QpSettings& DenseQpSolver::settings() { return impl_->settings; }
const QpDimensions& DenseQpSolver::dimensions() const { return impl_->dims; }

QpResult solveQp(const DenseQpProblem& problem, const QpSettings& settings) {
  DenseQpSolver solver(problem.dimensions(), settings);
  (void)solver.solve(problem);
  return solver.result();
}

}  // namespace stride::qp
