// The whole-body controller service as plain logic: RobotState and LocomotionPlan in, JointCommand
// and ServiceHealth out. No DDS here; services/wbc/src/main.cpp wires it to stride::bus.
//
// Modes (visible in ServiceHealth):
//   kTracking      a fresh plan is tracked                                   HEALTH_OK
//   kStanding      no plan, or the plan's horizon has passed: standing balance  HEALTH_DEGRADED
//                  (CoM over the support polygon, torso level)
//   kQpFallback    the QP failed: gravity compensation + joint damping        HEALTH_DEGRADED
//   kInvalidState  the RobotState held NaN/inf or a bad quaternion: damping   HEALTH_DEGRADED
//   kStateStale    no RobotState for longer than safety.state_stale_s: damping HEALTH_SAFE_STOP
#pragma once

#include <cstdint>
#include <string>

#include "stride/msg/messages.hpp"
#include "stride/wbc/plan_reference.hpp"
#include "stride/wbc/tsc.hpp"

namespace stride::wbc {

enum class ServiceMode : std::uint8_t {
  kStarting,
  kTracking,
  kStanding,
  kQpFallback,
  kInvalidState,
  kStateStale
};
[[nodiscard]] const char* toString(ServiceMode mode);

/// RobotState → (q, v) in the model's convention; q is (nq), v is (nv).
void stateToModel(const msg::RobotState& state, Eigen::Ref<Eigen::VectorXd> q,
                  Eigen::Ref<Eigen::VectorXd> v);

class WbcService {
 public:
  WbcService(const model::RobotModel& model, const TscSettings& settings, std::string name = "wbc");

  /// A RobotState arrived at wall time now_ns (CLOCK_MONOTONIC). Always produces the command that
  /// answers it (state_seq = state.header.seq), also when the state is rejected.
  const msg::JointCommand& onRobotState(const msg::RobotState& state, std::int64_t now_ns);

  /// A plan arrived. Plans with NaN are rejected and counted.
  void onPlan(const msg::LocomotionPlan& plan);

  /// The watchdog: when the last RobotState is older than safety.state_stale_s at now_ns (and
  /// the run is not lockstep), switches to kStateStale and returns true with the joint-damping
  /// command (state_seq = 0: it answers no state) in `command`.
  bool checkStale(std::int64_t now_ns, msg::JointCommand& command);

  /// In lockstep the plant waits for every participant, so a quiet state stream is not a fault.
  void setLockstep(bool lockstep) { lockstep_ = lockstep; }

  [[nodiscard]] msg::ServiceHealth health() const;
  [[nodiscard]] ServiceMode mode() const { return mode_; }
  [[nodiscard]] const std::string& reason() const { return reason_; }
  [[nodiscard]] const TscWorkspace& workspace() const { return ws_; }
  [[nodiscard]] const TaskSpaceController& controller() const { return controller_; }
  [[nodiscard]] const TscReference& reference() const { return ref_; }
  [[nodiscard]] std::uint64_t commandsOut() const { return messages_out_; }

  /// Counters of the bus endpoints (messages dropped by the bus's finite check, deadline misses),
  /// reported in ServiceHealth next to the service's own.
  void setBusCounters(std::uint64_t rejected_invalid, std::uint64_t deadline_missed) {
    rejected_at_bus_ = rejected_invalid;
    deadline_missed_ = deadline_missed;
  }

 private:
  void setMode(ServiceMode mode, const char* why);
  void fillCommand(const TscSolution& solution, std::uint64_t state_seq, std::int64_t sim_time_ns);
  void dampingCommand(std::uint64_t state_seq, std::int64_t sim_time_ns, msg::JointCommand& cmd);

  TaskSpaceController controller_;
  TscWorkspace ws_;
  PlanTracker tracker_;
  TscReference ref_;
  std::string name_;
  msg::LocomotionPlan plan_{};
  bool has_plan_{false};
  double standing_height_{0.0};
  bool standing_latched_{false};
  bool lockstep_{false};
  ServiceMode mode_{ServiceMode::kStarting};
  std::string reason_{"no RobotState yet"};
  msg::JointCommand command_{};
  Eigen::VectorXd q_, v_;
  std::int64_t last_state_wall_ns_{0};
  std::int64_t last_state_sim_ns_{0};
  std::uint64_t messages_in_{0}, messages_out_{0}, rejected_invalid_{0}, rejected_at_bus_{0},
      deadline_missed_{0}, fallbacks_{0};
  double loop_time_us_{0.0};
};

}  // namespace stride::wbc
