#include "stride/hlip/hlip.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>

namespace stride::hlip {

using planners::LipKnot;
using planners::LipPlan;
using planners::LipState;
using planners::planarRotation;
using planners::VelocityCommand;

StepToStep stepToStep(double lambda, double T) {
  const double c = std::cosh(lambda * T), s = std::sinh(lambda * T);
  StepToStep m;
  m.A << c, s / lambda, lambda * s, c;
  m.B = -m.A.col(0);
  return m;
}

Gain deadbeatGain(double lambda, double T) {
  return Gain(1.0, 1.0 / (std::tanh(lambda * T) * lambda));
}

Vec2 period1Orbit(const StepToStep& m, double u) {
  return (Mat2::Identity() - m.A).inverse() * (m.B * u);
}

Vec2 period2Orbit(const StepToStep& m, double u_this, double u_prev) {
  // X_this = A X_prev + B u_prev and X_prev = A X_this + B u_this
  return (Mat2::Identity() - m.A * m.A).inverse() * (m.A * m.B * u_this + m.B * u_prev);
}

HlipPlanner::HlipPlanner(const HlipSettings& settings, const planners::LipModel& model)
    : settings_(settings), model_(model) {
  validateHlipSettings(settings_);
  if (settings_.z0 > 0.0) model_.z0 = settings_.z0;
  lambda_ = model_.lambda();
  s2s_ = stepToStep(lambda_, settings_.T_SSP);
  K_ = settings_.deadbeat ? deadbeatGain(lambda_, settings_.T_SSP) : settings_.K_manual;
}

Vec2 HlipPlanner::step(const Vec2& p_minus, const Vec2& v_minus, int stance_foot,
                       const VelocityCommand& cmd) const {
  const double T = settings_.T_SSP;
  // sagittal: period-1 orbit of step v_x T
  const double u_sag = cmd.vx * T;
  const Vec2 X_sag = period1Orbit(s2s_, u_sag);
  // lateral: period-2 orbit; from a right stance the left foot lands on the left (+w)
  const double side = stance_foot == planners::kRightFoot ? 1.0 : -1.0;
  const double u_this = side * settings_.step_width + cmd.vy * T;
  const double u_prev = -side * settings_.step_width + cmd.vy * T;
  const Vec2 X_lat = period2Orbit(s2s_, u_this, u_prev);
  Vec2 u(u_sag + K_.dot(Vec2(p_minus.x(), v_minus.x()) - X_sag),
         u_this + K_.dot(Vec2(p_minus.y(), v_minus.y()) - X_lat));
  // kinematic bounds of the step (as the MPC's δc_max and its leg-crossing guard w_min)
  u.x() = std::clamp(u.x(), -settings_.dc_max.x(), settings_.dc_max.x());
  u.y() = side * std::clamp(side * u.y(), settings_.w_min, settings_.dc_max.y());
  return u;
}

bool HlipPlanner::plan(const LipState& x, const VelocityCommand& cmd, LipPlan& out) {
  const auto t_begin = std::chrono::steady_clock::now();
  const double T = settings_.T_SSP, lambda = lambda_, t = x.time;
  const double dt = planners::knotSpacing(T);

  // the stances of the plan: 0 = now, 1 and 2 after the next two touchdowns
  std::array<Vec3, 3> foot{};
  std::array<double, 3> start{};   // stance start times
  std::array<double, 3> yaw{};     // stance heading
  std::array<Vec2, 3> p0{}, v0{};  // CoM state at the later of t and the stance start
  std::array<double, 3> t0{};
  std::array<int, 3> stance{};
  foot[0] = x.stance_position;
  start[0] = x.stance_start;
  yaw[0] = x.stance_yaw;
  stance[0] = x.stance_foot;
  p0[0] = x.com.head<2>();
  v0[0] = x.com_velocity.head<2>();
  t0[0] = t;
  double heading = x.heading;
  for (int j = 0; j < 2; ++j) {
    const std::size_t a = static_cast<std::size_t>(j), b = a + 1;
    const double touchdown = start[a] + T;
    const double remaining = std::max(0.0, touchdown - t0[a]);
    // the pre-impact state, predicted by the closed-form flow about this stance's foot
    Vec2 p = p0[a], v = v0[a];
    planners::lipFlow(lambda, remaining, foot[a].head<2>(), p, v);
    heading = x.heading + cmd.yaw_rate * (touchdown - t);
    const planners::Mat2 R = planarRotation(j == 0 ? x.heading : yaw[a]);
    const Vec2 u = step(R.transpose() * (p - foot[a].head<2>()), R.transpose() * v, stance[a], cmd);
    foot[b] = foot[a] + Vec3((R * u).x(), (R * u).y(), 0.0);
    yaw[b] = heading;
    start[b] = touchdown;
    stance[b] = planners::otherFoot(stance[a]);
    p0[b] = p;
    v0[b] = v;
    t0[b] = touchdown;
  }

  out.valid = true;
  out.observation_time = t;
  out.knot_dt = dt;
  out.start_time = planners::knotGridStart(t, x.stance_start, dt);
  out.knot_count = planners::kMaxKnots;
  for (int k = 0; k < planners::kMaxKnots; ++k) {
    const double tau = out.start_time + k * dt;
    const int j = std::clamp(static_cast<int>(std::floor((tau - x.stance_start) / T + 1e-9)), 0, 2);
    const std::size_t s = static_cast<std::size_t>(j);
    Vec2 p = p0[s], v = v0[s];
    planners::lipFlow(lambda, tau - t0[s], foot[s].head<2>(), p, v);
    LipKnot& knot = out.knots[static_cast<std::size_t>(k)];
    knot.com = Vec3(p.x(), p.y(), foot[s].z() + model_.z0);
    knot.com_velocity = Vec3(v.x(), v.y(), 0.0);
    const Vec2 a = lambda * lambda * (p - foot[s].head<2>());
    knot.com_acceleration = Vec3(a.x(), a.y(), 0.0);
    knot.foot = foot[s];
    knot.cop = foot[s];  // passive ankle
    knot.stance_foot = stance[s];
    knot.yaw = x.heading + cmd.yaw_rate * (tau - t);
    knot.yaw_rate = cmd.yaw_rate;
  }
  out.stance_foot = x.stance_foot;
  out.stance_start = x.stance_start;
  out.stance_end = x.stance_start + T;
  out.stance_position = x.stance_position;
  out.stance_yaw = x.stance_yaw;
  out.footstep_count = 2;
  for (int j = 0; j < 2; ++j) {
    planners::LipFootstep& f = out.footsteps[static_cast<std::size_t>(j)];
    f.foot = stance[static_cast<std::size_t>(j + 1)];
    f.position = foot[static_cast<std::size_t>(j + 1)];
    f.yaw = yaw[static_cast<std::size_t>(j + 1)];
    f.touchdown_time = start[static_cast<std::size_t>(j + 1)];
    f.liftoff_time = start[static_cast<std::size_t>(j)];
  }
  out.qp_status = qp::QpStatus::kSolved;
  out.iterations = 0;
  out.objective = out.primal_residual = out.dual_residual = 0.0;
  out.degraded = false;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_begin).count();
  out.solve_time_s = elapsed;
  out.total_time_s = elapsed;
  return true;
}

}  // namespace stride::hlip
