// The augmented single-rigid-body model: its constants (MpcModel), the nonlinear dynamics
// f(x, u) of the paper's eq. (nonlin_dyn) and its forward-Euler linearization at the operating
// point (eq. discrete_dynamics_noStep).
#pragma once

#include "stride/mpc/types.hpp"

namespace stride::model {
class RobotModel;
}

namespace stride::mpc {

/// The robot constants the MPC needs, taken from common/model at the nominal pose.
struct MpcModel {
  double mass{};                     // M, total mass, kg
  Mat3 inertia_B{Mat3::Identity()};  // composite inertia about the CoM, torso axes, kg m²
  double gravity{9.81};              // |a_g|, m/s²
  double l_t{};                      // sole origin to toe, m (eq. CWC1)
  double l_h{};                      // sole origin to heel, m
  double com_height{};               // nominal CoM height above the sole, m
};

/// M and I from the robot model: total mass, and the locked-joint composite inertia about the CoM
/// at the nominal configuration, rotated into the torso axes; l_t, l_h from the right foot.
[[nodiscard]] MpcModel makeMpcModel(const stride::model::RobotModel& robot);

/// An external wrench at the CoM (the simulator's disturbance), in W.
struct CentroidalWrench {
  Vec3 force{Vec3::Zero()};
  Vec3 torque{Vec3::Zero()};
};

/// f(x, u) of eq. (nonlin_dyn): ṗ = ṗ_c, p̈ = F/M + a_g, Θ̈ = E(Θ)⁻¹ I_W(Θ)⁻¹ (r × F + m) with
/// r = c − p_c, I_W = R(Θ) I_B R(Θ)ᵀ and E(Θ) the map Θ̇ → ω_W; ċ = 0. Like the paper, it neglects
/// the gyroscopic term ω × Iω and Ė Θ̇ (both second order in the rates).
[[nodiscard]] StateVector srbDynamics(const MpcModel& model, const StateVector& x,
                                      const ControlVector& u,
                                      const CentroidalWrench& external = {});

/// ∂f/∂x and ∂f/∂u at (x, u), analytic, keeping the ∂/∂c and ∂/∂p_c columns of r × F and the
/// ∂/∂Θ columns of E(Θ)⁻¹ I_W(Θ)⁻¹.
void srbJacobians(const MpcModel& model, const StateVector& x, const ControlVector& u,
                  StateMatrix& dfdx, InputMatrix& dfdu);

/// x_{k+1} = A x_k + B u_k + d, linearized at the operating point (x_t, u_t).
struct LinearDynamics {
  StateMatrix A{StateMatrix::Identity()};
  InputMatrix B{InputMatrix::Zero()};
  StateVector d{StateVector::Zero()};
  /// A_c of eq. (discrete_dynamics): the last three columns of A (effect of a step δc).
  [[nodiscard]] auto Ac() const { return A.middleCols<3>(state::kFoot); }
};

/// A = 1 + T_s ∂f/∂x, B = T_s ∂f/∂u, and d chosen so that the model is exact to first order at
/// (x_t, u_t): d = x_t + T_s f(x_t, u_t) − A x_t − B u_t. (The paper prints d = T_s f − A x_t −
/// B u_t, which drops the x_t of x_{k+1} = x_k + T_s f; see docs/mpc.md.)
void linearizeDiscrete(const MpcModel& model, const StateVector& x_t, const ControlVector& u_t,
                       double T_s, LinearDynamics& out);

/// The same linearization discretized exactly for a control held over T_s (zero-order hold):
/// A = e^{J_x T_s}, B = Ψ J_u, d = Ψ (f − J_x x_t − J_u u_t), Ψ = ∫₀^{T_s} e^{J_x s} ds (power
/// series summed to convergence). It keeps the in-step coupling "CoM moves, so the lever arm of F
/// changes" that forward Euler drops; an option beside the paper's Euler (see docs/mpc.md).
void linearizeZeroOrderHold(const MpcModel& model, const StateVector& x_t, const ControlVector& u_t,
                            double T_s, LinearDynamics& out);

}  // namespace stride::mpc
