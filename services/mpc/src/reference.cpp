#include "stride/mpc/reference.hpp"

#include <algorithm>
#include <cmath>

#include "stride/math/rotation.hpp"

namespace stride::mpc {

namespace {

Eigen::Matrix2d yawRotation(double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  Eigen::Matrix2d R;
  R << c, -s, s, c;
  return R;
}

// The nominal step from a stance on `stance_foot` to the other foot, in the heading frame: the
// commanded travel over one stance plus the step width, outward for the landing foot.
Vec2 nominalStep(const MpcSettings& s, const VelocityCommand& cmd, int stance_foot) {
  const double side = stance_foot == kRightFoot ? 1.0 : -1.0;  // the left foot lands to the left
  return {cmd.vx * s.T_st, cmd.vy * s.T_st + side * s.step_width};
}

// LIP capture point with the offset of the periodic gait (DCM ξ = p + ṗ/ω₀): a foot placed at
// ξ − b keeps the gait periodic, with b = (a L_k + L_{k+1}) / (a² − 1), a = e^{ω₀ T_st}.
void capturePointFootholds(const MpcSettings& s, const MpcInput& in, double omega0,
                           const TouchdownSchedule& sched, const std::array<double, 2>& yaw,
                           std::array<Vec2, 2>& c_d) {
  const Vec2 c0 = in.x.segment<2>(state::kFoot);
  const Vec2 xi_now = in.x.segment<2>(state::kPos) + in.x.segment<2>(state::kVel) / omega0;
  const double a = std::exp(omega0 * s.T_st);
  const auto offset = [&](int landing_foot, double heading) {
    const Vec2 L_k = nominalStep(s, in.command, landing_foot);
    const Vec2 L_k1 = nominalStep(s, in.command, otherFoot(landing_foot));
    return Vec2(yawRotation(heading) * (a * L_k + L_k1) / (a * a - 1.0));
  };
  const double dt1 = sched.touchdowns[0].time - in.time;
  const Vec2 xi_1 = c0 + (xi_now - c0) * std::exp(omega0 * dt1);
  const Vec2 b_1 = offset(sched.touchdowns[0].foot, yaw[0]);
  c_d[0] = xi_1 - b_1;
  // with the first foothold at its reference, the DCM at the second touchdown is c_1 + a b_1
  const Vec2 xi_2 = c_d[0] + a * b_1;
  c_d[1] = xi_2 - offset(sched.touchdowns[1].foot, yaw[1]);
}

// H-LIP step-to-step (Xiong & Ames 2022): u = u* + K (X⁻ − X*) on each horizontal axis of the
// heading frame, with the period-2 orbit X* of the nominal steps and the deadbeat gain
// K = [1, coth(λT)/λ] (no double support).
void hlipFootholds(const MpcSettings& s, const MpcInput& in, double lambda,
                   const TouchdownSchedule& sched, const std::array<double, 2>& yaw,
                   std::array<Vec2, 2>& c_d) {
  const auto phi = [lambda](double t) {
    Eigen::Matrix2d P;
    P << std::cosh(lambda * t), std::sinh(lambda * t) / lambda, lambda * std::sinh(lambda * t),
        std::cosh(lambda * t);
    return P;
  };
  const Eigen::Matrix2d Phi = phi(s.T_st);
  const Eigen::RowVector2d K(1.0, 1.0 / (std::tanh(lambda * s.T_st) * lambda));
  const Eigen::Matrix2d Rh = yawRotation(yaw[0]);
  const Vec2 c0 = in.x.segment<2>(state::kFoot);
  const Vec2 p_rel = Rh.transpose() * (in.x.segment<2>(state::kPos) - c0);
  const Vec2 v_rel = Rh.transpose() * in.x.segment<2>(state::kVel);
  const double dt1 = sched.touchdowns[0].time - in.time;
  const int stance0 = otherFoot(sched.touchdowns[0].foot);
  const Vec2 L1 = nominalStep(s, in.command, stance0);
  const Vec2 L2 = nominalStep(s, in.command, sched.touchdowns[0].foot);
  const Eigen::Matrix2d I_minus_Phi2_inv = (Eigen::Matrix2d::Identity() - Phi * Phi).inverse();
  Vec2 u1, u2;
  for (int axis = 0; axis < 2; ++axis) {
    const Vec2 X_pre = phi(dt1) * Vec2(p_rel(axis), v_rel(axis));
    const Vec2 U1(L1(axis), 0.0), U2(L2(axis), 0.0);
    const Vec2 X1_star = -I_minus_Phi2_inv * (Phi * Phi * U1 + Phi * U2);
    const Vec2 X2_star = Phi * (X1_star - U1);
    u1(axis) = L1(axis) + K * (X_pre - X1_star);
    const Vec2 X_pre2 = Phi * (X_pre - Vec2(u1(axis), 0.0));
    u2(axis) = L2(axis) + K * (X_pre2 - X2_star);
  }
  c_d[0] = c0 + Rh * u1;
  c_d[1] = c_d[0] + yawRotation(yaw[1]) * u2;
}

}  // namespace

void buildReference(const MpcSettings& s, const MpcModel& model, const MpcInput& in,
                    MpcReference& ref) {
  const int N = s.N;
  const double g = model.gravity;
  ref.h_c = s.h_c > 0.0 ? s.h_c : model.com_height;
  ref.schedule = scheduleTouchdowns(in.gait, in.time, s.T_st, s.T_s, N);
  const TouchdownSchedule& sched = ref.schedule;

  const double yaw0 = in.x(state::kRpy + 2);
  const double yaw_rate = in.command.yaw_rate;
  const double stance_yaw = math::unwrapNear(in.gait.stance_yaw, yaw0);

  // footholds c^d of the two next touchdowns (in the horizon or not)
  std::array<double, 2> landing_yaw{};
  for (int j = 0; j < kMaxFootsteps; ++j) {
    landing_yaw[static_cast<std::size_t>(j)] =
        yaw0 + yaw_rate * (sched.touchdowns[static_cast<std::size_t>(j)].time - in.time);
  }
  std::array<Vec2, 2> c_d_xy{};
  const double omega0 = std::sqrt(g / ref.h_c);
  if (s.foothold_reference == FootholdReference::kHlip) {
    hlipFootholds(s, in, omega0, sched, landing_yaw, c_d_xy);
  } else {
    capturePointFootholds(s, in, omega0, sched, landing_yaw, c_d_xy);
  }
  for (int j = 0; j < kMaxFootsteps; ++j) {
    const auto js = static_cast<std::size_t>(j);
    const Vec2& xy = c_d_xy[js];
    ref.c_d[js] = Vec3(xy.x(), xy.y(), in.terrain.heightAt(xy.x(), xy.y()));
    ref.landing_yaw[js] = landing_yaw[js];
  }

  // x^d: integrate the commanded velocity from the current position, yaw from the current yaw
  Vec3 p_d = in.x.segment<3>(state::kPos);
  const double lower_foot = std::min(in.x(state::kFoot + 2), ref.c_d[0].z());
  for (int k = 0; k <= N; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    const double yaw_k = yaw0 + yaw_rate * k * s.T_s;
    const Vec2 v_xy = yawRotation(yaw_k) * Vec2(in.command.vx, in.command.vy);
    StateVector& xd = ref.x_d[ks];
    xd.setZero();
    xd.segment<2>(state::kPos) = p_d.head<2>();
    xd(state::kPos + 2) =
        (in.com_over_footholds ? lower_foot : in.terrain.heightAt(p_d.x(), p_d.y())) + ref.h_c;
    xd.segment<2>(state::kVel) = v_xy;
    xd(state::kRpy + 2) = yaw_k;
    xd(state::kRpyRate + 2) = yaw_rate;
    p_d.head<2>() += s.T_s * v_xy;
  }

  // which foot carries u_k: the current stance until the first touchdown stage, then the landing
  // feet (u_k acts during [t_k, t_k+1), and x_{k+1} already holds c + δc)
  for (int k = 0; k < N; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    int foot = in.gait.stance_foot;
    double yaw = stance_yaw;
    Vec3 pos = in.x.segment<3>(state::kFoot);
    for (int j = 0; j < kMaxFootsteps; ++j) {
      const auto& td = sched.touchdowns[static_cast<std::size_t>(j)];
      if (td.stage >= 0 && k >= td.stage) {
        foot = td.foot;
        yaw = ref.landing_yaw[static_cast<std::size_t>(j)];
        pos = ref.c_d[static_cast<std::size_t>(j)];
      }
    }
    ref.stage_foot[ks] = foot;
    ref.stage_foot_yaw[ks] = yaw;
    ref.stage_foot_position[ks] = pos;
    // u^d: along the foot-to-CoM line, vertical component = weight
    Vec3 r = ref.x_d[ks].segment<3>(state::kPos) - pos;
    r.z() = std::max(r.z(), 0.2 * ref.h_c);
    ControlVector& ud = ref.u_d[ks];
    ud.setZero();
    ud.segment<3>(control::kForce) = model.mass * g * r / r.z();
  }
}

}  // namespace stride::mpc
