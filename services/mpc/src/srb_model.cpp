#include "stride/mpc/srb_model.hpp"

#include <cmath>

#include "stride/math/rotation.hpp"

namespace stride::mpc {

using math::skew;

namespace {

// derivatives of R(Θ) = Rz(ψ) Ry(θ) Rx(φ) with respect to φ, θ, ψ
void rotationDerivatives(const Vec3& rpy, Mat3 dR[3]) {
  const Mat3 Rx = Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()).toRotationMatrix();
  const Mat3 Ry = Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()).toRotationMatrix();
  const Mat3 Rz = Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()).toRotationMatrix();
  dR[0] = Rz * Ry * Rx * skew(Vec3::UnitX());
  dR[1] = Rz * Ry * skew(Vec3::UnitY()) * Rx;
  dR[2] = skew(Vec3::UnitZ()) * Rz * Ry * Rx;
}

// derivatives of E(Θ) (stride/math/rotation.hpp) with respect to φ, θ, ψ
void eulerRateMapDerivatives(const Vec3& rpy, Mat3 dE[3]) {
  const double cp = std::cos(rpy.y()), sp = std::sin(rpy.y());
  const double cy = std::cos(rpy.z()), sy = std::sin(rpy.z());
  dE[0].setZero();
  dE[1] << -sp * cy, 0.0, 0.0, -sp * sy, 0.0, 0.0, -cp, 0.0, 0.0;
  dE[2] << -cp * sy, -cy, 0.0, cp * cy, -sy, 0.0, 0.0, 0.0, 0.0;
}

}  // namespace

StateVector srbDynamics(const MpcModel& model, const StateVector& x, const ControlVector& u,
                        const CentroidalWrench& external) {
  const Vec3 p = x.segment<3>(state::kPos);
  const Vec3 rpy = x.segment<3>(state::kRpy);
  const Vec3 c = x.segment<3>(state::kFoot);
  const Vec3 F = u.segment<3>(control::kForce);
  const Vec3 m = u.segment<3>(control::kMoment);
  const Mat3 R = math::rpyToRotation(rpy);
  const Mat3 I_W_inv = R * model.inertia_B.inverse() * R.transpose();
  const Vec3 torque = (c - p).cross(F) + m + external.torque;

  StateVector xdot;
  xdot.segment<3>(state::kPos) = x.segment<3>(state::kVel);
  xdot.segment<3>(state::kVel) = (F + external.force) / model.mass + Vec3(0.0, 0.0, -model.gravity);
  xdot.segment<3>(state::kRpy) = x.segment<3>(state::kRpyRate);
  xdot.segment<3>(state::kRpyRate) = math::worldOmegaToRpyRate(rpy) * (I_W_inv * torque);
  xdot.segment<3>(state::kFoot).setZero();
  return xdot;
}

void srbJacobians(const MpcModel& model, const StateVector& x, const ControlVector& u,
                  StateMatrix& dfdx, InputMatrix& dfdu) {
  const Vec3 p = x.segment<3>(state::kPos);
  const Vec3 rpy = x.segment<3>(state::kRpy);
  const Vec3 c = x.segment<3>(state::kFoot);
  const Vec3 F = u.segment<3>(control::kForce);
  const Vec3 m = u.segment<3>(control::kMoment);
  const Vec3 r = c - p;

  const Mat3 R = math::rpyToRotation(rpy);
  const Mat3 I_B_inv = model.inertia_B.inverse();
  const Mat3 I_W_inv = R * I_B_inv * R.transpose();
  const Mat3 E_inv = math::worldOmegaToRpyRate(rpy);
  const Mat3 K = E_inv * I_W_inv;  // Θ̈ = K τ
  const Vec3 torque = r.cross(F) + m;
  const Vec3 omega_dot = I_W_inv * torque;

  dfdx.setZero();
  dfdu.setZero();
  dfdx.block<3, 3>(state::kPos, state::kVel).setIdentity();
  dfdx.block<3, 3>(state::kRpy, state::kRpyRate).setIdentity();
  // τ = r × F = −F × (c − p_c): ∂τ/∂p_c = [F]×, ∂τ/∂c = −[F]×
  dfdx.block<3, 3>(state::kRpyRate, state::kPos) = K * skew(F);
  dfdx.block<3, 3>(state::kRpyRate, state::kFoot) = -K * skew(F);
  // ∂(E⁻¹ I_W⁻¹ τ)/∂Θ_i = −E⁻¹ ∂E_i E⁻¹ ω̇ + E⁻¹ (∂R_i I_B⁻¹ Rᵀ + R I_B⁻¹ ∂R_iᵀ) τ
  Mat3 dR[3], dE[3];
  rotationDerivatives(rpy, dR);
  eulerRateMapDerivatives(rpy, dE);
  for (int i = 0; i < 3; ++i) {
    const Mat3 dIinv = dR[i] * I_B_inv * R.transpose() + R * I_B_inv * dR[i].transpose();
    dfdx.block<3, 1>(state::kRpyRate, state::kRpy + i) =
        -E_inv * dE[i] * (E_inv * omega_dot) + E_inv * (dIinv * torque);
  }
  dfdu.block<3, 3>(state::kVel, control::kForce) = Mat3::Identity() / model.mass;
  dfdu.block<3, 3>(state::kRpyRate, control::kForce) = K * skew(r);
  dfdu.block<3, 3>(state::kRpyRate, control::kMoment) = K;
}

void linearizeDiscrete(const MpcModel& model, const StateVector& x_t, const ControlVector& u_t,
                       double T_s, LinearDynamics& out) {
  StateMatrix dfdx;
  InputMatrix dfdu;
  srbJacobians(model, x_t, u_t, dfdx, dfdu);
  out.A = StateMatrix::Identity() + T_s * dfdx;
  out.B = T_s * dfdu;
  out.d = x_t + T_s * srbDynamics(model, x_t, u_t) - out.A * x_t - out.B * u_t;
}

void linearizeZeroOrderHold(const MpcModel& model, const StateVector& x_t, const ControlVector& u_t,
                            double T_s, LinearDynamics& out) {
  StateMatrix J;
  InputMatrix Ju;
  srbJacobians(model, x_t, u_t, J, Ju);
  const StateVector e = srbDynamics(model, x_t, u_t) - J * x_t - Ju * u_t;
  // Φ = Σ (J T)^n / n!,  Ψ = T Σ (J T)^n / (n + 1)!, summed until the terms vanish (‖J T‖ is
  // about 1 at extreme operating points, so a fixed low order is not enough)
  StateMatrix term = StateMatrix::Identity();
  StateMatrix Phi = StateMatrix::Identity();
  StateMatrix Psi = T_s * StateMatrix::Identity();
  for (int n = 1; n <= 30; ++n) {
    term = (term * J * (T_s / n)).eval();  // (J T)^n / n!
    Phi += term;
    Psi += (T_s / (n + 1)) * term;
    if (term.lpNorm<Eigen::Infinity>() < 1e-16 * Phi.lpNorm<Eigen::Infinity>()) break;
  }
  out.A = Phi;
  out.B = Psi * Ju;
  out.d = Psi * e;
}

}  // namespace stride::mpc
