// The whole-body controller as a node: plain logic with messages in and messages out, no bus
// (services/wbc/app/run.cpp moves the messages). It owns the gait state machine
// (stride/interface/gait.hpp) and answers every RobotState with a GaitState and a JointCommand.
//
// Modes (visible in ServiceHealth):
//   kTracking      walking: a plan is tracked on the gait's stance                HEALTH_OK
//   kStanding      double support: standing balance (no walk requested, or       HEALTH_OK
//                  weight shift before the first lift-off)
//   kNoPlan        plans lost: no plan newer than safety.plan_stale_s (or past     HEALTH_DEGRADED
//                  the last plan's horizon): the step is finished on what is left
//                  of the last plan (frozen at its horizon's end), then standing
//                  until a fresh plan comes; walking then resumes as commanded.
//                  Also: walking without any plan yet (a swing with no plan)
//   kQpFallback    the QP failed: gravity compensation + joint damping            HEALTH_DEGRADED
//   kInvalidState  the RobotState held NaN/inf or a bad quaternion: damping       HEALTH_DEGRADED
//   kStateStale    no RobotState for safety.state_stale_s (realtime only): damping HEALTH_SAFE_STOP
//
// Lockstep: a plan announces the tick of the next one (LocomotionPlan.next_observation_tick);
// planMissingFor(state) tells the app to wait for it before answering a newer state, so that the
// plan used at every tick depends on the messages only (stride/interface/lockstep.hpp). A plan
// solved from the state of tick k is applied from tick k + 1 at the earliest.
#pragma once

#include <cstdint>
#include <string>

#include "stride/interface/command.hpp"
#include "stride/interface/gait.hpp"
#include "stride/interface/lockstep.hpp"
#include "stride/interface/plan.hpp"
#include "stride/interface/state.hpp"
#include "stride/interface/time.hpp"
#include "stride/msg/messages.hpp"
#include "stride/wbc/plan_reference.hpp"
#include "stride/wbc/tsc.hpp"
#include "stride/wbc/wrench_observer.hpp"

namespace stride::wbc {

enum class ServiceMode : std::uint8_t {
  kStarting,
  kTracking,
  kStanding,
  kNoPlan,
  kQpFallback,
  kInvalidState,
  kStateStale
};
[[nodiscard]] const char* toString(ServiceMode mode);

class WbcNode {
 public:
  WbcNode(const model::RobotModel& model, const TscSettings& settings,
          const interface::GaitSettings& gait, std::string name = "wbc");

  /// The plant's clock: lockstep or realtime (no stale watchdog in lockstep).
  void onSimClock(const msg::SimClock& clock);
  /// A plan arrived. Plans with NaN, and plans older than the one held, are rejected and counted.
  void onPlan(const msg::LocomotionPlan& plan);
  void onVelocityCommand(const msg::VelocityCommand& command);

  /// An external wrench about the CoM (world frame) the controller's dynamics should include.
  void setExternalWrench(const Eigen::Vector3d& force, const Eigen::Vector3d& torque) {
    external_force_ = force;
    external_torque_ = torque;
  }

  /// Lockstep only: true while a plan the planner announced for a tick before this state's has
  /// not arrived (the app waits for it, bounded, before calling onRobotState).
  [[nodiscard]] bool planMissingFor(const msg::RobotState& state) const;
  /// Lockstep only: the app waited its bound for an announced plan that did not come (the planner
  /// died). No plan is awaited again until one arrives; the plans-lost path takes over.
  void planWaitTimedOut();
  /// Lockstep, with a planner in the stack (`stride-wbc --await-first-plan`): the first plan,
  /// solved from tick 0, is announced by no earlier plan; once tick 0 is answered, planMissingFor
  /// is true until it arrives. Across hosts the planner's plans can reach this controller later
  /// than the plant's first states (DDS discovery), and a walk that started on a later tick made
  /// two lockstep runs differ. Only a run this controller joined at tick 0 waits.
  void awaitFirstPlan(bool on) { await_first_plan_ = on; }

  /// A RobotState arrived at wall time now_ns. Always produces the command that answers it
  /// (state_seq = state.header.seq), also when the state is rejected; gaitState() is the gait
  /// state of that tick, to be published before the command.
  const msg::JointCommand& onRobotState(const msg::RobotState& state, std::int64_t now_ns);
  [[nodiscard]] const msg::GaitState& gaitState() const { return gait_msg_; }

  /// The realtime watchdog: when the last RobotState is older than safety.state_stale_s at now_ns
  /// (and the run is not lockstep), switches to kStateStale and returns true with the
  /// joint-damping command (state_seq = 0: it answers no state) in `command`.
  bool checkStale(std::int64_t now_ns, msg::JointCommand& command);

  [[nodiscard]] msg::ServiceHealth health() const;
  [[nodiscard]] ServiceMode mode() const { return mode_; }
  [[nodiscard]] const std::string& reason() const { return reason_; }
  [[nodiscard]] const TscWorkspace& workspace() const { return ws_; }
  [[nodiscard]] const TaskSpaceController& controller() const { return controller_; }
  [[nodiscard]] const TscReference& reference() const { return ref_; }
  [[nodiscard]] const interface::GaitState& gait() const { return gait_.state(); }
  [[nodiscard]] const PlanTracker& tracker() const { return tracker_; }
  [[nodiscard]] const ExternalWrenchObserver& wrenchObserver() const { return wrench_observer_; }
  [[nodiscard]] bool lockstep() const { return time_mode_ == interface::TimeMode::kLockstep; }
  [[nodiscard]] std::uint64_t commandsOut() const { return messages_out_; }
  [[nodiscard]] std::uint64_t plansRejected() const { return plans_rejected_; }
  /// Times the plans were lost (fresh → none fresh), whether they are lost now, and the sim
  /// seconds spent without them in the gaps that ended.
  [[nodiscard]] std::uint64_t planLosses() const { return plan_losses_; }
  [[nodiscard]] bool plansLost() const { return plans_lost_; }
  /// The fallback stepper's plan of the last single-support tick without plans.
  [[nodiscard]] const interface::Plan& fallbackPlan() const { return fallback_plan_; }
  [[nodiscard]] double plansLostSeconds() const { return plans_lost_seconds_; }

  /// Counters of the bus endpoints (messages dropped by the bus's finite check, deadline misses),
  /// reported in ServiceHealth next to the node's own.
  void setBusCounters(std::uint64_t rejected_invalid, std::uint64_t deadline_missed) {
    rejected_at_bus_ = rejected_invalid;
    deadline_missed_ = deadline_missed;
  }

 private:
  void setMode(ServiceMode mode, const char* why);
  /// Whether the held plan is fresh at t; counts a loss and logs a return.
  bool updatePlanFreshness(interface::TimeNs t);
  /// The fallback stepper's plan for this single-support tick (fallback_plan_).
  void buildFallbackPlan(const interface::GaitState& gait, interface::TimeNs t);
  void fillCommand(const TscSolution& solution, std::uint64_t state_seq, std::int64_t sim_time_ns);
  void dampingCommand(std::uint64_t state_seq, std::int64_t sim_time_ns, msg::JointCommand& cmd);
  TscReference doubleSupportReference(const interface::GaitState& gait, interface::TimeNs t);

  TaskSpaceController controller_;
  TscWorkspace ws_;
  PlanTracker tracker_;
  interface::GaitStateMachine gait_;
  ExternalWrenchObserver wrench_observer_;
  SwingShape swing_shape_{};
  Eigen::Vector3d external_force_{Eigen::Vector3d::Zero()},
      external_torque_{Eigen::Vector3d::Zero()};
  TscReference ref_;
  std::string name_;
  // inputs
  interface::TimeMode time_mode_ {
    interface::TimeMode::kUnknown
  };
  interface::MeasuredState state_ {};
  interface::Plan plan_ {};
  bool has_plan_{false};
  interface::ScheduledInput plan_schedule_ {};
  bool plans_lost_{false};
  std::uint64_t steps_at_loss_{0};
  interface::Plan fallback_plan_{};
  interface::TimeNs plans_lost_since_{0};
  std::uint64_t plan_losses_{0};
  double plans_lost_seconds_{0.0};
  interface::VelocityCommandSchedule commands_ {};
  // standing
  double standing_height_{0.0};
  bool standing_latched_{false};
  interface::GaitMode last_gait_mode_ {
    interface::GaitMode::kStanding
  };
  interface::TimeNs stand_blend_start_ {
    0
  };
  Eigen::Vector3d stand_blend_from_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d stand_blend_from_velocity_{Eigen::Vector3d::Zero()};
  bool stand_blend_{false};
  // standing after lost plans: the CoM's target offset from the support centre (latched at the
  // stand's start; carried into the next weight shift), and the one in use this tick
  Eigen::Vector2d stand_offset_latched_{Eigen::Vector2d::Zero()};
  Eigen::Vector2d stand_offset_{Eigen::Vector2d::Zero()};
  // outputs
  ServiceMode mode_{ServiceMode::kStarting};
  std::string reason_{"no RobotState yet"};
  msg::JointCommand command_{};
  bool answered_{false};          // command_ answers the tick of state_ (lockstep repeats)
  bool await_first_plan_{false};  // awaitFirstPlan
  msg::GaitState gait_msg_{};
  Eigen::VectorXd q_, v_;
  std::int64_t last_state_wall_ns_{0};
  std::int64_t last_state_sim_ns_{0};
  std::uint64_t messages_in_{0}, messages_out_{0}, rejected_invalid_{0}, rejected_at_bus_{0},
      deadline_missed_{0}, fallbacks_{0}, plans_rejected_{0};
  double loop_time_us_{0.0};
};

}  // namespace stride::wbc
