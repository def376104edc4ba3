// Sparse LDLᵀ factorization of a symmetric matrix given by its upper triangle (column-major),
// without pivoting: the up-looking algorithm driven by the elimination tree (Davis, "Direct Methods
// for Sparse Linear Systems", SIAM 2006, ch. 4). The pattern is analyzed once; factor() then
// allocates nothing. Meant for quasi-definite KKT matrices, which have an LDLᵀ in any symmetric
// order, so the fill-reducing order can be chosen once from the pattern alone.
#pragma once

#include <vector>

namespace stride::qp::detail {

class SparseLdl {
 public:
  /// col_ptr (n+1) and row_idx (nnz): the upper triangle, rows sorted within each column, with
  /// every diagonal entry present.
  void analyze(int n, const std::vector<int>& col_ptr, const std::vector<int>& row_idx);

  /// Numeric factorization with values aligned to row_idx. With `expected_sign` (n entries of ±1),
  /// a pivot of the wrong sign or smaller than pivot_floor in magnitude is replaced by
  /// expected_sign·pivot_floor and counted in regularized_pivots(); without it, a zero pivot fails.
  bool factor(const double* values, const double* expected_sign = nullptr,
              double pivot_floor = 0.0);

  /// x ← (LDLᵀ)⁻¹ x.
  void solveInPlace(double* x) const;

  /// y = K x for the analyzed pattern with the given values (symmetric product from the upper
  /// part).
  void multiply(const double* values, const double* x, double* y) const;

  [[nodiscard]] const std::vector<double>& pivots() const { return d_; }
  [[nodiscard]] int regularizedPivots() const { return regularized_; }
  [[nodiscard]] int size() const { return n_; }
  [[nodiscard]] int nonZerosL() const { return l_ptr_.empty() ? 0 : l_ptr_.back(); }
  /// Floating-point operations of one factor() (a multiply-add counts 2): column j of L with c_j
  /// entries costs c_j(c_j − 1) in the updates of later rows plus 3c_j for its own entries and
  /// pivot, so Σ c_j(c_j + 2). Known after analyze().
  [[nodiscard]] double factorFlops() const;

 private:
  int n_{};
  int regularized_{};
  std::vector<int> col_ptr_, row_idx_;
  std::vector<int> parent_, l_nz_, flag_, pattern_, l_ptr_, l_idx_, row_ptr_, row_pattern_;
  std::vector<double> l_val_, d_, y_;
};

}  // namespace stride::qp::detail
