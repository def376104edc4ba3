// Sparse path: the reduced KKT matrix K = [P + GᵀD_G G + D_b + ρI, Aᵀ; A, −δI] lives on a pattern
// fixed at setup. The pattern is ordered once by AMD, each iteration writes the values through
// precomputed slot maps and refactorizes with a sparse LDLᵀ, and each solve is refined once
// against K (iterative refinement repairs the effect of any regularized pivot).
#include <Eigen/OrderingMethods>
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "interior_point.hpp"
#include "problem_products.hpp"
#include "riccati.hpp"
#include "scaling.hpp"
#include "sparse_ldl.hpp"
#include "stride/qp/solver.hpp"
#include "validation.hpp"

namespace stride::qp {
namespace {

using Eigen::VectorXd;
using SpMat = Eigen::SparseMatrix<double>;
using VecRef = Eigen::Ref<VectorXd>;
using ConstVecRef = Eigen::Ref<const VectorXd>;

// the pattern of a compressed column-major matrix, for "same structure" checks
struct Pattern {
  int rows{}, cols{};
  std::vector<int> outer, inner;
  void assign(const SpMat& m) {
    rows = static_cast<int>(m.rows());
    cols = static_cast<int>(m.cols());
    outer.assign(m.outerIndexPtr(), m.outerIndexPtr() + m.outerSize() + 1);
    inner.assign(m.innerIndexPtr(), m.innerIndexPtr() + m.nonZeros());
  }
  bool matches(const SpMat& m) const {
    if (m.rows() != rows || m.cols() != cols || !m.isCompressed()) return false;
    if (static_cast<std::size_t>(m.nonZeros()) != inner.size()) return false;
    // std::equal, not memcmp: an empty pattern may have null data pointers
    return std::equal(outer.begin(), outer.end(), m.outerIndexPtr()) &&
           std::equal(inner.begin(), inner.end(), m.innerIndexPtr());
  }
};

// How the reduced KKT matrix is ordered before its LDLᵀ. Measured on the MPC problems in docs/qp.md
// ("MPC factorization and warm start"); STRIDE_QP_KKT_ORDER=amd|stagewise overrides the default at
// setup, for the benchmarks.
enum class KktOrdering : std::uint8_t {
  kAmd,        // approximate minimum degree of the whole pattern (Eigen's AMDOrdering)
  kStageWise,  // the variables in their own order, each equality row after its last variable
};

constexpr KktOrdering kDefaultKktOrdering = KktOrdering::kAmd;

const char* toString(KktOrdering ordering) {
  switch (ordering) {
    case KktOrdering::kAmd:
      return "AMD";
    case KktOrdering::kStageWise:
      return "stage-wise";
  }
  return "unknown";
}

KktOrdering kktOrderingFromEnvironment() {
  const char* value = std::getenv("STRIDE_QP_KKT_ORDER");
  if (value != nullptr && std::strcmp(value, "stagewise") == 0) return KktOrdering::kStageWise;
  if (value != nullptr && std::strcmp(value, "amd") == 0) return KktOrdering::kAmd;
  return kDefaultKktOrdering;
}

// A variable "reaches back" to the lowest-indexed variable it is coupled with (through P, a row
// of G or a row of A). In a stage-wise problem most variables reach back about one stage; the few
// that reach much further (the MPC's δc, coupled to every stage after the touchdown) are the arrow.
constexpr int kArrowReachFactor = 4;

// The stage-wise order of the KKT unknowns [x; y]: the variables that are not arrow variables in
// their own order, each equality row placed right after the last of them it touches, then the
// arrow variables, then the rows that touch only arrow variables. For the MPC's order [u_0, x_1,
// …, x_N, δc] this makes K block-banded (bandwidth about one stage) with a border of the δc
// columns, the structure a Riccati recursion exploits; the LDLᵀ then fills only inside the band and
// the border.
std::vector<int> stageWiseOrder(const SparseQpProblem& p,
                                const std::vector<std::pair<int, int>>& entries) {
  const int n = static_cast<int>(p.q.size()), me = static_cast<int>(p.b.size());
  std::vector<int> lowest(n), row_lowest(me, n);
  for (int j = 0; j < n; ++j) lowest[j] = j;
  for (int c = 0; c < n; ++c) {
    for (int k = p.A.outerIndexPtr()[c]; k < p.A.outerIndexPtr()[c + 1]; ++k) {
      int& low = row_lowest[p.A.innerIndexPtr()[k]];
      low = std::min(low, c);
    }
  }
  for (const auto& [r, c] : entries) {
    if (r >= n) continue;  // the diagonal of the equality block
    if (c < n) {
      lowest[c] = std::min(lowest[c], r);  // P or a G row pair, r ≤ c
    } else {
      lowest[r] = std::min(lowest[r], row_lowest[c - n]);  // A(c − n, r)
    }
  }
  std::vector<int> reach(n);
  for (int j = 0; j < n; ++j) reach[j] = j - lowest[j];
  std::vector<int> sorted = reach;
  std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
  const int typical = n > 0 ? std::max(sorted[n / 2], 1) : 1;
  std::vector<char> arrow(n);
  for (int j = 0; j < n; ++j) arrow[j] = reach[j] > kArrowReachFactor * typical ? 1 : 0;
  // each row's last non-arrow variable (−1: the row touches arrow variables only)
  std::vector<int> row_last(me, -1);
  for (int c = 0; c < n; ++c) {
    if (arrow[c]) continue;
    for (int k = p.A.outerIndexPtr()[c]; k < p.A.outerIndexPtr()[c + 1]; ++k) {
      int& last = row_last[p.A.innerIndexPtr()[k]];
      last = std::max(last, c);
    }
  }
  std::vector<std::vector<int>> rows_after(n);
  std::vector<int> arrow_rows;
  for (int i = 0; i < me; ++i) {
    if (row_last[i] >= 0)
      rows_after[row_last[i]].push_back(i);
    else
      arrow_rows.push_back(i);
  }
  std::vector<int> new_to_old;
  new_to_old.reserve(n + me);
  for (int j = 0; j < n; ++j) {
    if (arrow[j]) continue;
    new_to_old.push_back(j);
    for (int i : rows_after[j]) new_to_old.push_back(n + i);
  }
  for (int j = 0; j < n; ++j) {
    if (arrow[j]) new_to_old.push_back(j);
  }
  for (int i : arrow_rows) new_to_old.push_back(n + i);
  return new_to_old;
}

class SparseBackend : public detail::ProblemProducts<SparseQpProblem> {
 public:
  void setup(const SparseQpProblem& p) {
    n_ = static_cast<int>(p.q.size());
    me_ = static_cast<int>(p.b.size());
    mi_ = static_cast<int>(p.l.size());
    const int N = n_ + me_;
    pattern_p_.assign(p.P);
    pattern_a_.assign(p.A);
    pattern_g_.assign(p.G);

    // upper-triangle entries (row ≤ col) of K in the original order
    std::vector<std::pair<int, int>> entries;
    for (int c = 0; c < n_; ++c) {
      for (int k = p.P.outerIndexPtr()[c]; k < p.P.outerIndexPtr()[c + 1]; ++k) {
        const int r = p.P.innerIndexPtr()[k];
        if (r <= c) entries.emplace_back(r, c);
      }
    }
    for (int j = 0; j < N; ++j) entries.emplace_back(j, j);
    // rows of G as lists of (column, value index), columns increasing
    std::vector<std::vector<std::pair<int, int>>> g_rows(mi_);
    for (int c = 0; c < n_; ++c) {
      for (int k = p.G.outerIndexPtr()[c]; k < p.G.outerIndexPtr()[c + 1]; ++k) {
        g_rows[p.G.innerIndexPtr()[k]].emplace_back(c, k);
      }
    }
    for (int i = 0; i < mi_; ++i) {
      for (std::size_t a = 0; a < g_rows[i].size(); ++a) {
        for (std::size_t b = a; b < g_rows[i].size(); ++b) {
          entries.emplace_back(g_rows[i][a].first, g_rows[i][b].first);
        }
      }
    }
    for (int c = 0; c < n_; ++c) {
      for (int k = p.A.outerIndexPtr()[c]; k < p.A.outerIndexPtr()[c + 1]; ++k) {
        entries.emplace_back(c, n_ + p.A.innerIndexPtr()[k]);
      }
    }

    // fill-reducing order of the symmetric pattern
    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(2 * entries.size());
    for (const auto& [r, c] : entries) {
      triplets.emplace_back(r, c, 1.0);
      if (r != c) triplets.emplace_back(c, r, 1.0);
    }
    ordering_ = kktOrderingFromEnvironment();
    new_index_.assign(N, 0);
    if (ordering_ == KktOrdering::kStageWise) {
      const std::vector<int> new_to_old = stageWiseOrder(p, entries);
      for (int k = 0; k < N; ++k) new_index_[new_to_old[k]] = k;
    } else {
      SpMat full(N, N);
      full.setFromTriplets(triplets.begin(), triplets.end());
      Eigen::AMDOrdering<int> amd;
      Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> new_to_old;
      amd(full, new_to_old);
      for (int k = 0; k < N; ++k) new_index_[new_to_old.indices()[k]] = k;
    }
    sign_.assign(N, 1.0);
    for (int j = n_; j < N; ++j) sign_[new_index_[j]] = -1.0;

    // compressed upper triangle of the permuted K, and the slot of every contribution
    const auto permuted = [&](int r, int c) {
      int pr = new_index_[r], pc = new_index_[c];
      if (pr > pc) std::swap(pr, pc);
      return std::pair<int, int>(pc, pr);  // (column, row) sorts column-major
    };
    std::vector<std::pair<int, int>> keys;
    keys.reserve(entries.size());
    for (const auto& [r, c] : entries) keys.push_back(permuted(r, c));
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    std::vector<int> col_ptr(N + 1, 0), row_idx(keys.size());
    for (std::size_t k = 0; k < keys.size(); ++k) {
      ++col_ptr[keys[k].first + 1];
      row_idx[k] = keys[k].second;
    }
    for (int c = 0; c < N; ++c) col_ptr[c + 1] += col_ptr[c];
    const auto slot = [&](int r, int c) {
      const auto key = permuted(r, c);
      return static_cast<int>(std::lower_bound(keys.begin(), keys.end(), key) - keys.begin());
    };
    slot_p_.assign(p.P.nonZeros(), -1);
    for (int c = 0; c < n_; ++c) {
      for (int k = p.P.outerIndexPtr()[c]; k < p.P.outerIndexPtr()[c + 1]; ++k) {
        const int r = p.P.innerIndexPtr()[k];
        if (r <= c) slot_p_[k] = slot(r, c);
      }
    }
    slot_diag_.resize(N);
    for (int j = 0; j < N; ++j) slot_diag_[j] = slot(j, j);
    pair_slot_.clear();
    pair_row_.clear();
    pair_a_.clear();
    pair_b_.clear();
    for (int i = 0; i < mi_; ++i) {
      for (std::size_t a = 0; a < g_rows[i].size(); ++a) {
        for (std::size_t b = a; b < g_rows[i].size(); ++b) {
          pair_slot_.push_back(slot(g_rows[i][a].first, g_rows[i][b].first));
          pair_row_.push_back(i);
          pair_a_.push_back(g_rows[i][a].second);
          pair_b_.push_back(g_rows[i][b].second);
        }
      }
    }
    pair_coef_.assign(pair_slot_.size(), 0.0);
    slot_a_.resize(p.A.nonZeros());
    for (int c = 0; c < n_; ++c) {
      for (int k = p.A.outerIndexPtr()[c]; k < p.A.outerIndexPtr()[c + 1]; ++k) {
        slot_a_[k] = slot(c, n_ + p.A.innerIndexPtr()[k]);
      }
    }
    values_.assign(keys.size(), 0.0);
    ldl_.analyze(N, col_ptr, row_idx);
    if (detail::traceEnabled()) {
      std::fprintf(stderr,
                   "sparse KKT: %d x %d, %s order, nnz(upper K) = %zu, nnz(L) = %d, "
                   "factorization %.0f flops\n",
                   N, N, toString(ordering_), keys.size(), ldl_.nonZerosL(), ldl_.factorFlops());
    }
    rhs_.assign(N, 0.0);
    sol_.assign(N, 0.0);
    res_.assign(N, 0.0);
    corr_.assign(N, 0.0);

    // convexity check: LDLᵀ of P + εI on P's own (AMD-ordered) pattern
    setupConvexityCheck(p);
  }

  bool matches(const SparseQpProblem& p) const {
    return p.q.size() == n_ && p.b.size() == me_ && p.l.size() == mi_ && pattern_p_.matches(p.P) &&
           pattern_a_.matches(p.A) && pattern_g_.matches(p.G);
  }

  // the problem whose P is checked (symmetry, convexity) before the solve
  void bindForChecks(const SparseQpProblem& p) { p_ = &p; }

  // the problem that is solved (the equilibrated copy)
  void bind(const SparseQpProblem& p) {
    p_ = &p;
    const double* g = p.G.valuePtr();
    for (std::size_t k = 0; k < pair_slot_.size(); ++k)
      pair_coef_[k] = g[pair_a_[k]] * g[pair_b_[k]];
  }

  // transposed-entry map of P, for the allocation-free symmetry check
  std::string symmetryError() const {
    const double* v = p_->P.valuePtr();
    double scale = 0.0;
    for (int k = 0; k < p_->P.nonZeros(); ++k) scale = std::max(scale, std::abs(v[k]));
    const double tol = 1e-9 * std::max(1.0, scale);
    for (std::size_t k = 0; k < p_transpose_.size(); ++k) {
      const double other = p_transpose_[k] >= 0 ? v[p_transpose_[k]] : 0.0;
      if (std::abs(v[k] - other) > tol) {
        return "P is not symmetric: P(" + std::to_string(p_row_[k]) + ", " +
               std::to_string(p_col_[k]) + ") = " + std::to_string(v[k]) + " but P(" +
               std::to_string(p_col_[k]) + ", " + std::to_string(p_row_[k]) +
               ") = " + std::to_string(other);
      }
    }
    return {};
  }

  // index of the first non-positive pivot of P + εI, or −1
  int convexityFailure() {
    if (n_ == 0) return -1;
    const double* v = p_->P.valuePtr();
    double scale = 0.0;
    for (int k = 0; k < p_->P.nonZeros(); ++k) scale = std::max(scale, std::abs(v[k]));
    const double eps = 1e-9 * std::max(1.0, scale);
    std::fill(p_values_.begin(), p_values_.end(), 0.0);
    for (std::size_t k = 0; k < p_slot_.size(); ++k) {
      if (p_slot_[k] >= 0) p_values_[p_slot_[k]] += v[k];
    }
    for (int j = 0; j < n_; ++j) p_values_[p_diag_slot_[j]] += eps;
    if (!p_ldl_.factor(p_values_.data())) return 0;
    for (int j = 0; j < n_; ++j) {
      if (!(p_ldl_.pivots()[j] > 0.0)) return j;
    }
    return -1;
  }

  bool factor(ConstVecRef d_ineq, ConstVecRef d_bound, double rho, double delta) {
    std::fill(values_.begin(), values_.end(), 0.0);
    const double* pv = p_->P.valuePtr();
    for (std::size_t k = 0; k < slot_p_.size(); ++k) {
      if (slot_p_[k] >= 0) values_[slot_p_[k]] += pv[k];
    }
    for (int j = 0; j < n_; ++j) values_[slot_diag_[j]] += d_bound[j] + rho;
    for (std::size_t k = 0; k < pair_slot_.size(); ++k) {
      values_[pair_slot_[k]] += d_ineq[pair_row_[k]] * pair_coef_[k];
    }
    const double* av = p_->A.valuePtr();
    for (std::size_t k = 0; k < slot_a_.size(); ++k) values_[slot_a_[k]] += av[k];
    for (int i = 0; i < me_; ++i) values_[slot_diag_[n_ + i]] -= delta;
    rho_ = rho;
    delta_ = delta;
    return ldl_.factor(values_.data(), sign_.data(), kPivotFloor);
  }

  // Solves K [Δx; Δy] = [rx; ry] for the unregularized K = [H, Aᵀ; A, 0] (H = P + CᵀDC): the
  // factorization is of K + diag(ρI, −δI), and iterative refinement against K removes the effect
  // of the regularization (and of any floored pivot) while it keeps shrinking the residual.
  void solve(VecRef rx, VecRef ry) {
    const int N = n_ + me_;
    for (int j = 0; j < n_; ++j) rhs_[new_index_[j]] = rx[j];
    for (int i = 0; i < me_; ++i) rhs_[new_index_[n_ + i]] = ry[i];
    double rhs_norm = 0.0;
    for (int k = 0; k < N; ++k) rhs_norm = std::max(rhs_norm, std::abs(rhs_[k]));
    sol_ = rhs_;
    ldl_.solveInPlace(sol_.data());
    double previous = kInf;
    for (int steps = 0;; ++steps) {
      unregularizedResidual();
      double norm = 0.0;
      for (int k = 0; k < N; ++k) norm = std::max(norm, std::abs(res_[k]));
      if (norm > kRefinementProgress * previous) {
        // the last correction did not help: take it back and stop
        for (int k = 0; k < N; ++k) sol_[k] -= corr_[k];
        break;
      }
      if (norm <= kRefinementTolerance * rhs_norm || steps == kMaxRefinementSteps) break;
      previous = norm;
      corr_ = res_;
      ldl_.solveInPlace(corr_.data());
      for (int k = 0; k < N; ++k) sol_[k] += corr_[k];
    }
    for (int j = 0; j < n_; ++j) rx[j] = sol_[new_index_[j]];
    for (int i = 0; i < me_; ++i) ry[i] = sol_[new_index_[n_ + i]];
  }

  int nonZerosL() const { return ldl_.nonZerosL(); }

 private:
  static constexpr double kPivotFloor = 1e-13;
  // refinement stops at a residual of kRefinementTolerance·‖rhs‖∞, after kMaxRefinementSteps, or
  // when a step shrinks the residual by less than kRefinementProgress
  static inline const double kRefinementTolerance =
      std::getenv("QPRT") ? std::atof(std::getenv("QPRT")) : 1e-13;
  static inline const int kMaxRefinementSteps =
      std::getenv("QPRS") ? std::atoi(std::getenv("QPRS")) : 5;
  static constexpr double kRefinementProgress = 0.5;

  // res = rhs − K sol with K the unregularized matrix (values_ hold K + diag(ρI, −δI))
  void unregularizedResidual() {
    const int N = n_ + me_;
    ldl_.multiply(values_.data(), sol_.data(), res_.data());
    for (int k = 0; k < N; ++k) {
      res_[k] = rhs_[k] - res_[k] + (sign_[k] > 0.0 ? rho_ : -delta_) * sol_[k];
    }
  }

  void setupConvexityCheck(const SparseQpProblem& p) {
    // P's upper pattern plus the diagonal, AMD-ordered
    std::vector<Eigen::Triplet<double>> t;
    for (int c = 0; c < n_; ++c) {
      t.emplace_back(c, c, 1.0);
      for (int k = p.P.outerIndexPtr()[c]; k < p.P.outerIndexPtr()[c + 1]; ++k) {
        t.emplace_back(p.P.innerIndexPtr()[k], c, 1.0);
        t.emplace_back(c, p.P.innerIndexPtr()[k], 1.0);
      }
    }
    SpMat full(n_, n_);
    full.setFromTriplets(t.begin(), t.end());
    Eigen::AMDOrdering<int> amd;
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> new_to_old;
    amd(full, new_to_old);
    std::vector<int> newp(n_);
    for (int k = 0; k < n_; ++k) newp[new_to_old.indices()[k]] = k;
    std::vector<std::pair<int, int>> keys;
    const auto key = [&](int r, int c) {
      int pr = newp[r], pc = newp[c];
      if (pr > pc) std::swap(pr, pc);
      return std::pair<int, int>(pc, pr);
    };
    for (int j = 0; j < n_; ++j) keys.push_back(key(j, j));
    for (int c = 0; c < n_; ++c) {
      for (int k = p.P.outerIndexPtr()[c]; k < p.P.outerIndexPtr()[c + 1]; ++k) {
        const int r = p.P.innerIndexPtr()[k];
        if (r <= c) keys.push_back(key(r, c));
      }
    }
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    std::vector<int> col_ptr(n_ + 1, 0), row_idx(keys.size());
    for (std::size_t k = 0; k < keys.size(); ++k) {
      ++col_ptr[keys[k].first + 1];
      row_idx[k] = keys[k].second;
    }
    for (int c = 0; c < n_; ++c) col_ptr[c + 1] += col_ptr[c];
    const auto slot = [&](int r, int c) {
      return static_cast<int>(std::lower_bound(keys.begin(), keys.end(), key(r, c)) - keys.begin());
    };
    p_slot_.assign(p.P.nonZeros(), -1);
    p_transpose_.assign(p.P.nonZeros(), -1);
    p_row_.assign(p.P.nonZeros(), 0);
    p_col_.assign(p.P.nonZeros(), 0);
    for (int c = 0; c < n_; ++c) {
      for (int k = p.P.outerIndexPtr()[c]; k < p.P.outerIndexPtr()[c + 1]; ++k) {
        const int r = p.P.innerIndexPtr()[k];
        p_row_[k] = r;
        p_col_[k] = c;
        if (r <= c) p_slot_[k] = slot(r, c);
        // the entry (c, r) lives in column r
        const int* begin = p.P.innerIndexPtr() + p.P.outerIndexPtr()[r];
        const int* end = p.P.innerIndexPtr() + p.P.outerIndexPtr()[r + 1];
        const int* hit = std::lower_bound(begin, end, c);
        if (hit != end && *hit == c) p_transpose_[k] = static_cast<int>(hit - p.P.innerIndexPtr());
      }
    }
    p_diag_slot_.resize(n_);
    for (int j = 0; j < n_; ++j) p_diag_slot_[j] = slot(j, j);
    p_values_.assign(keys.size(), 0.0);
    p_ldl_.analyze(n_, col_ptr, row_idx);
  }

  int n_{}, me_{}, mi_{};
  KktOrdering ordering_{kDefaultKktOrdering};
  Pattern pattern_p_, pattern_a_, pattern_g_;
  std::vector<int> new_index_;
  std::vector<double> sign_;
  std::vector<int> slot_p_, slot_diag_, slot_a_;
  std::vector<int> pair_slot_, pair_row_, pair_a_, pair_b_;
  std::vector<double> pair_coef_, values_;
  detail::SparseLdl ldl_;
  std::vector<double> rhs_, sol_, res_, corr_;
  double rho_{}, delta_{};
  // convexity and symmetry checks of P
  std::vector<int> p_slot_, p_transpose_, p_row_, p_col_, p_diag_slot_;
  std::vector<double> p_values_;
  detail::SparseLdl p_ldl_;
};

// The Newton systems of the interior point go to the sparse LDLᵀ or, when the problem has a stage
// structure (SparseQpSolver::setStageStructure), to the Riccati recursion; the sparse backend also
// keeps the pattern and the symmetry and convexity checks of P either way.
class KktBackend : public detail::ProblemProducts<SparseQpProblem> {
 public:
  SparseBackend sparse;
  detail::RiccatiBackend riccati;
  bool use_riccati{false};

  void bind(const SparseQpProblem& p) {
    p_ = &p;
    if (use_riccati)
      riccati.bind(p);
    else
      sparse.bind(p);
  }
  bool factor(ConstVecRef d_ineq, ConstVecRef d_bound, double rho, double delta) {
    if (!use_riccati) return sparse.factor(d_ineq, d_bound, rho, delta);
    const bool ok = riccati.factor(d_ineq, d_bound, rho, delta);
    if (detail::traceEnabled())
      std::fprintf(stderr, "       Riccati factorization %.0f flops\n", riccati.factorFlops());
    return ok;
  }
  void solve(VecRef rx, VecRef ry) {
    if (use_riccati)
      riccati.solve(rx, ry);
    else
      sparse.solve(rx, ry);
  }
};

}  // namespace

struct SparseQpSolver::Impl {
  QpSettings settings;
  QpDimensions dims;
  bool is_setup{false};
  KktBackend backend;
  detail::InteriorPoint<KktBackend> ipm;
  bool has_structure{false};
  StageStructure structure;
  detail::Equilibration<SparseQpProblem> equilibration;
  SparseQpProblem scaled;  // the problem after equilibration, on the analyzed pattern
  QpResult result;

  void setup(const SparseQpProblem& pattern) {
    const ValidationReport report = detail::checkShapesAndValues(pattern);
    if (!report) throw std::invalid_argument("SparseQpSolver::setup: " + report.message);
    if (!pattern.P.isCompressed() || !pattern.A.isCompressed() || !pattern.G.isCompressed()) {
      SparseQpProblem compressed = pattern;
      compressed.P.makeCompressed();
      compressed.A.makeCompressed();
      compressed.G.makeCompressed();
      setup(compressed);
      return;
    }
    dims = pattern.dimensions();
    backend.sparse.setup(pattern);
    backend.use_riccati = false;
    if (has_structure) backend.use_riccati = backend.riccati.setup(pattern, structure).empty();
    ipm.resize(dims);
    equilibration.resize(dims);
    scaled = pattern;
    result.x.setZero(dims.n);
    result.y_eq.setZero(dims.n_eq);
    result.z_ineq.setZero(dims.n_ineq);
    result.z_bound.setZero(dims.n);
    result.message.reserve(256);
    is_setup = true;
  }
};

SparseQpSolver::SparseQpSolver() : impl_(std::make_unique<Impl>()) {}
SparseQpSolver::SparseQpSolver(const SparseQpProblem& pattern, const QpSettings& settings)
    : impl_(std::make_unique<Impl>()) {
  impl_->settings = settings;
  impl_->setup(pattern);
}
SparseQpSolver::~SparseQpSolver() = default;
SparseQpSolver::SparseQpSolver(SparseQpSolver&&) noexcept = default;
SparseQpSolver& SparseQpSolver::operator=(SparseQpSolver&&) noexcept = default;

void SparseQpSolver::setup(const SparseQpProblem& pattern) { impl_->setup(pattern); }

QpStatus SparseQpSolver::solve(const SparseQpProblem& problem) {
  const auto start = std::chrono::steady_clock::now();
  Impl& s = *impl_;
  QpResult& r = s.result;
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const auto invalid = [&](const std::string& message) {
    r.status = QpStatus::kInvalidInput;
    r.message = message;
    r.iterations = 0;
    r.solve_time_s = elapsed();
    return r.status;
  };
  const ValidationReport report = detail::checkShapesAndValues(problem);
  if (!report) return invalid(report.message);
  if (!problem.P.isCompressed() || !problem.A.isCompressed() || !problem.G.isCompressed()) {
    return invalid("P, A and G must be compressed (call makeCompressed())");
  }
  if (!s.is_setup || !s.backend.sparse.matches(problem)) s.setup(problem);
  s.backend.sparse.bindForChecks(problem);
  if (std::string error = s.backend.sparse.symmetryError(); !error.empty()) return invalid(error);
  if (s.settings.check_convexity) {
    const int pivot = s.backend.sparse.convexityFailure();
    if (pivot >= 0) {
      return invalid(
          "P is not positive semidefinite (LDLT of P + eps I has a non-positive pivot at "
          "step " +
          std::to_string(pivot) + ")");
    }
  }
  s.equilibration.compute(problem, s.settings.equilibrate, s.settings.ruiz_passes, s.scaled);
  s.backend.bind(s.scaled);
  s.ipm.run(s.backend, s.scaled, s.equilibration.scaling(), s.settings, r);
  r.solve_time_s = elapsed();
  return r.status;
}

void SparseQpSolver::setWarmStart(const Eigen::VectorXd& x, const Eigen::VectorXd& y_eq,
                                  const Eigen::VectorXd& z_ineq, const Eigen::VectorXd& z_bound) {
  impl_->ipm.setWarmStart(x, y_eq, z_ineq, z_bound);
}
std::string SparseQpSolver::setStageStructure(const StageStructure& structure) {
  Impl& s = *impl_;
  if (!s.is_setup) return "the solver has no pattern yet (construct it with one or call setup())";
  s.structure = structure;
  s.has_structure = true;
  std::string error = s.backend.riccati.setup(s.scaled, structure);
  s.backend.use_riccati = error.empty();
  if (!error.empty()) s.has_structure = false;
  return error;
}
void SparseQpSolver::clearStageStructure() {
  impl_->has_structure = false;
  impl_->backend.use_riccati = false;
}
bool SparseQpSolver::usesRiccati() const { return impl_->backend.use_riccati; }
const QpResult& SparseQpSolver::result() const { return impl_->result; }
const QpSettings& SparseQpSolver::settings() const { return impl_->settings; }
QpSettings& SparseQpSolver::settings() { return impl_->settings; }
const QpDimensions& SparseQpSolver::dimensions() const { return impl_->dims; }

QpResult solveQp(const SparseQpProblem& problem, const QpSettings& settings) {
  SparseQpSolver solver;
  solver.settings() = settings;
  (void)solver.solve(problem);
  return solver.result();
}

}  // namespace stride::qp
