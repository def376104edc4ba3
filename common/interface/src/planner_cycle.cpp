#include "stride/interface/planner_cycle.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace stride::interface {

PlannerCycle::PlannerCycle(std::string name, double rate_hz, double input_timeout_s)
    : name_(std::move(name)), rate_hz_(rate_hz), input_timeout_s_(input_timeout_s) {}

void PlannerCycle::onSimClock(const msg::SimClock& clock) {
  lockstep_ = clock.lockstep;
  clock_seen_ = true;
  if (clock.step_s > 0.0) step_s_ = clock.step_s;
}

bool PlannerCycle::onRobotState(const msg::RobotState& state, TimeNs now_wall) {
  ++messages_in_;
  if (!msg::isFinite(state)) {
    ++rejected_;
    return false;
  }
  if (have_state_ && state.tick < state_.tick) return false;  // older than the one held
  if (have_state_ && state.tick == state_.tick && state_planned_ && lockstep_) repeat_owed_ = true;
  if (!have_state_ || state.tick != state_.tick) state_planned_ = false;
  readRobotState(state, state_);
  have_state_ = true;
  last_state_wall_ = now_wall;
  return true;
}

bool PlannerCycle::onGaitState(const msg::GaitState& gait) {
  ++messages_in_;
  if (!msg::isFinite(gait)) {
    ++rejected_;
    return false;
  }
  if (have_gait_ && gait.tick < gait_.tick) return false;
  readGaitState(gait, gait_);
  have_gait_ = true;
  return true;
}

bool PlannerCycle::onVelocityCommand(const msg::VelocityCommand& command) {
  ++messages_in_;
  if (!msg::isFinite(command)) {
    ++rejected_;
    return false;
  }
  VelocityCommand c;
  readVelocityCommand(command, c);
  commands_.receive(c);
  return true;
}

bool PlannerCycle::readyToPlan() const {
  return have_state_ && !state_planned_ && state_.tick >= next_tick_ && have_gait_ &&
         gait_.tick == state_.tick;
}

PlannerCycle::Verdict PlannerCycle::poll(TimeNs now_wall, double* stale_age_s) const {
  if (!have_state_) return Verdict::kNoState;
  if (lockstep_) {
    if (readyToPlan()) return Verdict::kPlan;
    const bool due = state_.tick >= next_tick_ && !state_planned_;
    if (due && (!have_gait_ || gait_.tick < state_.tick)) return Verdict::kNoGait;
    return Verdict::kWait;
  }
  const double age = toSeconds(now_wall - last_state_wall_);
  if (age > input_timeout_s_) {
    if (stale_age_s) *stale_age_s = age;
    return Verdict::kStaleState;
  }
  if (!have_gait_) return Verdict::kNoGait;
  if (state_planned_) return Verdict::kNothingNew;
  return Verdict::kPlan;
}

void PlannerCycle::planned() {
  state_planned_ = true;
  const std::uint64_t period = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::llround(1.0 / (rate_hz_ * step_s_))));
  next_tick_ = state_.tick + period;
  if (lockstep_) {
    writeLockstepAck({state_.tick, name_, next_tick_}, ack_);
    ack_.header.sim_time_ns = state_.t;
    ack_.header.source_id.assign(name_);
  }
}

PlannedStance plannedStance(const GaitState& gait, const GaitSettings& settings, TimeNs now) {
  PlannedStance s;
  s.foot = gait.stance_foot;
  switch (gait.mode) {
    case GaitMode::kWalking:
      s.start = gait.stance_start;
      break;
    case GaitMode::kWeightShift:
      s.start = gait.planned_touchdown;  // the planned lift-off
      break;
    case GaitMode::kStanding:
      s.start = now + toNanoseconds(settings.weight_shift_duration);
      break;
  }
  return s;
}

HealthReport::HealthReport(std::string_view service) : name_(service) {
  health_.service.assign(name_);
  health_.header.source_id.assign(name_);
}

void HealthReport::set(msg::HealthMode mode, std::string_view reason) {
  if (mode != last_mode_) {
    changed_ = true;
    if (mode == msg::HealthMode::HEALTH_OK) {
      std::fprintf(stderr, "stride-%s: healthy\n", name_.c_str());
    } else {
      std::fprintf(stderr, "stride-%s: degraded: %.*s\n", name_.c_str(),
                   static_cast<int>(reason.size()), reason.data());
    }
  }
  health_.mode = mode;
  health_.reason.assign(reason);
  last_mode_ = mode;
}

}  // namespace stride::interface
