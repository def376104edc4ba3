// The Riccati kernel of riccati.hpp: the pattern analysis (which row is a dynamics, stage or
// parameter row, where every entry of P, A and the G pairs goes) and the recursion on dense stage
// blocks.
#include "riccati.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace stride::qp::detail {
namespace {

using Eigen::Dynamic;
using ConstVecRef = Eigen::Ref<const Eigen::VectorXd>;
using VecRef = Eigen::Ref<Eigen::VectorXd>;

// which block a variable (a column) belongs to
enum class Block : std::uint8_t { kControl, kState, kParameter };
struct Column {
  Block block{Block::kControl};
  int index{};   // k of u_k, s of x_s (1..N)
  int offset{};  // within the block
};

// which kind of equality a row of A is
enum class RowKind : std::uint8_t { kDynamics, kStage, kParameter };
struct Row {
  RowKind kind{RowKind::kDynamics};
  int stage{};   // k
  int offset{};  // dynamics: the component of x_{k+1}; stage/parameter: the row within its group
};

template <int NX, int NU, int NP>
class Kernel final : public RiccatiKernelBase {
  template <int R, int C>
  using Mat = Eigen::Matrix<double, R, C>;
  using MatXX = Mat<NX, NX>;
  using MatXU = Mat<NX, NU>;
  using MatXP = Mat<NX, NP>;
  using MatUU = Mat<NU, NU>;
  using MatUX = Mat<NU, NX>;
  using MatUP = Mat<NU, NP>;
  using MatPP = Mat<NP, NP>;
  using VecX = Mat<NX, 1>;
  using VecU = Mat<NU, 1>;
  using VecP = Mat<NP, 1>;
  // stage equalities: at most nu rows
  using MatMU = Eigen::Matrix<double, Dynamic, NU, 0, NU, NU>;
  using MatMX = Eigen::Matrix<double, Dynamic, NX, 0, NU, NX>;
  using MatMP = Eigen::Matrix<double, Dynamic, NP, 0, NU, NP>;
  using MatMM = Eigen::Matrix<double, Dynamic, Dynamic, 0, NU, NU>;
  using MatUM = Eigen::Matrix<double, NU, Dynamic, 0, NU, NU>;
  using VecM = Eigen::Matrix<double, Dynamic, 1, 0, NU, 1>;
  // parameter equalities: at most np rows; their KKT system has np + m_p unknowns
  static constexpr int kMaxKkt = NP == Dynamic ? Dynamic : 2 * NP;
  using MatQP = Eigen::Matrix<double, Dynamic, NP, 0, NP, NP>;
  using MatK = Eigen::Matrix<double, Dynamic, Dynamic, 0, kMaxKkt, kMaxKkt>;
  using VecK = Eigen::Matrix<double, Dynamic, 1, 0, kMaxKkt, 1>;

  struct Stage {
    // cost blocks of stage k (assembled by factor): u_k u_k, u_k x_k, u_k p, and the cross terms
    // with the next state, u_k x_{k+1} and x_k x_{k+1}
    MatUU Ruu;
    MatUX Rux;
    MatUP Rup;
    MatUX Nu;
    MatXX Nx;
    // dynamics rows E x_{k+1} + F x_k + B u_k + C p = r, and their solved form
    VecX E;
    MatXX F;
    MatXU B;
    MatXP C;
    VecX e_inv;
    MatXX A_bar;
    MatXU B_bar;
    MatXP C_bar;
    // stage equalities W^x x_k + W^u u_k + W^p p = w
    int m{0};
    MatMU Wu;
    MatMX Wx;
    MatMP Wp;
    // the recursion: u = K_x x + K_p p + k, ν = L_x x + L_p p + l
    MatUU L_uu_inv;  // L⁻¹ of H_uu = L Lᵀ
    MatUM WL;        // L⁻¹ W^uᵀ
    MatMM L_s_inv;   // L_s⁻¹ of S = W^u H_uu⁻¹ W^uᵀ = W_Lᵀ W_L = L_s L_sᵀ
    MatUX Kx;
    MatUP Kp;
    MatMX Lx;
    MatMP Lp;
    bool has_p{false};      // p enters this stage's recursion
    bool has_cross{false};  // N^u or N^x is nonzero
    // the structural nonzeros (row, column) of F (diagonal included) and of B: Ā − I and B̄ are
    // applied entry by entry, as columns of length nx (forward Euler leaves them mostly zero)
    std::vector<std::pair<int, int>> f_entries, b_entries;
    // solve-time vectors
    VecU gu;
    VecX r;
    VecM w;
    VecU k_aff;
    VecM l_aff;
  };
  struct State {
    MatXX Qxx;  // cost block of x_s
    MatXP Qxp;
    VecX gx;
    MatXX Pxx;  // value function V_s
    MatXP Pxp;
    MatPP Ppp;
    VecX sx;
    VecP sp;
    VecX x;  // forward pass
  };

 public:
  Kernel(int nx, int nu, int np) : nx_(nx), nu_(nu), np_(np) {}

  std::string setup(const SparseQpProblem& p, const StageStructure& s) override {
    const int n = static_cast<int>(p.q.size());
    const int me = static_cast<int>(p.b.size());
    N_ = static_cast<int>(s.u_start.size());
    if (N_ < 1 || static_cast<int>(s.x_start.size()) != N_)
      return "u_start and x_start must both have N >= 1 entries";
    if (n != N_ * (nx_ + nu_) + np_)
      return "n = " + std::to_string(n) + " but the stages have " +
             std::to_string(N_ * (nx_ + nu_) + np_) + " variables";
    // 1. every column in exactly one block
    columns_.assign(n, Column{});
    std::vector<char> seen(n, 0);
    const auto claim = [&](int start, int size, Block block, int index) -> std::string {
      if (start < 0 || start + size > n)
        return "a block starting at " + std::to_string(start) + " leaves the " + std::to_string(n) +
               " columns";
      for (int a = 0; a < size; ++a) {
        if (seen[start + a]) return "column " + std::to_string(start + a) + " is in two blocks";
        seen[start + a] = 1;
        columns_[start + a] = {block, index, a};
      }
      return {};
    };
    for (int k = 0; k < N_; ++k) {
      if (std::string e = claim(s.u_start[k], nu_, Block::kControl, k); !e.empty()) return e;
      if (std::string e = claim(s.x_start[k], nx_, Block::kState, k + 1); !e.empty()) return e;
    }
    if (np_ > 0) {
      if (std::string e = claim(s.p_start, np_, Block::kParameter, 0); !e.empty()) return e;
    }
    stages_.assign(N_, Stage{});
    states_.assign(N_ + 1, State{});
    for (Stage& st : stages_) sizeStage(st, 0);
    for (State& x : states_) sizeState(x);
    Qpp_.setZero(np_, np_);
    gp_.setZero(np_);

    // 2. the rows of A
    rows_.assign(me, Row{});
    std::vector<std::vector<std::pair<int, int>>> row_entries(me);  // (column, value index)
    for (int c = 0; c < n; ++c) {
      for (int k = p.A.outerIndexPtr()[c]; k < p.A.outerIndexPtr()[c + 1]; ++k)
        row_entries[p.A.innerIndexPtr()[k]].emplace_back(c, k);
    }
    std::vector<std::vector<int>> dynamics_rows(N_, std::vector<int>(nx_, -1));
    std::vector<int> stage_rows(N_, 0);
    m_p_ = 0;
    for (int i = 0; i < me; ++i) {
      int max_state = 0, min_state = N_ + 1, max_control = -1, min_control = N_;
      for (const auto& [c, k] : row_entries[i]) {
        const Column& col = columns_[c];
        if (col.block == Block::kState) {
          max_state = std::max(max_state, col.index);
          min_state = std::min(min_state, col.index);
        } else if (col.block == Block::kControl) {
          max_control = std::max(max_control, col.index);
          min_control = std::min(min_control, col.index);
        }
      }
      const bool has_state = max_state > 0, has_control = max_control >= 0;
      const std::string where = "row " + std::to_string(i) + " of A";
      if (!has_state && !has_control) {
        // parameters only
        rows_[i] = {RowKind::kParameter, 0, m_p_++};
      } else if (has_control && min_control == max_control &&
                 (!has_state || (min_state == max_control && max_state == max_control))) {
        // u_k and, at most, x_k: a stage equality of stage k
        const int k = max_control;
        rows_[i] = {RowKind::kStage, k, stage_rows[k]++};
      } else if (has_state && min_state >= max_state - 1 &&
                 (!has_control || (min_control == max_state - 1 && max_control == max_state - 1))) {
        // x_{k+1} (one entry), x_k and u_k: a dynamics row of stage k
        const int k = max_state - 1;
        int offset = -1, count = 0;
        for (const auto& [c, v] : row_entries[i]) {
          const Column& col = columns_[c];
          if (col.block == Block::kState && col.index == max_state) {
            offset = col.offset;
            ++count;
          }
        }
        if (count != 1)
          return where + " touches x_" + std::to_string(max_state) + " " + std::to_string(count) +
                 " times: not a dynamics row";
        if (dynamics_rows[k][offset] >= 0)
          return where + " and row " + std::to_string(dynamics_rows[k][offset]) + " both give x_" +
                 std::to_string(max_state) + "[" + std::to_string(offset) + "]";
        dynamics_rows[k][offset] = i;
        rows_[i] = {RowKind::kDynamics, k, offset};
      } else {
        return where + " couples stages that a Riccati recursion cannot (states " +
               std::to_string(min_state) + ".." + std::to_string(max_state) + ", controls " +
               std::to_string(min_control) + ".." + std::to_string(max_control) + ")";
      }
    }
    for (int k = 0; k < N_; ++k) {
      for (int a = 0; a < nx_; ++a) {
        if (dynamics_rows[k][a] < 0)
          return "no dynamics row gives x_" + std::to_string(k + 1) + "[" + std::to_string(a) + "]";
      }
      if (stage_rows[k] > nu_)
        return "stage " + std::to_string(k) + " has more equality rows than controls";
      sizeStage(stages_[k], stage_rows[k]);
    }
    if (m_p_ > np_) return "more parameter equality rows than parameters";
    Wpp_.setZero(m_p_, np_);
    wp_.setZero(m_p_);
    // destinations of the entries of A
    a_dest_.assign(p.A.nonZeros(), nullptr);
    for (int i = 0; i < me; ++i) {
      const Row& row = rows_[i];
      for (const auto& [c, k] : row_entries[i]) {
        const Column& col = columns_[c];
        double* dest = nullptr;
        if (row.kind == RowKind::kParameter) {
          dest = &Wpp_(row.offset, col.offset);
        } else if (row.kind == RowKind::kStage) {
          Stage& st = stages_[row.stage];
          if (col.block == Block::kControl) dest = &st.Wu(row.offset, col.offset);
          if (col.block == Block::kState) dest = &st.Wx(row.offset, col.offset);
          if (col.block == Block::kParameter) dest = &st.Wp(row.offset, col.offset);
        } else {
          Stage& st = stages_[row.stage];
          if (col.block == Block::kState && col.index == row.stage + 1) {
            if (col.offset != row.offset) return "unreachable";
            dest = &st.E(row.offset);
          } else if (col.block == Block::kState) {
            dest = &st.F(row.offset, col.offset);
            if (row.offset != col.offset) st.f_entries.emplace_back(row.offset, col.offset);
          } else if (col.block == Block::kControl) {
            dest = &st.B(row.offset, col.offset);
            st.b_entries.emplace_back(row.offset, col.offset);
          } else {
            dest = &st.C(row.offset, col.offset);
          }
        }
        a_dest_[k] = dest;
      }
    }

    for (Stage& st : stages_) {
      for (int a = 0; a < nx_; ++a) st.f_entries.emplace_back(a, a);
    }

    // 3. where the entries of H = P + GᵀDG + D_b go
    p_dest_.assign(p.P.nonZeros(), nullptr);
    for (int c = 0; c < n; ++c) {
      for (int k = p.P.outerIndexPtr()[c]; k < p.P.outerIndexPtr()[c + 1]; ++k) {
        const int r = p.P.innerIndexPtr()[k];
        Slot slot;
        if (!hessianSlot(r, c, slot))
          return "P(" + std::to_string(r) + ", " + std::to_string(c) +
                 ") couples blocks that a Riccati recursion cannot";
        // P holds both triangles: a diagonal-block entry lands on its own slot, a cross-block
        // entry only in the block's own orientation
        p_dest_[k] = slot.transposed ? nullptr : slot.dest;
      }
    }
    std::vector<std::vector<std::pair<int, int>>> g_rows(p.G.rows());
    for (int c = 0; c < n; ++c) {
      for (int k = p.G.outerIndexPtr()[c]; k < p.G.outerIndexPtr()[c + 1]; ++k)
        g_rows[p.G.innerIndexPtr()[k]].emplace_back(c, k);
    }
    pairs_.clear();
    for (std::size_t i = 0; i < g_rows.size(); ++i) {
      for (std::size_t a = 0; a < g_rows[i].size(); ++a) {
        for (std::size_t b = a; b < g_rows[i].size(); ++b) {
          const int ca = g_rows[i][a].first, cb = g_rows[i][b].first;
          Pair pair{static_cast<int>(i), g_rows[i][a].second, g_rows[i][b].second};
          Slot slot;
          if (!hessianSlot(ca, cb, slot))
            return "row " + std::to_string(i) + " of G couples columns " + std::to_string(ca) +
                   " and " + std::to_string(cb) + ", which a Riccati recursion cannot";
          pair.dest = slot.dest;
          pair.dest_t = ca != cb ? slot.mirror : nullptr;
          pairs_.push_back(pair);
        }
      }
    }
    diag_dest_.assign(n, nullptr);
    for (int j = 0; j < n; ++j) {
      Slot slot;
      (void)hessianSlot(j, j, slot);
      diag_dest_[j] = slot.dest;
    }
    pair_coef_.assign(pairs_.size(), 0.0);
    mapOutputs(s);
    return {};
  }

  void bind(const SparseQpProblem& p) override {
    problem_ = &p;
    const double* g = p.G.valuePtr();
    for (std::size_t k = 0; k < pairs_.size(); ++k)
      pair_coef_[k] = g[pairs_[k].value_a] * g[pairs_[k].value_b];
  }

  bool factor(const ConstVecRef& d_ineq, const ConstVecRef& d_bound, double rho) override {
    flops_ = 0.0;
    assemble(d_ineq, d_bound, rho);
    // terminal value
    State& last = states_[N_];
    last.Pxx = last.Qxx;
    last.Pxp = last.Qxp;
    last.Ppp.setZero();
    bool p_live = np_ > 0 && !last.Qxp.isZero(0.0);
    for (int k = N_ - 1; k >= 0; --k) {
      Stage& st = stages_[k];
      const State& next = states_[k + 1];
      State& here = states_[k];
      const bool has_x = k > 0;
      for (int a = 0; a < nx_; ++a) {
        if (!(st.E(a) != 0.0) || !std::isfinite(st.E(a))) return false;
        st.e_inv(a) = 1.0 / st.E(a);
      }
      st.B_bar.noalias() = -(st.e_inv.asDiagonal() * st.B);
      if (has_x) st.A_bar.noalias() = -(st.e_inv.asDiagonal() * st.F);
      const bool c_live = np_ > 0 && !st.C.isZero(0.0);
      if (c_live) st.C_bar.noalias() = -(st.e_inv.asDiagonal() * st.C);
      st.has_p = np_ > 0 && (p_live || c_live || !st.Rup.isZero(0.0) ||
                             (st.m > 0 && !st.Wp.isZero(0.0)) || (has_x && !here.Qxp.isZero(0.0)));
      st.has_cross = !st.Nu.isZero(0.0) || (has_x && !st.Nx.isZero(0.0));
      // the Q-function's blocks
      // P B̄, column by column from the entries of B̄
      PB_.setZero(nx_, nu_);
      for (const auto& [r, c] : st.b_entries) PB_.col(c) += st.B_bar(r, c) * next.Pxx.col(r);
      Huu_ = st.Ruu;
      Huu_.noalias() += st.B_bar.transpose().lazyProduct(PB_);
      flops_ += 2.0 * nx_ * static_cast<double>(st.b_entries.size()) + 2.0 * nu_ * nx_ * nu_;
      if (has_x) {
        // P Ā = P + P(Ā − I), then Āᵀ P Ā = Z + Z(Ā − I) and B̄ᵀ P Ā = (Z B̄)ᵀ with Z = (P Ā)ᵀ
        PA_ = next.Pxx;
        for (const auto& [r, c] : st.f_entries) {
          const double v = st.A_bar(r, c) - (r == c ? 1.0 : 0.0);
          if (v != 0.0) PA_.col(c) += v * next.Pxx.col(r);
        }
        Z_ = PA_.transpose();
        Hxx_ = here.Qxx + Z_;
        for (const auto& [r, c] : st.f_entries) {
          const double v = st.A_bar(r, c) - (r == c ? 1.0 : 0.0);
          if (v != 0.0) Hxx_.col(c) += v * Z_.col(r);
        }
        ZB_.setZero(nx_, nu_);
        for (const auto& [r, c] : st.b_entries) ZB_.col(c) += st.B_bar(r, c) * Z_.col(r);
        Hux_ = st.Rux + ZB_.transpose();
        flops_ += 4.0 * nx_ * static_cast<double>(st.f_entries.size()) +
                  2.0 * nx_ * static_cast<double>(st.b_entries.size());
      }
      if (st.has_p) {
        PC_ = next.Pxp;
        if (c_live) PC_.noalias() += next.Pxx.lazyProduct(st.C_bar);
        Hup_ = st.Rup;
        Hup_.noalias() += st.B_bar.transpose().lazyProduct(PC_);
        Hpp_ = next.Ppp;
        if (c_live) {
          Hpp_.noalias() += st.C_bar.transpose().lazyProduct(PC_);
          Hpp_.noalias() += next.Pxp.transpose().lazyProduct(st.C_bar);
        }
        if (has_x) {
          Hxp_ = here.Qxp;
          Hxp_.noalias() += st.A_bar.transpose().lazyProduct(PC_);
        }
        flops_ += 2.0 * nx_ * np_ * (nu_ + (c_live ? 2.0 * nx_ + np_ : 0.0) + (has_x ? nx_ : 0.0));
      }
      if (st.has_cross) {
        NB_.noalias() = st.Nu.lazyProduct(st.B_bar);
        Huu_ += NB_ + NB_.transpose();
        if (has_x) {
          NA_.noalias() = st.Nx.lazyProduct(st.A_bar);
          Hxx_ += NA_ + NA_.transpose();
          Hux_.noalias() += st.Nu.lazyProduct(st.A_bar);
          Hux_.noalias() += (st.Nx.lazyProduct(st.B_bar).transpose());
        }
        if (st.has_p && np_ > 0) {
          if (c_live) {
            Hup_.noalias() += st.Nu.lazyProduct(st.C_bar);
            if (has_x) Hxp_.noalias() += st.Nx.lazyProduct(st.C_bar);
          }
        }
        flops_ += 2.0 * nx_ * nx_ * (nu_ + (has_x ? 2.0 * nx_ + nu_ : 0.0));
      }
      // u eliminated, with the stage equalities: M = [H_uu, Wᵀ; W, 0], by the Cholesky factors
      // H_uu = L Lᵀ and S = W H_uu⁻¹ Wᵀ = L_s L_sᵀ; the value function's Hessian is updated in the
      // symmetric form H_xx − MᵀM + NᵀN (eliminate()), which keeps it positive semidefinite where
      // H_xx + H_uxᵀK loses it to rounding when the interior point's D spans many decades
      if (!cholesky(Huu_, L_uu_)) return false;
      invertLower(L_uu_, st.L_uu_inv);
      flops_ += 2.0 * nu_ * nu_ * nu_ / 3.0;
      if (st.m > 0) {
        st.WL.noalias() = st.L_uu_inv.lazyProduct(st.Wu.transpose());
        S_.noalias() = st.WL.transpose().lazyProduct(st.WL);
        if (!cholesky(S_, L_s_)) return false;
        invertLower(L_s_, st.L_s_inv);
      }
      if (has_x) {
        eliminate(st, Hux_, st.Wx, Mx_, Nx_, st.Kx, st.Lx);
        here.Pxx = Hxx_;
        here.Pxx.noalias() -= Mx_.transpose().lazyProduct(Mx_);
        if (st.m > 0) here.Pxx.noalias() += Nx_.transpose().lazyProduct(Nx_);
        symmetrize(here.Pxx);
        flops_ += 2.0 * nu_ * nu_ * nx_ + nx_ * nu_ * nx_;
      }
      if (st.has_p) {
        eliminate(st, Hup_, st.Wp, Mp_, Np_, st.Kp, st.Lp);
        here.Ppp = Hpp_;
        here.Ppp.noalias() -= Mp_.transpose().lazyProduct(Mp_);
        if (st.m > 0) here.Ppp.noalias() += Np_.transpose().lazyProduct(Np_);
        symmetrize(here.Ppp);
        if (has_x) {
          here.Pxp = Hxp_;
          here.Pxp.noalias() -= Mx_.transpose().lazyProduct(Mp_);
          if (st.m > 0) here.Pxp.noalias() += Nx_.transpose().lazyProduct(Np_);
        }
        flops_ += 2.0 * nu_ * nu_ * np_ + 2.0 * np_ * nu_ * (np_ + nx_);
      } else {
        st.Kp.setZero();
        st.Lp.setZero();
        here.Ppp.setZero();
        if (has_x) here.Pxp.setZero();
      }
      p_live = st.has_p;
    }
    // the parameters: minimize ½pᵀ(V_0 + Q_pp)p + … subject to W_p p = w_p
    if (np_ > 0) {
      const int size = np_ + m_p_;
      kkt_p_.setZero(size, size);
      kkt_p_.topLeftCorner(np_, np_) = states_[0].Ppp + Qpp_;
      if (m_p_ > 0) {
        kkt_p_.bottomLeftCorner(m_p_, np_) = Wpp_;
        kkt_p_.topRightCorner(np_, m_p_) = Wpp_.transpose();
      }
      lu_p_.compute(kkt_p_);
      if (!(std::abs(lu_p_.determinant()) > 0.0) || !std::isfinite(lu_p_.determinant()))
        return false;
    }
    return true;
  }

  void solve(VecRef rx, VecRef ry) override {
    // right-hand sides by block: the gradient of the stage costs is −r_x
    for (std::size_t j = 0; j < columns_.size(); ++j) {
      const Column& col = columns_[j];
      const double g = -rx[static_cast<Eigen::Index>(j)];
      if (col.block == Block::kControl)
        stages_[col.index].gu(col.offset) = g;
      else if (col.block == Block::kState)
        states_[col.index].gx(col.offset) = g;
      else
        gp_(col.offset) = g;
    }
    for (std::size_t i = 0; i < rows_.size(); ++i) {
      const Row& row = rows_[i];
      const double v = ry[static_cast<Eigen::Index>(i)];
      if (row.kind == RowKind::kDynamics)
        stages_[row.stage].r(row.offset) = v;
      else if (row.kind == RowKind::kStage)
        stages_[row.stage].w(row.offset) = v;
      else
        wp_(row.offset) = v;
    }
    // backward: the affine parts of the value functions
    State& last = states_[N_];
    last.sx = last.gx;
    last.sp.setZero();
    for (int k = N_ - 1; k >= 0; --k) {
      Stage& st = stages_[k];
      const State& next = states_[k + 1];
      State& here = states_[k];
      const bool has_x = k > 0;
      e_ = st.e_inv.cwiseProduct(st.r);
      t_ = next.sx;
      t_.noalias() += next.Pxx * e_;
      gu_ = st.gu;
      gu_.noalias() += st.B_bar.transpose() * t_;
      if (st.has_cross) gu_.noalias() += st.Nu * e_;
      if (has_x) {
        gxk_ = here.gx;
        gxk_.noalias() += st.A_bar.transpose() * t_;
        if (st.has_cross) gxk_.noalias() += st.Nx * e_;
      }
      if (st.has_p) {
        gpk_ = next.sp;
        if (!st.C.isZero(0.0)) gpk_.noalias() += st.C_bar.transpose() * t_;
        gpk_.noalias() += next.Pxp.transpose() * e_;
      }
      // M [k; l] = [−g_u; w]
      stageAffine(st, gu_);
      if (has_x) {
        here.sx = gxk_;
        here.sx.noalias() += st.Kx.transpose() * gu_;
        if (st.m > 0) here.sx.noalias() -= st.Lx.transpose() * st.w;
      }
      if (st.has_p) {
        here.sp = gpk_;
        here.sp.noalias() += st.Kp.transpose() * gu_;
        if (st.m > 0) here.sp.noalias() -= st.Lp.transpose() * st.w;
      } else {
        here.sp.setZero();
      }
    }
    // the parameters and their equality multipliers
    if (np_ > 0) {
      rhs_p_.setZero(np_ + m_p_);
      rhs_p_.head(np_) = -(states_[0].sp + gp_);
      if (m_p_ > 0) rhs_p_.tail(m_p_) = wp_;
      sol_p_ = lu_p_.solve(rhs_p_);
      param_ = sol_p_.head(np_);
    }
    // forward
    for (int k = 0; k < N_; ++k) {
      Stage& st = stages_[k];
      const State& here = states_[k];
      State& next = states_[k + 1];
      const bool has_x = k > 0;
      u_ = st.k_aff;
      if (has_x) u_.noalias() += st.Kx * here.x;
      if (st.has_p) u_.noalias() += st.Kp * param_;
      if (st.m > 0) {
        nu_vec_ = st.l_aff;
        if (has_x) nu_vec_.noalias() += st.Lx * here.x;
        if (st.has_p) nu_vec_.noalias() += st.Lp * param_;
      }
      next.x = st.e_inv.cwiseProduct(st.r);
      next.x.noalias() += st.B_bar * u_;
      if (has_x) next.x.noalias() += st.A_bar * here.x;
      if (np_ > 0 && !st.C.isZero(0.0)) next.x.noalias() += st.C_bar * param_;
      // costate of x_{k+1} and the multipliers of the dynamics rows, y = −E⁻¹λ
      lambda_ = next.sx;
      lambda_.noalias() += next.Pxx * next.x;
      if (np_ > 0) lambda_.noalias() += next.Pxp * param_;
      if (st.has_cross) {
        lambda_.noalias() += st.Nu.transpose() * u_;
        if (has_x) lambda_.noalias() += st.Nx.transpose() * here.x;
      }
      // write back
      for (int a = 0; a < nu_; ++a) rx[u_col_[k] + a] = u_(a);
      for (int a = 0; a < nx_; ++a) rx[x_col_[k] + a] = next.x(a);
      for (int a = 0; a < nx_; ++a) ry[dyn_row_[k][a]] = -st.e_inv(a) * lambda_(a);
      for (int r = 0; r < st.m; ++r) ry[stage_row_[k][r]] = nu_vec_(r);
    }
    for (int a = 0; a < np_; ++a) rx[p_col_ + a] = param_(a);
    for (int r = 0; r < m_p_; ++r) ry[param_row_[r]] = sol_p_(np_ + r);
  }

  double factorFlops() const override { return flops_; }

 private:
  struct Pair {
    int row{};
    int value_a{}, value_b{};  // value indices of the two entries of G
    double* dest{nullptr};
    double* dest_t{nullptr};  // the transposed slot in a diagonal block (a ≠ b)
  };

  void sizeStage(Stage& st, int m) {
    st.Ruu.setZero(nu_, nu_);
    st.Rux.setZero(nu_, nx_);
    st.Rup.setZero(nu_, np_);
    st.Nu.setZero(nu_, nx_);
    st.Nx.setZero(nx_, nx_);
    st.E.setZero(nx_);
    st.F.setZero(nx_, nx_);
    st.B.setZero(nx_, nu_);
    st.C.setZero(nx_, np_);
    st.e_inv.setZero(nx_);
    st.A_bar.setZero(nx_, nx_);
    st.B_bar.setZero(nx_, nu_);
    st.C_bar.setZero(nx_, np_);
    st.m = m;
    st.Wu.setZero(m, nu_);
    st.Wx.setZero(m, nx_);
    st.Wp.setZero(m, np_);
    st.L_uu_inv.setZero(nu_, nu_);
    st.WL.setZero(nu_, m);
    st.L_s_inv.setZero(m, m);
    st.Kx.setZero(nu_, nx_);
    st.Kp.setZero(nu_, np_);
    st.Lx.setZero(m, nx_);
    st.Lp.setZero(m, np_);
    st.gu.setZero(nu_);
    st.r.setZero(nx_);
    st.w.setZero(m);
    st.k_aff.setZero(nu_);
    st.l_aff.setZero(m);
  }
  void sizeState(State& x) {
    x.Qxx.setZero(nx_, nx_);
    x.Qxp.setZero(nx_, np_);
    x.gx.setZero(nx_);
    x.Pxx.setZero(nx_, nx_);
    x.Pxp.setZero(nx_, np_);
    x.Ppp.setZero(np_, np_);
    x.sx.setZero(nx_);
    x.sp.setZero(np_);
    x.x.setZero(nx_);
  }

  // Where H(r, c) lives in the stage blocks. A diagonal block (u_k, x_s or p with itself) stores
  // both H(r, c) and H(c, r) (mirror); a cross block stores one orientation: u_k x_k, u_k x_{k+1},
  // x_k x_{k+1}, u_k p, x_s p, and `transposed` says that (r, c) is the other one.
  struct Slot {
    double* dest{nullptr};
    double* mirror{nullptr};
    bool transposed{false};
  };
  double* crossSlot(const Column& first, const Column& second) {
    if (first.block == Block::kControl && second.block == Block::kState) {
      if (second.index == first.index)
        return &stages_[first.index].Rux(first.offset, second.offset);
      if (second.index == first.index + 1)
        return &stages_[first.index].Nu(first.offset, second.offset);
      return nullptr;
    }
    if (first.block == Block::kState && second.block == Block::kState &&
        second.index == first.index + 1 && first.index < N_)
      return &stages_[first.index].Nx(first.offset, second.offset);
    if (first.block == Block::kControl && second.block == Block::kParameter)
      return &stages_[first.index].Rup(first.offset, second.offset);
    if (first.block == Block::kState && second.block == Block::kParameter)
      return &states_[first.index].Qxp(first.offset, second.offset);
    return nullptr;
  }
  bool hessianSlot(int r, int c, Slot& slot) {
    const Column& a = columns_[r];
    const Column& b = columns_[c];
    if (a.block == b.block && a.index == b.index) {
      if (a.block == Block::kControl) {
        slot = {&stages_[a.index].Ruu(a.offset, b.offset),
                &stages_[a.index].Ruu(b.offset, a.offset), false};
      } else if (a.block == Block::kState) {
        slot = {&states_[a.index].Qxx(a.offset, b.offset),
                &states_[a.index].Qxx(b.offset, a.offset), false};
      } else {
        slot = {&Qpp_(a.offset, b.offset), &Qpp_(b.offset, a.offset), false};
      }
      return true;
    }
    if (double* d = crossSlot(a, b)) {
      slot = {d, nullptr, false};
      return true;
    }
    if (double* d = crossSlot(b, a)) {
      slot = {d, nullptr, true};
      return true;
    }
    return false;
  }

  // H = P + Σ D_i g_i g_iᵀ + D_b (+ ρ on the diagonal), and the equality rows
  void assemble(const ConstVecRef& d_ineq, const ConstVecRef& d_bound, double rho) {
    for (int k = 0; k < N_; ++k) {
      Stage& st = stages_[k];
      st.Ruu.setZero();
      st.Rux.setZero();
      st.Rup.setZero();
      st.Nu.setZero();
      st.Nx.setZero();
    }
    for (State& x : states_) {
      x.Qxx.setZero();
      x.Qxp.setZero();
    }
    Qpp_.setZero();
    const double* pv = problem_->P.valuePtr();
    for (std::size_t k = 0; k < p_dest_.size(); ++k) {
      if (p_dest_[k] != nullptr) *p_dest_[k] += pv[k];
    }
    for (std::size_t k = 0; k < pairs_.size(); ++k) {
      const double v = d_ineq[pairs_[k].row] * pair_coef_[k];
      if (pairs_[k].dest != nullptr) *pairs_[k].dest += v;
      if (pairs_[k].dest_t != nullptr) *pairs_[k].dest_t += v;
    }
    for (std::size_t j = 0; j < diag_dest_.size(); ++j) {
      *diag_dest_[j] += d_bound[static_cast<Eigen::Index>(j)] + rho;
    }
    const double* av = problem_->A.valuePtr();
    for (std::size_t k = 0; k < a_dest_.size(); ++k) *a_dest_[k] = av[k];
  }

  template <class M>
  static void symmetrize(M& m) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      for (Eigen::Index i = j + 1; i < m.rows(); ++i) {
        const double v = 0.5 * (m(i, j) + m(j, i));
        m(i, j) = m(j, i) = v;
      }
    }
  }

  // M [K; L] = [−H; −W] for the columns of H (nu × c) and W (m × c), M = [H_uu, Wᵀ; W, 0]:
  // with M_h = L⁻¹H, K₀ = −L⁻ᵀM_h (no equalities: K = K₀), N = L_s⁻¹(W + W^u K₀) = L_s⁻¹(W − W_Lᵀ
  // M_h), the multipliers' gain L = L_s⁻ᵀN and K = K₀ − H_uu⁻¹W^uᵀL = K₀ − L⁻ᵀ(W_L L)
  template <class H, class W, class MH, class NW, class K, class L>
  void eliminate(const Stage& st, const H& h, const W& w, MH& m_h, NW& n_w, K& gain, L& mult) {
    m_h.noalias() = st.L_uu_inv.lazyProduct(h);
    gain.noalias() = -st.L_uu_inv.transpose().lazyProduct(m_h);
    if (st.m == 0) return;
    n_w = w;
    n_w.noalias() -= st.WL.transpose().lazyProduct(m_h);
    n_w = st.L_s_inv.lazyProduct(n_w).eval();
    mult.noalias() = st.L_s_inv.transpose().lazyProduct(n_w);
    for (Eigen::Index c = 0; c < gain.cols(); ++c) {
      corr_u_.noalias() = st.WL * mult.col(c);
      gain.col(c).noalias() -= st.L_uu_inv.transpose() * corr_u_;
    }
  }

  // M [k; l] = [−g_u; w]: k₀ = −H_uu⁻¹g_u, l = S⁻¹(W^u k₀ − w), k = k₀ − H_uu⁻¹W^uᵀl
  void stageAffine(Stage& st, const VecU& gu) {
    mg_.noalias() = st.L_uu_inv * gu;
    st.k_aff.noalias() = -(st.L_uu_inv.transpose() * mg_);
    if (st.m == 0) return;
    lw_ = -st.w;
    lw_.noalias() -= st.WL.transpose() * mg_;
    lw2_.noalias() = st.L_s_inv * lw_;
    st.l_aff.noalias() = st.L_s_inv.transpose() * lw2_;
    corr_u_.noalias() = st.WL * st.l_aff;
    st.k_aff.noalias() -= st.L_uu_inv.transpose() * corr_u_;
  }

  // l⁻¹ of a lower triangular l, by substitution
  template <class M>
  static void invertLower(const M& l, M& l_inv) {
    const Eigen::Index n = l.rows();
    l_inv.setZero(n, n);
    for (Eigen::Index j = 0; j < n; ++j) {
      l_inv(j, j) = 1.0 / l(j, j);
      for (Eigen::Index i = j + 1; i < n; ++i) {
        double v = 0.0;
        for (Eigen::Index k = j; k < i; ++k) v += l(i, k) * l_inv(k, j);
        l_inv(i, j) = -v / l(i, i);
      }
    }
  }

  // l lower triangular with l lᵀ = a (a symmetric positive definite), by fixed-size loops: the
  // blocks are 6 × 6 at most, where Eigen's blocked factorizations and solvers cost more than
  // the arithmetic
  template <class M>
  static bool cholesky(const M& a, M& l) {
    const Eigen::Index n = a.rows();
    l.setZero(n, n);
    for (Eigen::Index j = 0; j < n; ++j) {
      double d = a(j, j);
      for (Eigen::Index k = 0; k < j; ++k) d -= l(j, k) * l(j, k);
      if (!(d > 0.0) || !std::isfinite(d)) return false;
      const double ljj = std::sqrt(d);
      l(j, j) = ljj;
      for (Eigen::Index i = j + 1; i < n; ++i) {
        double v = a(i, j);
        for (Eigen::Index k = 0; k < j; ++k) v -= l(i, k) * l(j, k);
        l(i, j) = v / ljj;
      }
    }
    return true;
  }
  // column and row maps for writing the solution back
  void mapOutputs(const StageStructure& s) {
    u_col_ = s.u_start;
    x_col_ = s.x_start;
    p_col_ = s.p_start;
    dyn_row_.assign(N_, std::vector<int>(nx_, -1));
    stage_row_.assign(N_, std::vector<int>());
    param_row_.assign(m_p_, -1);
    for (int k = 0; k < N_; ++k) stage_row_[k].assign(stages_[k].m, -1);
    for (std::size_t i = 0; i < rows_.size(); ++i) {
      const Row& row = rows_[i];
      if (row.kind == RowKind::kDynamics)
        dyn_row_[row.stage][row.offset] = static_cast<int>(i);
      else if (row.kind == RowKind::kStage)
        stage_row_[row.stage][row.offset] = static_cast<int>(i);
      else
        param_row_[row.offset] = static_cast<int>(i);
    }
  }

  int nx_, nu_, np_;
  int N_{0}, m_p_{0};
  const SparseQpProblem* problem_{nullptr};
  std::vector<Column> columns_;
  std::vector<Row> rows_;
  std::vector<Stage> stages_;
  std::vector<State> states_;
  MatPP Qpp_;
  VecP gp_;
  MatQP Wpp_;
  Eigen::Matrix<double, Dynamic, 1, 0, NP, 1> wp_;
  MatK kkt_p_;
  Eigen::PartialPivLU<MatK> lu_p_;
  VecK rhs_p_, sol_p_;
  std::vector<double*> a_dest_, p_dest_, diag_dest_;
  std::vector<Pair> pairs_;
  std::vector<double> pair_coef_;
  std::vector<int> u_col_, x_col_;
  int p_col_{0};
  std::vector<std::vector<int>> dyn_row_, stage_row_;
  std::vector<int> param_row_;
  double flops_{0.0};
  // workspace
  MatXU PB_, ZB_;
  MatXX Z_;
  MatXX PA_, Hxx_, NA_;
  MatUU Huu_, NB_;
  MatUX Hux_;
  MatXP PC_, Hxp_;
  MatUP Hup_;
  MatPP Hpp_;
  MatMM S_, L_s_;
  MatUU L_uu_;
  VecM lw_, lw2_;
  MatUX Mx_;
  MatUP Mp_;
  MatMX Nx_;
  MatMP Np_;
  VecU mg_, corr_u_;
  VecX e_, t_, gxk_, lambda_;
  VecU gu_, u_;
  VecP gpk_, param_;
  VecM nu_vec_;
};

}  // namespace

std::unique_ptr<RiccatiKernelBase> makeRiccatiKernel(const StageStructure& s) {
  if (s.nx == 15 && s.nu == 6 && s.np == 6) return std::make_unique<Kernel<15, 6, 6>>(15, 6, 6);
  return std::make_unique<Kernel<Dynamic, Dynamic, Dynamic>>(s.nx, s.nu, s.np);
}

}  // namespace stride::qp::detail
