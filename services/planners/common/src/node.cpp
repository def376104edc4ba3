#include "stride/planners/node.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "stride/planners/plan_message.hpp"

namespace stride::planners {

namespace ifc = stride::interface;

namespace {

// A late stance (the swing has not landed by stance_start + T_st) is planned as if the swing
// lands this long after now: the planner's horizon needs a touchdown ahead.
constexpr double kLateStanceRemaining = kKnotSpacing;

// The LIP is planar: its CoM stays z0 above the stance sole. The measured height drifts from
// that, and the whole-body controller follows the plan's wrench closely (tsc.yaml R_u), so the
// planner must bring the height back itself, as the MPC does through its cost on p_z. The knots
// get a critically damped return to z0 from the measured height and vertical velocity, at the
// controller's own CoM-height bandwidth (tsc.yaml K_P_t z = 100: ω = 10 rad/s), and the wrench
// F_z = M (z̈ + g) that goes with it. The horizontal plan is the baseline's, untouched.
constexpr double kHeightReturnOmega = 10.0;  // rad/s

void addHeightReturn(const LipState& x, const LipModel& model, LipPlan& plan) {
  const double e0 = x.com.z() - (x.stance_position.z() + model.z0);
  const double v0 = x.com_velocity.z();
  const double w = kHeightReturnOmega;
  for (int k = 0; k < plan.knot_count; ++k) {
    LipKnot& knot = plan.knots[static_cast<std::size_t>(k)];
    const double tau = std::max(0.0, plan.start_time + k * plan.knot_dt - x.time);
    // e(τ) = (e0 + (v0 + ω e0) τ) e^{−ωτ}
    const double a = e0, b = v0 + w * e0, decay = std::exp(-w * tau);
    const double e = (a + b * tau) * decay;
    const double de = (b - w * (a + b * tau)) * decay;
    const double dde = (-2.0 * w * b + w * w * (a + b * tau)) * decay;
    knot.com.z() = knot.foot.z() + model.z0 + e;
    knot.com_velocity.z() = de;
    knot.com_acceleration.z() = dde;
  }
}

}  // namespace

bool unitQuaternion(const msg::RobotState& s) {
  double n2 = 0.0;
  for (double x : s.base_orientation) n2 += x * x;
  return std::abs(std::sqrt(n2) - 1.0) < 1e-3;
}

LipPlannerNode::LipPlannerNode(const model::RobotModel& robot, LipPlanner& planner,
                               const ifc::GaitSettings& gait, double rate_hz,
                               double input_timeout_s)
    : planner_(planner),
      gait_settings_(gait),
      lip_(lipModelFromRobot(robot)),
      observer_(robot),
      cycle_(std::string(planner.name()), rate_hz, input_timeout_s),
      health_(planner.name()) {
  if (std::abs(planner.stanceDuration() - gait.T_st) > 1e-9) {
    char why[160];
    std::snprintf(why, sizeof(why),
                  "the %.*s planner's stance duration %.6g s is not the gait's T_st = %.6g s "
                  "(deploy/config/gait.yaml)",
                  static_cast<int>(planner.name().size()), planner.name().data(),
                  planner.stanceDuration(), gait.T_st);
    throw std::invalid_argument(why);
  }
  health_.set(msg::HealthMode::HEALTH_DEGRADED, "waiting for RobotState");
}

void LipPlannerNode::onRobotState(const msg::RobotState& state, std::int64_t now_wall_ns) {
  if (!unitQuaternion(state) && msg::isFinite(state)) {
    ++rejected_;
    return;
  }
  (void)cycle_.onRobotState(state, now_wall_ns);
}

void LipPlannerNode::setBusCounters(std::uint64_t rejected_invalid, std::uint64_t deadline_missed) {
  msg::ServiceHealth& h = health_.message();
  h.rejected_invalid = rejected_invalid + rejected_ + cycle_.rejected();
  h.deadline_missed = deadline_missed;
  h.messages_in = cycle_.messagesIn();
}

bool LipPlannerNode::step(std::int64_t now_wall_ns) {
  double age = 0.0;
  switch (cycle_.poll(now_wall_ns, &age)) {
    case ifc::PlannerCycle::Verdict::kPlan:
      solve();
      return true;
    case ifc::PlannerCycle::Verdict::kNoState:
      health_.set(msg::HealthMode::HEALTH_DEGRADED, "waiting for RobotState");
      return false;
    case ifc::PlannerCycle::Verdict::kNoGait:
      health_.set(msg::HealthMode::HEALTH_DEGRADED, "waiting for GaitState");
      return false;
    case ifc::PlannerCycle::Verdict::kStaleState: {
      ++health_.message().fallbacks;
      char reason[96];
      std::snprintf(reason, sizeof(reason), "RobotState stale: last one %.0f ms ago", age * 1e3);
      health_.set(msg::HealthMode::HEALTH_DEGRADED, reason);
      return false;
    }
    case ifc::PlannerCycle::Verdict::kWait:
    case ifc::PlannerCycle::Verdict::kNothingNew:
      return false;
  }
  return false;
}

void LipPlannerNode::solve() {
  const auto t_begin = std::chrono::steady_clock::now();
  const ifc::MeasuredState& s = cycle_.state();
  const ifc::PlannedStance stance = ifc::plannedStance(cycle_.gait(), gait_settings_, s.t);
  const double T_st = planner_.stanceDuration();
  const double now = ifc::toSeconds(s.t);
  LipState x = observeLipState(observer_, s, stance.foot, last_yaw_);
  last_yaw_ = x.heading;
  x.stance_start = ifc::toSeconds(stance.start);
  if (x.stance_start > now) {
    // double support: the plan begins at the first lift-off, from the CoM carried there
    x.com += (x.stance_start - now) * x.com_velocity;
    x.time = x.stance_start;
  } else if (now > x.stance_start + T_st - kLateStanceRemaining) {
    ++counters_.late_stances;
    x.stance_start = now - (T_st - kLateStanceRemaining);
  }
  // A constant horizontal force a·M on the pendulum, p̈ = λ² (p − c) + a, is the pendulum of
  // p' = p + a/λ² about the same foot: plan for p', then move the CoM back (the footholds and
  // the CoP stay where they are planned).
  Vec3 f_ext = Vec3::Zero();
  Vec3 shift = Vec3::Zero();
  if (planner_.usesExternalForceEstimate()) {
    f_ext.head<2>() = cycle_.gait().external_force.head<2>();
    shift.head<2>() = f_ext.head<2>() / (lip_.mass * lip_.lambda() * lip_.lambda());
    x.com += shift;
  }
  const ifc::VelocityCommand& c = cycle_.command();
  const bool fresh = planner_.plan(x, {c.vx, c.vy, c.yaw_rate}, plan_);
  if (fresh && planner_.usesExternalForceEstimate()) {
    x.com -= shift;
    for (int k = 0; k < plan_.knot_count; ++k) plan_.knots[static_cast<std::size_t>(k)].com -= shift;
  }
  if (!fresh) ++counters_.failed_plans;
  cycle_.planned();
  msg::ServiceHealth& h = health_.message();
  if (plan_.valid) {
    if (fresh) addHeightReturn(x, lip_, plan_);
    toPlan(plan_, lip_, T_st, f_ext, plan_out_);
  } else {
    // nothing to track: an empty plan still carries the provenance the controller waits for
    plan_out_ = ifc::Plan{};
    plan_out_.degraded = true;
  }
  plan_out_.observation_seq = s.seq;
  plan_out_.observation_tick = s.tick;
  plan_out_.observation_time = s.t;
  plan_out_.next_observation_tick = cycle_.nextPlanTick();
  ifc::writePlan(plan_out_, plan_msg_);
  plan_msg_.header.source_id.assign(planner_.name());
  if (plan_.valid) ++counters_.plans_out;
  ++h.messages_out;
  h.header.sim_time_ns = s.t;
  h.solver_failures = counters_.failed_plans;
  h.loop_time_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t_begin).count();
  if (!plan_.valid) {
    ++h.fallbacks;
    health_.set(msg::HealthMode::HEALTH_DEGRADED, "no plan: the planner failed");
  } else if (!fresh) {
    ++h.fallbacks;
    health_.set(msg::HealthMode::HEALTH_DEGRADED, "plan failed: previous plan kept");
  } else {
    health_.set(msg::HealthMode::HEALTH_OK, "");
  }
}

}  // namespace stride::planners
