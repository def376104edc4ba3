// The node of a LIP planner service (WMG, H-LIP): plain logic, messages in and messages out, no
// bus. It has the MPC node's shape and protocol (stride/interface/planner_cycle.hpp):
//
//   SimClock, RobotState, GaitState, VelocityCommand ──► PlannerCycle: plan now?
//        ──► observe the CoM and the stance foot of the controller's gait ──► planner.plan
//        ──► LocomotionPlan (+ LockstepAck in lockstep) and ServiceHealth
//
// The stance comes from the GaitState of the tick it plans from (the controller owns the gait),
// so the stance the planner plans for is the one the controller tracks. In double support
// (standing, weight shift) the plan starts at the planned first lift-off, from the measured CoM
// carried there at its velocity: the controller tracks a plan only in single support. A late
// touchdown (the stance lasts longer than T_st) is planned as if the swing lands one knot ahead.
// A state with a non-finite entry or a non-unit quaternion is rejected and counted.
#pragma once

#include <cstdint>
#include <string>

#include "stride/interface/gait.hpp"
#include "stride/interface/plan.hpp"
#include "stride/interface/planner_cycle.hpp"
#include "stride/model/model.hpp"
#include "stride/msg/messages.hpp"
#include "stride/planners/lip.hpp"
#include "stride/planners/robot.hpp"

namespace stride::planners {

struct NodeCounters {
  std::uint64_t plans_out{0};
  std::uint64_t failed_plans{0};  // cycles whose planner returned no fresh plan
  std::uint64_t late_stances{0};  // plans made past the stance's scheduled end
};

class LipPlannerNode {
 public:
  /// The planner and the model must outlive the node. Throws std::invalid_argument when the
  /// planner's stance duration is not the gait's T_st (one home of T_st: gait.yaml).
  LipPlannerNode(const model::RobotModel& robot, LipPlanner& planner,
                 const interface::GaitSettings& gait, double rate_hz,
                 double input_timeout_s = 0.25);

  void onSimClock(const msg::SimClock& clock) { cycle_.onSimClock(clock); }
  void onRobotState(const msg::RobotState& state, std::int64_t now_wall_ns);
  void onGaitState(const msg::GaitState& gait) { (void)cycle_.onGaitState(gait); }
  void onVelocityCommand(const msg::VelocityCommand& command) {
    (void)cycle_.onVelocityCommand(command);
  }

  /// Lockstep: the due tick's state and gait are in, so step() will plan.
  [[nodiscard]] bool readyToSolve() const { return cycle_.readyToPlan(); }
  /// One planner cycle; true when a plan (and, in lockstep, an ack) was produced.
  bool step(std::int64_t now_wall_ns);
  [[nodiscard]] const msg::LocomotionPlan& planMessage() const { return plan_msg_; }
  [[nodiscard]] const msg::LockstepAck& ackMessage() const { return cycle_.ack(); }
  [[nodiscard]] bool takeRepeatOwed() { return cycle_.takeRepeatOwed(); }
  [[nodiscard]] bool lockstep() const { return cycle_.lockstep(); }
  [[nodiscard]] bool clockSeen() const { return cycle_.clockSeen(); }

  [[nodiscard]] const msg::ServiceHealth& health() const { return health_.message(); }
  [[nodiscard]] bool healthChanged() { return health_.takeChanged(); }
  void setBusCounters(std::uint64_t rejected_invalid, std::uint64_t deadline_missed);

  [[nodiscard]] const LipPlan& plan() const { return plan_; }
  [[nodiscard]] const LipModel& lipModel() const { return lip_; }
  [[nodiscard]] const NodeCounters& counters() const { return counters_; }
  [[nodiscard]] std::string_view name() const { return planner_.name(); }
  [[nodiscard]] double rateHz() const { return cycle_.rateHz(); }

 private:
  void solve();

  LipPlanner& planner_;
  interface::GaitSettings gait_settings_;
  LipModel lip_;
  LipObserver observer_;
  interface::PlannerCycle cycle_;
  interface::HealthReport health_;
  LipPlan plan_{};
  interface::Plan plan_out_ {};
  msg::LocomotionPlan plan_msg_{};
  double last_yaw_{0.0};
  std::uint64_t rejected_{0};
  NodeCounters counters_{};
};

/// True when the quaternion of the state has unit norm (1e-3).
[[nodiscard]] bool unitQuaternion(const msg::RobotState& state);

}  // namespace stride::planners
