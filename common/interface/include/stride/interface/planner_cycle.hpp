// When a planner service plans, and from what: the part of the protocol every planner shares (the
// MPC and the baselines WMG and H-LIP; docs/gait.md "Lockstep").
//
// A planner holds the newest RobotState, the GaitState of the controller and the operator's
// velocity commands, and decides at each cycle whether to plan:
//   lockstep  at the first tick at or after each due tick (every 1/rate of sim time), once the
//             RobotState of that tick and the GaitState of the same tick are in. After planning,
//             the plan announces the tick of the next one and the LockstepAck tells the plant which
//             tick to wait for next. A re-sent state of a tick already planned (the plant re-sends
//             while it waits) asks for the same plan and ack again (takeRepeatOwed).
//   realtime  on every cycle (the app paces it at rate of wall time) from the newest state and
//             gait, unless the state is older than input_timeout of wall time.
// Nothing here knows what the planner computes; the node calls planned() after it has.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "stride/interface/command.hpp"
#include "stride/interface/gait.hpp"
#include "stride/interface/lockstep.hpp"
#include "stride/interface/state.hpp"
#include "stride/msg/messages.hpp"

namespace stride::interface {

class PlannerCycle {
 public:
  enum class Verdict : std::uint8_t {
    kPlan,        // plan now from state() and gait()
    kWait,        // lockstep: not due, or the due tick's inputs are not all in
    kNoState,     // no RobotState yet
    kNoGait,      // no GaitState yet (or, in lockstep, not yet the state's tick)
    kStaleState,  // realtime: the newest state is older than input_timeout_s
    kNothingNew,  // realtime: no state since the last plan
  };

  /// `name` is the ack's service name (the plant's --ack-from list).
  PlannerCycle(std::string name, double rate_hz, double input_timeout_s);

  void onSimClock(const msg::SimClock& clock);
  /// Each returns false when the message is rejected (a non-finite entry) or older than the one
  /// held (then ignored).
  bool onRobotState(const msg::RobotState& state, TimeNs now_wall);
  bool onGaitState(const msg::GaitState& gait);
  bool onVelocityCommand(const msg::VelocityCommand& command);

  [[nodiscard]] bool lockstep() const { return lockstep_; }
  [[nodiscard]] bool clockSeen() const { return clock_seen_; }
  /// Lockstep: the due tick's state and gait are in.
  [[nodiscard]] bool readyToPlan() const;
  /// What this cycle should do; `stale_age_s` (realtime) is the state's age when kStaleState.
  [[nodiscard]] Verdict poll(TimeNs now_wall, double* stale_age_s = nullptr) const;
  /// The plan from state() is made: the next due tick is set and, in lockstep, the ack filled.
  void planned();
  /// Lockstep: true once after the plant re-sent the state of a tick already planned.
  [[nodiscard]] bool takeRepeatOwed() {
    const bool owed = repeat_owed_;
    repeat_owed_ = false;
    return owed;
  }

  [[nodiscard]] const MeasuredState& state() const { return state_; }
  [[nodiscard]] const GaitState& gait() const { return gait_; }
  /// The operator's command in force at the held state's time.
  [[nodiscard]] const VelocityCommand& command() { return commands_.at(state_.t); }
  /// Lockstep: the tick of the next plan (what LocomotionPlan.next_observation_tick announces);
  /// 0 in realtime.
  [[nodiscard]] std::uint64_t nextPlanTick() const { return lockstep_ ? next_tick_ : 0; }
  [[nodiscard]] const msg::LockstepAck& ack() const { return ack_; }
  [[nodiscard]] std::uint64_t rejected() const { return rejected_; }
  [[nodiscard]] std::uint64_t messagesIn() const { return messages_in_; }
  [[nodiscard]] double rateHz() const { return rate_hz_; }

 private:
  std::string name_;
  double rate_hz_;
  double input_timeout_s_;
  bool lockstep_{false};
  bool clock_seen_{false};
  double step_s_{0.001};
  MeasuredState state_{};
  bool have_state_{false};
  bool state_planned_{false};
  bool repeat_owed_{false};
  TimeNs last_state_wall_{0};
  GaitState gait_{};
  bool have_gait_{false};
  VelocityCommandSchedule commands_{};
  std::uint64_t next_tick_{0};
  msg::LockstepAck ack_{};
  std::uint64_t rejected_{0}, messages_in_{0};
};

/// The stance a planner plans for, from the gait at sim time `now`:
///   walking       the stance foot and its real touchdown;
///   weight shift  the first stance foot, starting at the planned lift-off;
///   standing      the first stance foot, as if the weight shift began now.
struct PlannedStance {
  int foot{0};
  TimeNs start{0};
};
[[nodiscard]] PlannedStance plannedStance(const GaitState& gait, const GaitSettings& settings,
                                          TimeNs now);

/// A service's ServiceHealth with a mode that logs its changes (one line on stderr per change)
/// and says when a heartbeat is due at once.
class HealthReport {
 public:
  explicit HealthReport(std::string_view service);
  void set(msg::HealthMode mode, std::string_view reason);
  /// True once after each change of mode.
  [[nodiscard]] bool takeChanged() {
    const bool c = changed_;
    changed_ = false;
    return c;
  }
  [[nodiscard]] msg::ServiceHealth& message() { return health_; }
  [[nodiscard]] const msg::ServiceHealth& message() const { return health_; }

 private:
  std::string name_;
  msg::ServiceHealth health_{};
  msg::HealthMode last_mode_{msg::HealthMode::HEALTH_OK};
  bool changed_{false};
};

}  // namespace stride::interface
