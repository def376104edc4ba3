// Riccati path of SparseQpSolver: the reduced KKT system of an optimal-control QP solved by a
// backward Riccati recursion over its stages, with dense stage blocks, instead of a sparse LDLᵀ.
//
// The QP's variables are the controls u_k (k = 0..N−1), the states x_k (k = 1..N; x_0 is data) and
// np parameters p that are the same at every stage (the MPC's footstep adjustments δc). Its rows:
//   dynamics of stage k    E_k x_{k+1} + F_k x_k + B_k u_k + C_k p = r_k   (nx rows, E_k diagonal)
//   stage equalities       W^x_k x_k + W^u_k u_k + W^p_k p = w_k         (at least one u_k entry)
//   parameter equalities   W_p p = w_p
// and its Hessian H = P + GᵀDG + D_b (the interior point's scaling D of the inequality rows) may
// couple, within a stage, x_k, u_k and p, and across stages x_k or u_k with x_{k+1} (a row of G
// on consecutive states, like the MPC's leg extension). Carrying p as a constant part of the state
// (x̄_k = [x_k; p], the "augmented state" of issue #18) and substituting the dynamics into the
// cross-stage terms, the Newton system
//
//   minimize ½ΔᵀHΔ − r_xᵀΔ   subject to  AΔ = r_y
//
// is solved exactly (no regularization of the equality rows) by the recursion
//   V_N(x̄) = ½ x̄ᵀ [Q_N, Q_Np; ·, 0] x̄ + g_Nᵀx,
//   Q_k(x̄, u) = ℓ_k(x̄, u) + V_{k+1}(Ā_k x̄ + B̄_k u + ē_k) + x_kᵀN^x_k x_{k+1} + u_kᵀN^u_k x_{k+1},
//   u*(x̄) = K_k x̄ + k_k minimizing Q_k subject to the stage equalities, V_k = Q_k(x̄, u*(x̄)),
// then the minimization over p of V_0(p) subject to W_p p = w_p, and a forward pass
// (Rawlings, Mayne & Diehl, "Model Predictive Control", 2nd ed., §8.8; Frison & Jørgensen 2013 for
// the interior-point use). The multipliers of the dynamics rows are y_k = −E_k⁻¹ λ_{k+1}, with the
// costate λ_{k+1} = ∇V_{k+1}(x_{k+1}) + N^xᵀx_k + N^uᵀu_k.
//
// The stage blocks are fixed-size Eigen matrices for the MPC's sizes (nx = 15, nu = 6, np = 6) and
// dynamic-size ones otherwise; all of them are allocated at setup.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <Eigen/LU>
#include <Eigen/SparseCore>
#include <memory>
#include <string>
#include <vector>

#include "problem_products.hpp"
#include "stride/qp/solver.hpp"

namespace stride::qp::detail {

/// The linear algebra of one stage structure (sizes fixed at compile time or Dynamic).
class RiccatiKernelBase {
 public:
  virtual ~RiccatiKernelBase() = default;
  /// Where every entry of P, A and G goes; "" or the reason the pattern does not fit.
  virtual std::string setup(const SparseQpProblem& p, const StageStructure& s) = 0;
  /// The values of P and A and the coefficients g_a g_b of the G pairs of problem p.
  virtual void bind(const SparseQpProblem& p) = 0;
  virtual bool factor(const Eigen::Ref<const Eigen::VectorXd>& d_ineq,
                      const Eigen::Ref<const Eigen::VectorXd>& d_bound, double rho) = 0;
  virtual void solve(Eigen::Ref<Eigen::VectorXd> rx, Eigen::Ref<Eigen::VectorXd> ry) = 0;
  /// Floating-point operations of the last factor() (a multiply-add counts 2), counted from the
  /// block sizes it used.
  [[nodiscard]] virtual double factorFlops() const = 0;
};

/// Builds the kernel for the sizes of s (fixed-size for nx = 15, nu = 6, np = 6).
std::unique_ptr<RiccatiKernelBase> makeRiccatiKernel(const StageStructure& s);

/// The Backend of interior_point.hpp for a SparseQpProblem with a stage structure.
class RiccatiBackend : public ProblemProducts<SparseQpProblem> {
 public:
  /// "" or why the pattern of p does not have the structure s.
  std::string setup(const SparseQpProblem& p, const StageStructure& s) {
    kernel_ = makeRiccatiKernel(s);
    return kernel_->setup(p, s);
  }
  void bind(const SparseQpProblem& p) {
    p_ = &p;
    kernel_->bind(p);
  }
  // δ is not needed: the dynamics rows are eliminated exactly. ρ is added to the diagonal of H
  // only when the recursion meets a non-positive-definite block without it.
  bool factor(const Eigen::Ref<const Eigen::VectorXd>& d_ineq,
              const Eigen::Ref<const Eigen::VectorXd>& d_bound, double rho, double /*delta*/) {
    return kernel_->factor(d_ineq, d_bound, 0.0) || kernel_->factor(d_ineq, d_bound, rho);
  }
  void solve(Eigen::Ref<Eigen::VectorXd> rx, Eigen::Ref<Eigen::VectorXd> ry) {
    kernel_->solve(rx, ry);
  }
  [[nodiscard]] double factorFlops() const { return kernel_->factorFlops(); }

 private:
  std::unique_ptr<RiccatiKernelBase> kernel_;
};

}  // namespace stride::qp::detail
