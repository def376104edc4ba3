#include "sparse_ldl.hpp"

#include <cmath>

namespace stride::qp::detail {

void SparseLdl::analyze(int n, const std::vector<int>& col_ptr, const std::vector<int>& row_idx) {
  n_ = n;
  col_ptr_ = col_ptr;
  row_idx_ = row_idx;
  parent_.assign(n, -1);
  l_nz_.assign(n, 0);
  flag_.assign(n, -1);
  pattern_.assign(n, 0);
  d_.assign(n, 0.0);
  y_.assign(n, 0.0);
  // elimination tree and column counts of L: row k of L is the set of nodes reached by walking up
  // the tree from each i with K(i, k) ≠ 0, i < k
  for (int k = 0; k < n; ++k) {
    flag_[k] = k;
    for (int p = col_ptr[k]; p < col_ptr[k + 1]; ++p) {
      for (int i = row_idx[p]; i < k && flag_[i] != k; i = parent_[i]) {
        if (parent_[i] == -1) parent_[i] = k;
        ++l_nz_[i];
        flag_[i] = k;
      }
    }
  }
  l_ptr_.assign(n + 1, 0);
  for (int k = 0; k < n; ++k) l_ptr_[k + 1] = l_ptr_[k] + l_nz_[k];
  l_idx_.assign(l_ptr_[n], 0);
  l_val_.assign(l_ptr_[n], 0.0);
  // the row patterns of L in a topological order (Davis's ereach), stored once so that factor()
  // does not walk the tree
  row_ptr_.assign(n + 1, 0);
  row_pattern_.clear();
  row_pattern_.reserve(l_ptr_[n]);
  std::fill(flag_.begin(), flag_.end(), -1);
  for (int k = 0; k < n; ++k) {
    int top = n;
    flag_[k] = k;
    for (int p = col_ptr[k]; p < col_ptr[k + 1]; ++p) {
      int i = row_idx[p];
      int len = 0;
      for (; flag_[i] != k; i = parent_[i]) {
        pattern_[len++] = i;
        flag_[i] = k;
      }
      while (len > 0) pattern_[--top] = pattern_[--len];
    }
    for (; top < n; ++top) row_pattern_.push_back(pattern_[top]);
    row_ptr_[k + 1] = static_cast<int>(row_pattern_.size());
  }
}

bool SparseLdl::factor(const double* values, const double* expected_sign, double pivot_floor) {
  regularized_ = 0;
  for (int k = 0; k < n_; ++k) {
    // scatter column k of the upper triangle into y
    l_nz_[k] = 0;
    for (int p = col_ptr_[k]; p < col_ptr_[k + 1]; ++p) y_[row_idx_[p]] += values[p];
    // sparse triangular solve for row k of L (its pattern is known), and the pivot d_k
    double dk = y_[k];
    y_[k] = 0.0;
    for (int t = row_ptr_[k]; t < row_ptr_[k + 1]; ++t) {
      const int i = row_pattern_[t];
      const double yi = y_[i];
      y_[i] = 0.0;
      const int end = l_ptr_[i] + l_nz_[i];
      for (int p = l_ptr_[i]; p < end; ++p) y_[l_idx_[p]] -= l_val_[p] * yi;
      const double lki = yi / d_[i];
      dk -= lki * yi;
      l_idx_[end] = k;
      l_val_[end] = lki;
      ++l_nz_[i];
    }
    if (expected_sign != nullptr) {
      if (!(expected_sign[k] * dk > pivot_floor)) {
        if (std::isnan(dk)) return false;
        dk = expected_sign[k] * pivot_floor;
        ++regularized_;
      }
    } else if (dk == 0.0 || !std::isfinite(dk)) {
      d_[k] = dk;
      return false;
    }
    d_[k] = dk;
  }
  return true;
}

double SparseLdl::factorFlops() const {
  double flops = 0.0;
  for (int j = 0; j < n_; ++j) {
    const double c = l_ptr_[j + 1] - l_ptr_[j];
    flops += c * (c + 2.0);
  }
  return flops;
}

void SparseLdl::solveInPlace(double* x) const {
  for (int j = 0; j < n_; ++j) {
    const double xj = x[j];
    for (int p = l_ptr_[j]; p < l_ptr_[j + 1]; ++p) x[l_idx_[p]] -= l_val_[p] * xj;
  }
  for (int j = 0; j < n_; ++j) x[j] /= d_[j];
  for (int j = n_ - 1; j >= 0; --j) {
    double xj = x[j];
    for (int p = l_ptr_[j]; p < l_ptr_[j + 1]; ++p) xj -= l_val_[p] * x[l_idx_[p]];
    x[j] = xj;
  }
}

void SparseLdl::multiply(const double* values, const double* x, double* y) const {
  for (int j = 0; j < n_; ++j) y[j] = 0.0;
  for (int c = 0; c < n_; ++c) {
    for (int p = col_ptr_[c]; p < col_ptr_[c + 1]; ++p) {
      const int r = row_idx_[p];
      y[r] += values[p] * x[c];
      if (r != c) y[c] += values[p] * x[r];
    }
  }
}

}  // namespace stride::qp::detail
