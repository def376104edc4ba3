#include "stride/mpc/delay_compensation.hpp"

#include <algorithm>
#include <cmath>

namespace stride::mpc {

void PlanHistory::push(const MpcPlan& plan) {
  if (!plan.valid) return;
  plans_[static_cast<std::size_t>(next_)] = plan;
  next_ = (next_ + 1) % kCapacity;
  count_ = std::min(count_ + 1, kCapacity);
}

const MpcPlan* PlanHistory::inForceAt(double t) const {
  const MpcPlan* best = nullptr;
  const MpcPlan* earliest = nullptr;
  for (int i = 0; i < count_; ++i) {
    const MpcPlan& p = plans_[static_cast<std::size_t>(i)];
    if (!earliest || p.start_time < earliest->start_time) earliest = &p;
    if (p.start_time <= t + 1e-9 && (!best || p.start_time > best->start_time)) best = &p;
  }
  return best ? best : earliest;
}

namespace {

const PlannedFootstep* footholdFor(const MpcPlan& plan, int foot) {
  for (int j = 0; j < plan.footstep_count && j < kMaxFootsteps; ++j) {
    const PlannedFootstep& f = plan.footsteps[static_cast<std::size_t>(j)];
    if (f.foot == foot) return &f;
  }
  return nullptr;
}

}  // namespace

DelayPrediction predictOverDelay(const MpcModel& model, const StateVector& x, const GaitPhase& gait,
                                 double t, double d, double T_st, const PlanHistory& history,
                                 const CentroidalWrench& external,
                                 const Vec3& unmodeled_linear_accel,
                                 const Vec3& unmodeled_rpy_accel, double max_step) {
  DelayPrediction out;
  out.x = x;
  out.gait = gait;
  out.time = t;
  if (!(d > 0.0) || history.size() == 0 || !(max_step > 0.0)) return out;
  out.predicted = true;
  const int steps = std::max(1, static_cast<int>(std::ceil(d / max_step - 1e-9)));
  const double h = d / steps;
  const auto f = [&](const StateVector& s, const ControlVector& u) {
    StateVector dx = srbDynamics(model, s, u, external);
    dx.segment<3>(state::kVel) += unmodeled_linear_accel;
    dx.segment<3>(state::kRpyRate) += unmodeled_rpy_accel;
    return dx;
  };
  StateVector s = x;
  // a touchdown of the schedule after t and at or before `now`: the swing foot lands where the
  // plan in force then put it, and the stance (and so the wrench's foot) switches
  const auto land = [&](double now, const MpcPlan* plan) {
    const double touchdown = out.gait.stance_start + T_st;
    if (!(touchdown > t + 1e-9 && touchdown <= now + 1e-9)) return;
    const int landing_foot = otherFoot(out.gait.stance_foot);
    const PlannedFootstep* step = plan ? footholdFor(*plan, landing_foot) : nullptr;
    if (!step) return;
    s.segment<3>(state::kFoot) = step->position;
    out.gait.stance_foot = landing_foot;
    out.gait.stance_start = touchdown;
    out.gait.stance_yaw = step->yaw;
    ++out.touchdowns;
  };
  for (int i = 0; i < steps; ++i) {
    const double tau = t + i * h;
    const MpcPlan* plan = history.inForceAt(tau);
    land(tau, plan);
    const ControlVector u = plan->controlAt(tau, out.gait.stance_foot);
    const StateVector k1 = f(s, u);
    const StateVector k2 = f(s + 0.5 * h * k1, u);
    const StateVector k3 = f(s + 0.5 * h * k2, u);
    const StateVector k4 = f(s + h * k3, u);
    s += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  land(t + d, history.inForceAt(t + d));  // a touchdown due exactly at the window's end
  out.x = s;
  out.time = t + d;
  return out;
}

}  // namespace stride::mpc
