// The plant as a node: a ScenarioRun with messages in and messages out, and the lockstep and
// realtime decisions, but no bus and no waiting (plant/app/service.cpp moves the messages, waits
// and paces).
//
// Lockstep (stride/interface/lockstep.hpp): the state of tick k goes out (and is re-sent while the
// plant waits; the app reports every copy's seq with statePublished); the tick may advance when
// the command writer has answered one of those copies (JointCommand.state_seq) and every service
// on the ack list that owes tick k has acked it. Realtime: the newest command is applied; one
// older than realtime.command_deadline_ms is a deadline miss and is held for grace_period_s, then
// the joints are damped.
//
// The node also records, for the run's summary, what the controller's GaitState says about the
// touchdowns (planned against actual) and what the planners' plans say about their solves.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "stride/interface/lockstep.hpp"
#include "stride/interface/time.hpp"
#include "stride/msg/messages.hpp"
#include "stride/plant/scenario_run.hpp"

namespace stride::plant {

/// The plant's two sensor messages from its own types (what PlantNode publishes; also for tests
/// and benchmarks that drive a Plant without a node). The RobotState goes through
/// stride::interface, the one conversion of the measured state.
void writeRobotState(const PlantState& state, msg::RobotState& out);
void writeHeightScan(const HeightScanData& scan, msg::HeightScan& out);

/// What the plant publishes after a tick (only the flagged ones are due).
struct PlantOutputs {
  bool state{false}, contacts{false}, clock{false}, scan{false}, velocity{false}, health{false};
  msg::RobotState state_msg{};
  msg::ContactWrenches contacts_msg{};
  msg::HeightScan scan_msg{};
  msg::SimClock clock_msg{};
  msg::VelocityCommand velocity_msg{};
  msg::ServiceHealth health_msg{};
};

class PlantNode {
 public:
  /// `robot` must outlive the node. Throws ScenarioError for a bad initial pose, and
  /// std::invalid_argument for too many ack services.
  PlantNode(const Scenario& scenario, const model::RobotModel& robot);

  [[nodiscard]] ScenarioRun& run() { return run_; }
  [[nodiscard]] const ScenarioRun& run() const { return run_; }
  [[nodiscard]] bool lockstep() const { return scenario_.mode == RunMode::kLockstep; }
  [[nodiscard]] bool finished() const { return run_.finished(); }

  // inputs
  void onJointCommand(const msg::JointCommand& command, interface::TimeNs now_wall);
  void onDisturbance(const msg::Disturbance& disturbance);
  void onLockstepAck(const msg::LockstepAck& ack);
  /// Lockstep: the app waited `waited_s` for `service`'s ack of this tick in vain (the service
  /// died, or its link is cut): step on without it, logged once, until it acks again.
  void dropAcker(const std::string& service, double waited_s);
  [[nodiscard]] std::uint64_t acksDropped() const { return acks_dropped_; }
  void onGaitState(const msg::GaitState& gait);
  void onPlan(const msg::LocomotionPlan& plan);

  // lockstep gate
  /// A copy of the current tick's RobotState went out with this seq.
  void statePublished(std::uint64_t seq);
  /// The command writer answered the current tick.
  [[nodiscard]] bool commandReady() const { return answered_; }
  /// Every service that owes the current tick has acked it.
  [[nodiscard]] bool acksReady() const;
  /// Who the tick waits for, for the timeout message ("" when nobody).
  [[nodiscard]] std::string waitingFor() const;

  /// Lockstep: advances one tick with the command that answered it.
  void stepLockstep();
  /// Realtime: advances one tick with the newest command, or the held one, or damping.
  void stepRealtime(interface::TimeNs now_wall);
  /// Realtime: whether a first command has arrived (the app waits for one, bounded).
  [[nodiscard]] bool haveCommand() const { return have_command_; }

  /// Fills the messages due after the current tick (the state always when `force_state`).
  void collectOutputs(bool force_state, double wall_seconds, PlantOutputs& out);

  /// The run's summary with the recorded gait and plans and the given deadline counts (e.g. the
  /// middleware's), written beside the log; returns the summary and its path in `path`.
  RunSummary finish(double wall_seconds, const std::string& end_reason,
                    const std::map<std::string, std::uint64_t>& extra_deadline_misses,
                    std::string& path);

  [[nodiscard]] std::uint64_t messagesIn() const { return messages_in_; }
  /// The mode and reason the next ServiceHealth carries.
  [[nodiscard]] msg::HealthMode healthMode() const { return health_mode_; }
  [[nodiscard]] const std::string& healthReason() const { return health_reason_; }

 private:
  void say(const std::string& line) const;

  Scenario scenario_;
  PlantModel model_;
  ScenarioRun run_;
  interface::AckGate acks_;
  std::uint64_t acks_dropped_{0};
  PlantCommand command_, incoming_, damping_;
  // lockstep: the seqs of the copies of this tick's state
  std::uint64_t first_seq_{0}, last_seq_{0};
  bool answered_{false};
  // lockstep: copies of a tick's state re-sent (all, and after tick 0), and commands answering a
  // tick already answered or an older one
  std::uint64_t state_resends_{0}, state_resends_after_start_{0}, ignored_answers_{0};
  // realtime
  bool have_command_{false};
  interface::TimeNs last_command_wall_ {
    0
  };
  bool stale_{false}, damping_on_{false};
  double stale_since_{0.0};             // s of sim time: when the held command missed its deadline
  std::vector<CommandGapRecord> gaps_;  // reserved: no allocation in the loop
  std::uint64_t hold_only_gaps_{0};
  msg::HealthMode health_mode_{msg::HealthMode::HEALTH_OK};
  std::string health_reason_;
  // velocity schedule publication
  std::size_t next_command_{0};
  bool have_published_command_{false};
  std::size_t published_command_{0};
  // recorder
  std::vector<TouchdownRecord> touchdowns_;
  std::vector<PlanRecord> plans_;
  std::uint64_t last_plan_tick_{~0ull};
  std::uint64_t recorded_steps_{0};
  msg::GaitState gait_{};
  std::uint64_t messages_in_{0}, messages_out_{0};
  double loop_time_us_{0.0};
};

}  // namespace stride::plant
