// Problem construction, conversion, validation and the KKT residuals shared by all solvers.
#include <Eigen/Cholesky>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "kkt.hpp"
#include "stride/qp/types.hpp"
#include "validation.hpp"

namespace stride::qp {

DenseQpProblem::DenseQpProblem(const QpDimensions& dims)
    : P(Eigen::MatrixXd::Zero(dims.n, dims.n)),
      q(Eigen::VectorXd::Zero(dims.n)),
      A(Eigen::MatrixXd::Zero(dims.n_eq, dims.n)),
      b(Eigen::VectorXd::Zero(dims.n_eq)),
      G(Eigen::MatrixXd::Zero(dims.n_ineq, dims.n)),
      l(Eigen::VectorXd::Constant(dims.n_ineq, -kInf)),
      u(Eigen::VectorXd::Constant(dims.n_ineq, kInf)),
      x_lower(Eigen::VectorXd::Constant(dims.n, -kInf)),
      x_upper(Eigen::VectorXd::Constant(dims.n, kInf)) {}

SparseQpProblem::SparseQpProblem(const QpDimensions& dims)
    : P(dims.n, dims.n),
      q(Eigen::VectorXd::Zero(dims.n)),
      A(dims.n_eq, dims.n),
      b(Eigen::VectorXd::Zero(dims.n_eq)),
      G(dims.n_ineq, dims.n),
      l(Eigen::VectorXd::Constant(dims.n_ineq, -kInf)),
      u(Eigen::VectorXd::Constant(dims.n_ineq, kInf)),
      x_lower(Eigen::VectorXd::Constant(dims.n, -kInf)),
      x_upper(Eigen::VectorXd::Constant(dims.n, kInf)) {}

namespace {
// keeps every entry that is not exactly zero (NaN included, so that validation still sees it)
Eigen::SparseMatrix<double> sparseOf(const Eigen::MatrixXd& m) {
  std::vector<Eigen::Triplet<double>> t;
  for (Eigen::Index c = 0; c < m.cols(); ++c) {
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
      if (m(r, c) != 0.0) t.emplace_back(static_cast<int>(r), static_cast<int>(c), m(r, c));
    }
  }
  Eigen::SparseMatrix<double> out(m.rows(), m.cols());
  out.setFromTriplets(t.begin(), t.end());
  out.makeCompressed();
  return out;
}
}  // namespace

SparseQpProblem toSparse(const DenseQpProblem& problem) {
  SparseQpProblem out;
  out.P = sparseOf(problem.P);
  out.A = sparseOf(problem.A);
  out.G = sparseOf(problem.G);
  out.q = problem.q;
  out.b = problem.b;
  out.l = problem.l;
  out.u = problem.u;
  out.x_lower = problem.x_lower;
  out.x_upper = problem.x_upper;
  return out;
}

DenseQpProblem toDense(const SparseQpProblem& problem) {
  DenseQpProblem out;
  out.P = Eigen::MatrixXd(problem.P);
  out.A = Eigen::MatrixXd(problem.A);
  out.G = Eigen::MatrixXd(problem.G);
  out.q = problem.q;
  out.b = problem.b;
  out.l = problem.l;
  out.u = problem.u;
  out.x_lower = problem.x_lower;
  out.x_upper = problem.x_upper;
  return out;
}

std::string_view toString(QpStatus status) {
  switch (status) {
    case QpStatus::kSolved:
      return "solved";
    case QpStatus::kMaxIterations:
      return "max_iterations";
    case QpStatus::kPrimalInfeasible:
      return "primal_infeasible";
    case QpStatus::kDualInfeasible:
      return "dual_infeasible";
    case QpStatus::kNumericalError:
      return "numerical_error";
    case QpStatus::kInvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

std::string_view toString(QpAlgorithm algorithm) {
  switch (algorithm) {
    case QpAlgorithm::kInteriorPoint:
      return "interior_point";
    case QpAlgorithm::kActiveSet:
      return "active_set";
  }
  return "unknown";
}

namespace {

ValidationReport fail(const std::string& message) { return {false, message}; }

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

// every entry of a dense matrix or sparse matrix must be finite
ValidationReport checkFinite(const char* name, const Eigen::MatrixXd& m) {
  if (m.allFinite()) return {};  // the vectorized common case; the scan below names the entry
  for (Eigen::Index c = 0; c < m.cols(); ++c) {
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
      if (!std::isfinite(m(r, c))) {
        return fail(std::string(name) + "(" + std::to_string(r) + ", " + std::to_string(c) +
                    ") = " + fmt(m(r, c)) + " is not finite");
      }
    }
  }
  return {};
}

ValidationReport checkFinite(const char* name, const Eigen::SparseMatrix<double>& m) {
  for (int c = 0; c < m.outerSize(); ++c) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(m, c); it; ++it) {
      if (!std::isfinite(it.value())) {
        return fail(std::string(name) + "(" + std::to_string(it.row()) + ", " +
                    std::to_string(it.col()) + ") = " + fmt(it.value()) + " is not finite");
      }
    }
  }
  return {};
}

ValidationReport checkFiniteVector(const char* name, const Eigen::VectorXd& v) {
  if (v.allFinite()) return {};
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      return fail(std::string(name) + "[" + std::to_string(i) + "] = " + fmt(v[i]) +
                  " is not finite");
    }
  }
  return {};
}

ValidationReport checkSize(const char* what, Eigen::Index actual, Eigen::Index expected,
                           const char* reference) {
  if (actual != expected) {
    return fail(std::string(what) + " is " + std::to_string(actual) + " but " + reference +
                " needs " + std::to_string(expected));
  }
  return {};
}

// bounds: no NaN, lower may be -inf but not +inf, and lower ≤ upper
ValidationReport checkBounds(const char* lname, const Eigen::VectorXd& lo, const char* uname,
                             const Eigen::VectorXd& up) {
  for (Eigen::Index i = 0; i < lo.size(); ++i) {
    if (std::isnan(lo[i]) || lo[i] == kInf) {
      return fail(std::string(lname) + "[" + std::to_string(i) + "] = " + fmt(lo[i]) +
                  " (a lower bound must be a number or -inf)");
    }
  }
  for (Eigen::Index i = 0; i < up.size(); ++i) {
    if (std::isnan(up[i]) || up[i] == -kInf) {
      return fail(std::string(uname) + "[" + std::to_string(i) + "] = " + fmt(up[i]) +
                  " (an upper bound must be a number or +inf)");
    }
  }
  if (lo.size() == up.size()) {
    for (Eigen::Index i = 0; i < lo.size(); ++i) {
      if (lo[i] > up[i]) {
        return fail(std::string(lname) + "[" + std::to_string(i) + "] = " + fmt(lo[i]) + " > " +
                    uname + "[" + std::to_string(i) + "] = " + fmt(up[i]));
      }
    }
  }
  return {};
}

template <class Problem>
ValidationReport checkShapes(const Problem& p) {
  const Eigen::Index n = p.q.size();
  const Eigen::Index n_eq = p.b.size();
  const Eigen::Index n_ineq = p.l.size();
  ValidationReport r;
  if (!(r = checkSize("P rows", p.P.rows(), n, "q size"))) return r;
  if (!(r = checkSize("P cols", p.P.cols(), n, "q size"))) return r;
  if (!(r = checkSize("A rows", p.A.rows(), n_eq, "b size"))) return r;
  if (n_eq > 0 || p.A.cols() != 0) {
    if (!(r = checkSize("A cols", p.A.cols(), n, "q size"))) return r;
  }
  if (!(r = checkSize("u size", p.u.size(), n_ineq, "l size"))) return r;
  if (!(r = checkSize("G rows", p.G.rows(), n_ineq, "l size"))) return r;
  if (n_ineq > 0 || p.G.cols() != 0) {
    if (!(r = checkSize("G cols", p.G.cols(), n, "q size"))) return r;
  }
  if (p.x_lower.size() != 0) {
    if (!(r = checkSize("x_lower size", p.x_lower.size(), n, "q size (or 0)"))) return r;
  }
  if (p.x_upper.size() != 0) {
    if (!(r = checkSize("x_upper size", p.x_upper.size(), n, "q size (or 0)"))) return r;
  }
  if (!(r = checkFinite("P", p.P))) return r;
  if (!(r = checkFiniteVector("q", p.q))) return r;
  if (!(r = checkFinite("A", p.A))) return r;
  if (!(r = checkFiniteVector("b", p.b))) return r;
  if (!(r = checkFinite("G", p.G))) return r;
  if (!(r = checkBounds("l", p.l, "u", p.u))) return r;
  if (p.x_lower.size() == n && p.x_upper.size() == n) {
    if (!(r = checkBounds("x_lower", p.x_lower, "x_upper", p.x_upper))) return r;
  } else {
    if (!(r = checkBounds("x_lower", p.x_lower, "x_upper", Eigen::VectorXd()))) return r;
    if (!(r = checkBounds("x_lower", Eigen::VectorXd(), "x_upper", p.x_upper))) return r;
  }
  return {};
}

double symmetryTolerance(double scale) { return 1e-9 * std::max(1.0, scale); }

// Sylvester's law of inertia: P + εI = Lᵀ... has a negative pivot iff P has an eigenvalue < -ε.
template <class Ldlt>
ValidationReport checkPivots(const Ldlt& ldlt, double scale) {
  const Eigen::VectorXd d = ldlt.vectorD();
  const double eps = 1e-9 * std::max(1.0, scale);
  for (Eigen::Index i = 0; i < d.size(); ++i) {
    if (!(d[i] > 0.0)) {
      return fail("P is not positive semidefinite (LDLT pivot " + fmt(d[i] - eps) + " at step " +
                  std::to_string(i) + " of P + " + fmt(eps) + " I)");
    }
  }
  return {};
}

}  // namespace

namespace detail {

ValidationReport checkPositiveSemidefinite(const Eigen::MatrixXd& P, Eigen::MatrixXd& workspace) {
  const Eigen::Index n = P.rows();
  if (n == 0) return {};
  const double eps = 1e-9 * std::max(1.0, P.cwiseAbs().maxCoeff());
  auto h = workspace.topLeftCorner(n, n);
  h.triangularView<Eigen::Lower>() = P;
  h.diagonal().array() += eps;
  const Eigen::Index column = Eigen::internal::llt_inplace<double, Eigen::Lower>::blocked(h);
  if (column < 0) return {};
  return fail("P is not positive semidefinite (Cholesky of P + eps I fails at column " +
              std::to_string(column) + ")");
}

ValidationReport checkShapesAndValues(const DenseQpProblem& p) {
  ValidationReport r = checkShapes(p);
  if (!r) return r;
  const Eigen::Index n = p.q.size();
  const double scale = n > 0 ? p.P.cwiseAbs().maxCoeff() : 0.0;
  for (Eigen::Index c = 0; c < n; ++c) {
    for (Eigen::Index row = c + 1; row < n; ++row) {
      if (std::abs(p.P(row, c) - p.P(c, row)) > symmetryTolerance(scale)) {
        return fail("P is not symmetric: P(" + std::to_string(row) + ", " + std::to_string(c) +
                    ") = " + fmt(p.P(row, c)) + " but P(" + std::to_string(c) + ", " +
                    std::to_string(row) + ") = " + fmt(p.P(c, row)));
      }
    }
  }
  return {};
}

ValidationReport checkShapesAndValues(const SparseQpProblem& p) { return checkShapes(p); }

}  // namespace detail

ValidationReport validate(const DenseQpProblem& p, bool check_convexity) {
  ValidationReport r = detail::checkShapesAndValues(p);
  if (!r) return r;
  const Eigen::Index n = p.q.size();
  if (check_convexity && n > 0) {
    const double scale = p.P.cwiseAbs().maxCoeff();
    const double eps = 1e-9 * std::max(1.0, scale);
    Eigen::LDLT<Eigen::MatrixXd> ldlt(p.P + eps * Eigen::MatrixXd::Identity(n, n));
    return checkPivots(ldlt, scale);
  }
  return {};
}

ValidationReport validate(const SparseQpProblem& p, bool check_convexity) {
  ValidationReport r = checkShapes(p);
  if (!r) return r;
  const Eigen::Index n = p.q.size();
  double scale = 0.0;
  for (int k = 0; k < p.P.nonZeros(); ++k) scale = std::max(scale, std::abs(p.P.valuePtr()[k]));
  const Eigen::SparseMatrix<double> asym = Eigen::SparseMatrix<double>(p.P.transpose()) - p.P;
  for (int c = 0; c < asym.outerSize(); ++c) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(asym, c); it; ++it) {
      if (std::abs(it.value()) > symmetryTolerance(scale)) {
        return fail("P is not symmetric: P(" + std::to_string(it.row()) + ", " +
                    std::to_string(it.col()) + ") = " + fmt(p.P.coeff(it.row(), it.col())) +
                    " but P(" + std::to_string(it.col()) + ", " + std::to_string(it.row()) +
                    ") = " + fmt(p.P.coeff(it.col(), it.row())));
      }
    }
  }
  if (check_convexity && n > 0) {
    const double eps = 1e-9 * std::max(1.0, scale);
    Eigen::SparseMatrix<double> shifted = p.P;
    for (Eigen::Index i = 0; i < n; ++i) shifted.coeffRef(i, i) += eps;
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(shifted);
    if (ldlt.info() != Eigen::Success) {
      return fail("P is not positive semidefinite (sparse LDLT of P + " + fmt(eps) + " I failed)");
    }
    return checkPivots(ldlt, scale);
  }
  return {};
}

namespace {

void defaultMultipliers(Eigen::Index n_eq, Eigen::Index n_ineq, Eigen::Index n, QpResult& r) {
  if (r.y_eq.size() != n_eq) r.y_eq = Eigen::VectorXd::Zero(n_eq);
  if (r.z_ineq.size() != n_ineq) r.z_ineq = Eigen::VectorXd::Zero(n_ineq);
  if (r.z_bound.size() != n) r.z_bound = Eigen::VectorXd::Zero(n);
}

// the measures of kkt.hpp at the point of r, with no scaling
template <class Problem>
void evaluateAtPoint(const Problem& p, QpResult& r) {
  defaultMultipliers(p.b.size(), p.l.size(), p.q.size(), r);
  const QpDimensions dims = p.dimensions();
  detail::Scaling identity;
  identity.setIdentity(p);
  detail::KktEvaluator<Problem> kkt;
  kkt.resize(dims);
  const Eigen::VectorXd Px = p.P * r.x;
  const Eigen::VectorXd Ax = p.A * r.x;
  const Eigen::VectorXd Gx = p.G * r.x;
  const Eigen::VectorXd Aty = p.A.transpose() * r.y_eq;
  const Eigen::VectorXd Gtz = p.G.transpose() * r.z_ineq;
  Eigen::VectorXd stationarity(dims.n);
  detail::copyMeasures(kkt.evaluate(p, identity, r.x, r.y_eq, r.z_ineq, r.z_bound, Px, Ax, Gx, Aty,
                                    Gtz, stationarity),
                       r);
}

}  // namespace

void evaluateKkt(const DenseQpProblem& p, QpResult& r) { evaluateAtPoint(p, r); }
void evaluateKkt(const SparseQpProblem& p, QpResult& r) { evaluateAtPoint(p, r); }

}  // namespace stride::qp
