// Entry-wise loops over the two matrix types of the problems (dense column-major, compressed sparse
// column), so that the scaling and the KKT measures are written once for both.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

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

}  // namespace stride::qp::detail
