// The node of a LIP planner service: plain logic, messages in and messages out, no bus.
//
//   RobotState      ──► observe (CoM, stance foot) on the fixed-timing gait ──► planner.plan
//   VelocityCommand ──► the command it plans for                              ──► LocomotionPlan
//
// The gait starts at the first RobotState on the foot in contact (the right one when both are)
// and switches every T_st of sim time, as stride-mpc's does. Every valid RobotState is answered
// by one plan (header.source_id = the planner's name, header.sim_time_ns = the state's). A state
// with a non-finite entry is rejected and counted, and no plan is made from it.
#pragma once

#include <cstdint>
#include <string>

#include "stride/model/model.hpp"
#include "stride/msg/messages.hpp"
#include "stride/planners/lip.hpp"
#include "stride/planners/robot.hpp"

namespace stride::planners {

struct NodeCounters {
  std::uint64_t states_in{0};
  std::uint64_t commands_in{0};
  std::uint64_t rejected_invalid{0};
  std::uint64_t plans_out{0};
  std::uint64_t failed_plans{0};  // cycles whose planner returned no fresh plan
};

class LipPlannerNode {
 public:
  /// The planner and the model must outlive the node.
  LipPlannerNode(const model::RobotModel& robot, LipPlanner& planner);

  void onVelocityCommand(const msg::VelocityCommand& command);

  /// Plans from the state; true when `out` holds a plan to publish (a fresh one, or the previous
  /// one marked degraded when this cycle's solve failed).
  [[nodiscard]] bool onRobotState(const msg::RobotState& state, msg::LocomotionPlan& out);

  [[nodiscard]] const LipPlan& plan() const { return plan_; }
  [[nodiscard]] const LipModel& lipModel() const { return lip_; }
  [[nodiscard]] const NodeCounters& counters() const { return counters_; }
  [[nodiscard]] const VelocityCommand& command() const { return command_; }
  [[nodiscard]] const GaitClock& gait() const { return gait_; }
  [[nodiscard]] std::string_view name() const { return planner_.name(); }

 private:
  LipPlanner& planner_;
  LipModel lip_;
  LipObserver observer_;
  GaitClock gait_{};
  VelocityCommand command_{};
  LipPlan plan_{};
  double last_yaw_{0.0};
  NodeCounters counters_{};
};

/// True when every number of the state is finite and the quaternion has unit norm (1e-3).
[[nodiscard]] bool robotStateIsValid(const msg::RobotState& state);

}  // namespace stride::planners
