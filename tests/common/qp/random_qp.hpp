// Seeded random QPs with a known feasible point, for the solver tests.
#pragma once

#include <Eigen/Dense>
#include <random>

#include "stride/qp/types.hpp"

namespace stride::qp::testing {

struct RandomQpOptions {
  int n{20};
  int n_eq{5};
  int n_ineq{15};
  double condition{1e2};  // condition number of P on its range
  int hessian_rank{-1};   // −1: full rank
  bool bounds{true};      // box bounds on x
  unsigned seed{1};
};

/// P = Q diag(λ) Qᵀ with λ log-spaced in [1, condition]; A, G Gaussian; b, l, u, bounds built
/// around a random point x_f, so the problem is feasible; when P is singular the box bounds keep it
/// bounded.
inline DenseQpProblem randomQp(const RandomQpOptions& o) {
  std::mt19937 rng(o.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto randn = [&](int r, int c) {
    Eigen::MatrixXd m(r, c);
    for (int j = 0; j < c; ++j)
      for (int i = 0; i < r; ++i) m(i, j) = gauss(rng);
    return m;
  };
  DenseQpProblem p(QpDimensions{o.n, o.n_eq, o.n_ineq});
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(randn(o.n, o.n));
  const Eigen::MatrixXd Q = qr.householderQ();
  Eigen::VectorXd eig(o.n);
  const int rank = o.hessian_rank < 0 ? o.n : o.hessian_rank;
  for (int i = 0; i < o.n; ++i) {
    eig[i] = i < rank ? std::pow(o.condition, rank > 1 ? double(i) / (rank - 1) : 0.0) : 0.0;
  }
  p.P = Q * eig.asDiagonal() * Q.transpose();
  p.P = 0.5 * (p.P + p.P.transpose()).eval();
  p.q = 10.0 * randn(o.n, 1);
  p.A = randn(o.n_eq, o.n);
  p.G = randn(o.n_ineq, o.n);
  const Eigen::VectorXd x_f = randn(o.n, 1);
  p.b = p.A * x_f;
  const Eigen::VectorXd g_f = p.G * x_f;
  for (int i = 0; i < o.n_ineq; ++i) {
    const int kind = static_cast<int>(4 * unit(rng));  // two-sided, upper, lower, tight two-sided
    const double lo = g_f[i] - unit(rng), up = g_f[i] + unit(rng);
    if (kind == 0 || kind == 3) {
      p.l[i] = lo;
      p.u[i] = kind == 3 ? g_f[i] + 1e-3 : up;
    } else if (kind == 1) {
      p.u[i] = up;
    } else {
      p.l[i] = lo;
    }
  }
  if (o.bounds) {
    for (int j = 0; j < o.n; ++j) {
      p.x_lower[j] = x_f[j] - 2.0 * unit(rng);
      p.x_upper[j] = x_f[j] + 2.0 * unit(rng);
    }
  }
  return p;
}

}  // namespace stride::qp::testing
