// Entry-wise loops over the two matrix types of the problems (dense column-major, compressed sparse
// column), so that the scaling and the KKT measures are written once for both.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>

namespace stride::qp::detail {

/// f(row, col, value) for every stored nonzero of a compressed sparse matrix.
template <class F>
void forEachEntry(const Eigen::SparseMatrix<double>& m, F&& f) {
  const int* outer = m.outerIndexPtr();
  const int* inner = m.innerIndexPtr();
  const double* value = m.valuePtr();
  for (int j = 0; j < m.outerSize(); ++j) {
    for (int k = outer[j]; k < outer[j + 1]; ++k) f(inner[k], j, value[k]);
  }
}

/// f(row, col, value) for every nonzero of a dense matrix.
template <class F>
void forEachEntry(const Eigen::MatrixXd& m, F&& f) {
  const Eigen::Index rows = m.rows();
  const double* value = m.data();
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    for (Eigen::Index i = 0; i < rows; ++i) {
      const double v = value[j * rows + i];
      if (v != 0.0) f(static_cast<int>(i), static_cast<int>(j), v);
    }
  }
}

/// out(row, col) = factor(row, col) · in(row, col) for every stored entry; out has in's pattern.
template <class F>
void scaleEntries(const Eigen::SparseMatrix<double>& in, Eigen::SparseMatrix<double>& out,
                  F&& factor) {
  const int* outer = in.outerIndexPtr();
  const int* inner = in.innerIndexPtr();
  const double* value = in.valuePtr();
  double* scaled = out.valuePtr();
  for (int j = 0; j < in.outerSize(); ++j) {
    for (int k = outer[j]; k < outer[j + 1]; ++k) scaled[k] = factor(inner[k], j) * value[k];
  }
}

template <class F>
void scaleEntries(const Eigen::MatrixXd& in, Eigen::MatrixXd& out, F&& factor) {
  const Eigen::Index rows = in.rows();
  const double* value = in.data();
  double* scaled = out.data();
  for (Eigen::Index j = 0; j < in.cols(); ++j) {
    for (Eigen::Index i = 0; i < rows; ++i) {
      const double v = value[j * rows + i];
      scaled[j * rows + i] = v != 0.0 ? factor(static_cast<int>(i), static_cast<int>(j)) * v : 0.0;
    }
  }
}

// The absolute-value products of the KKT measures and the scaling, for both matrix types (the
// dense ones column by column, vectorized).

/// out_i = max_j |M_ij|
inline void rowAbsMax(const Eigen::SparseMatrix<double>& m, Eigen::VectorXd& out) {
  out.setZero();
  forEachEntry(m, [&](int i, int, double v) { out[i] = std::max(out[i], std::abs(v)); });
}
inline void rowAbsMax(const Eigen::MatrixXd& m, Eigen::VectorXd& out) {
  out.setZero();
  for (Eigen::Index j = 0; j < m.cols(); ++j) out = out.cwiseMax(m.col(j).cwiseAbs());
}

/// out_i = Σ_j |M_ij| |x_j|
template <class X>
void absProduct(const Eigen::SparseMatrix<double>& m, const X& x, Eigen::VectorXd& out) {
  out.setZero();
  forEachEntry(m, [&](int i, int j, double v) { out[i] += std::abs(v * x[j]); });
}
template <class X>
void absProduct(const Eigen::MatrixXd& m, const X& x, Eigen::VectorXd& out) {
  out.setZero();
  for (Eigen::Index j = 0; j < m.cols(); ++j) out += std::abs(x[j]) * m.col(j).cwiseAbs();
}

/// out_i = Σ_j |M_ij| |x_j| and out_t_j = Σ_i |M_ij| |y_i|, in one pass over M
template <class X, class Y>
void absProducts(const Eigen::SparseMatrix<double>& m, const X& x, const Y& y, Eigen::VectorXd& out,
                 Eigen::VectorXd& out_t) {
  out.setZero();
  out_t.setZero();
  forEachEntry(m, [&](int i, int j, double v) {
    const double a = std::abs(v);
    out[i] += a * std::abs(x[j]);
    out_t[j] += a * std::abs(y[i]);
  });
}
template <class X, class Y>
void absProducts(const Eigen::MatrixXd& m, const X& x, const Y& y, Eigen::VectorXd& out,
                 Eigen::VectorXd& out_t) {
  out.setZero();
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    out += std::abs(x[j]) * m.col(j).cwiseAbs();
    out_t[j] = m.rows() > 0 ? m.col(j).cwiseAbs().dot(y.cwiseAbs()) : 0.0;
  }
}

/// out_i = max_j |M_ij| w_j
inline void rowWeightedAbsMax(const Eigen::SparseMatrix<double>& m, const Eigen::VectorXd& w,
                              Eigen::VectorXd& out) {
  out.setZero();
  forEachEntry(m, [&](int i, int j, double v) { out[i] = std::max(out[i], std::abs(v) * w[j]); });
}
inline void rowWeightedAbsMax(const Eigen::MatrixXd& m, const Eigen::VectorXd& w,
                              Eigen::VectorXd& out) {
  out.setZero();
  for (Eigen::Index j = 0; j < m.cols(); ++j) out = out.cwiseMax(w[j] * m.col(j).cwiseAbs());
}

/// out = diag(row) · in · diag(col) · factor on in's pattern (col empty: all ones)
inline void scaleMatrix(const Eigen::SparseMatrix<double>& in, const Eigen::VectorXd& row,
                        const Eigen::VectorXd* col, double factor,
                        Eigen::SparseMatrix<double>& out) {
  if (col != nullptr) {
    scaleEntries(in, out, [&](int i, int j) { return factor * row[i] * (*col)[j]; });
  } else {
    scaleEntries(in, out, [&](int i, int) { return factor * row[i]; });
  }
}
inline void scaleMatrix(const Eigen::MatrixXd& in, const Eigen::VectorXd& row,
                        const Eigen::VectorXd* col, double factor, Eigen::MatrixXd& out) {
  for (Eigen::Index j = 0; j < in.cols(); ++j) {
    const double cj = col != nullptr ? factor * (*col)[j] : factor;
    out.col(j) = cj * row.cwiseProduct(in.col(j));
  }
}
/// out = factor · in
inline void scaleMatrix(const Eigen::SparseMatrix<double>& in, double factor,
                        Eigen::SparseMatrix<double>& out) {
  const double* value = in.valuePtr();
  double* scaled = out.valuePtr();
  for (Eigen::Index k = 0; k < in.nonZeros(); ++k) scaled[k] = factor * value[k];
}
inline void scaleMatrix(const Eigen::MatrixXd& in, double factor, Eigen::MatrixXd& out) {
  out = factor * in;
}

}  // namespace stride::qp::detail
