#include "stride/planners/node.hpp"

#include <cmath>

#include "stride/planners/plan_message.hpp"

namespace stride::planners {

bool robotStateIsValid(const msg::RobotState& s) {
  const auto finite = [](const auto& a) {
    for (double x : a) {
      if (!std::isfinite(x)) return false;
    }
    return true;
  };
  if (!finite(s.base_position) || !finite(s.base_orientation) || !finite(s.base_linear_velocity) ||
      !finite(s.base_angular_velocity) || !finite(s.joint_position) || !finite(s.joint_velocity)) {
    return false;
  }
  double n2 = 0.0;
  for (double x : s.base_orientation) n2 += x * x;
  return std::abs(std::sqrt(n2) - 1.0) < 1e-3;
}

LipPlannerNode::LipPlannerNode(const model::RobotModel& robot, LipPlanner& planner)
    : planner_(planner), lip_(lipModelFromRobot(robot)), observer_(robot) {}

void LipPlannerNode::onVelocityCommand(const msg::VelocityCommand& c) {
  ++counters_.commands_in;
  if (!std::isfinite(c.vx) || !std::isfinite(c.vy) || !std::isfinite(c.yaw_rate)) {
    ++counters_.rejected_invalid;
    return;
  }
  command_ = {c.vx, c.vy, c.yaw_rate};
}

bool LipPlannerNode::onRobotState(const msg::RobotState& state, msg::LocomotionPlan& out) {
  ++counters_.states_in;
  if (!robotStateIsValid(state)) {
    ++counters_.rejected_invalid;
    return false;
  }
  const double t = static_cast<double>(state.header.sim_time_ns) * 1e-9;
  const double T_st = planner_.stanceDuration();
  if (!gait_.started) gait_.start(t, state.foot_contact[0], state.foot_contact[1]);
  gait_.advance(t, T_st);
  const LipState x = observeLipState(observer_, state, gait_, last_yaw_);
  last_yaw_ = x.heading;
  if (!planner_.plan(x, command_, plan_)) ++counters_.failed_plans;
  if (!plan_.valid) return false;
  writePlanMessage(plan_, lip_, T_st, state.header.seq, out);
  out.header.sim_time_ns = state.header.sim_time_ns;
  out.header.source_id.assign(planner_.name());
  ++counters_.plans_out;
  return true;
}

}  // namespace stride::planners
