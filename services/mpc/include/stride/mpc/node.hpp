// The MPC as a node: plain logic with messages in and messages out, no bus (services/mpc/app moves
// the messages). It plans from a RobotState and the GaitState of the same tick: the contact
// schedule (the paper's η and the stages of δc) starts from the gait's real events.
//
// Timing (docs/mpc.md "The service"):
//   lockstep  solves at every period of sim time (rate_hz): at the first tick at or after each
//             due tick, once the RobotState and the GaitState of that tick are in. The plan
//             announces the tick of the next one, and the LockstepAck tells the plant the next
//             tick to wait for. Nothing is judged by the wall clock.
//   realtime  the app calls step() at rate_hz of wall time; the newest state and gait are used,
//             and a RobotState older than input_timeout_s of wall time is stale.
// Health: DEGRADED with a reason while waiting for inputs, on stale input, when the terrain
// estimate is missing or stale (the plane of the stance foot at touchdown is used instead), and
// when the QP fails (the previous plan is shifted).
#pragma once

#include <cstdint>
#include <string>

#include "stride/interface/command.hpp"
#include "stride/interface/gait.hpp"
#include "stride/interface/plan.hpp"
#include "stride/interface/state.hpp"
#include "stride/interface/terrain.hpp"
#include "stride/model/model.hpp"
#include "stride/mpc/delay_compensation.hpp"
#include "stride/mpc/mpc.hpp"
#include "stride/msg/messages.hpp"
#include "stride/perception/terrain_planes.hpp"

namespace stride::mpc {

/// The aSRBM state of the robot from a measured state and the model: CoM position and velocity
/// (composite CoM, J_com v), torso roll-pitch-yaw (yaw unwrapped near `yaw_hint`) and its rate
/// Θ̇ = E(Θ)⁻¹ R ω_B, and the stance foot's sole position and heading.
struct Observation {
  StateVector x{StateVector::Zero()};
  double stance_yaw{0.0};
  double time{0.0};
};
/// `q` and `v` are scratch of sizes nq and nv (resized when they are not, which allocates).
[[nodiscard]] Observation observeState(const model::RobotModel& robot, model::RobotData& data,
                                       const interface::MeasuredState& state, int stance_foot,
                                       double yaw_hint, Eigen::VectorXd& q, Eigen::VectorXd& v);

/// The gait phase the MPC plans for, from the gait state machine's state at sim time `now`:
/// walking: the stance and its real touchdown time; weight shift: the first stance, starting at
/// the planned lift-off; standing: as if the weight shift began now.
[[nodiscard]] GaitPhase gaitPhaseOf(const interface::GaitState& gait,
                                    const interface::GaitSettings& settings, double now);

class MpcNode {
 public:
  MpcNode(const MpcSettings& settings, const interface::GaitSettings& gait,
          const model::RobotModel& robot, std::string name = "mpc");

  void onSimClock(const msg::SimClock& clock);
  void onRobotState(const msg::RobotState& state, std::int64_t now_wall_ns);
  void onGaitState(const msg::GaitState& gait);
  void onVelocityCommand(const msg::VelocityCommand& command);
  void onTerrain(const msg::TerrainEstimate& terrain);

  /// An external wrench about the CoM (world frame) for the next solves' dynamics (e.g. an
  /// estimate of a persistent push); zero by default.
  void setExternalWrench(const Vec3& force, const Vec3& torque) {
    external_force_ = force;
    external_torque_ = torque;
  }

  /// Lockstep: a due tick's state and gait are in (and, on perception's terrain, the estimate of
  /// every scan announced at or before that tick), so step() will solve.
  [[nodiscard]] bool readyToSolve() const;
  /// Lockstep, terrain_source estimate: how long of wall time a solve waits for an announced
  /// TerrainEstimate before it plans without it (below the plant's 5 s lockstep.timeout_s, so the
  /// plant does not drop this service while perception is the one that is gone).
  static constexpr double kTerrainWaitS = 1.0;
  /// Lockstep: the tick step() is waiting on (0 before the first state).
  [[nodiscard]] std::uint64_t pendingTick() const { return state_.tick; }

  /// One planner cycle. Lockstep: solves when readyToSolve(). Realtime: solves on the newest state
  /// unless it is stale. Returns true when a plan (and, in lockstep, an ack) was produced.
  bool step(std::int64_t now_wall_ns);
  [[nodiscard]] const msg::LocomotionPlan& planMessage() const { return plan_msg_; }
  [[nodiscard]] const msg::LockstepAck& ackMessage() const { return ack_msg_; }
  /// Lockstep: true once after the plant re-sent the state of a tick this node already solved
  /// (it re-sends while it waits, e.g. for an ack that went out before its reader matched the
  /// writer): the app then sends the same plan and ack again. Idempotent at both readers.
  [[nodiscard]] bool takeRepeatOwed() {
    const bool owed = repeat_owed_;
    repeat_owed_ = false;
    return owed;
  }
  [[nodiscard]] bool lockstep() const { return time_mode_ == interface::TimeMode::kLockstep; }

  [[nodiscard]] const msg::ServiceHealth& health() const { return health_; }
  /// True when the mode changed since the last call (a heartbeat is due at once).
  [[nodiscard]] bool healthChanged();
  [[nodiscard]] const MpcPlan& plan() const { return plan_; }
  [[nodiscard]] const MpcWorkspace& workspace() const { return workspace_; }
  [[nodiscard]] std::uint64_t solves() const { return solves_; }
  /// Delay compensation (MpcSettings::delay_compensation_s): the stance the last solve planned
  /// from (at the observation + d), and the touchdowns the predictions crossed so far.
  [[nodiscard]] const GaitPhase& plannedGait() const { return predicted_gait_; }
  [[nodiscard]] std::uint64_t predictedTouchdowns() const { return predicted_touchdowns_; }
  [[nodiscard]] std::uint64_t terrainFallbacks() const { return terrain_fallbacks_; }
  /// Lockstep: solves that stopped waiting for an announced TerrainEstimate (kTerrainWaitS).
  [[nodiscard]] std::uint64_t terrainWaitsGivenUp() const { return terrain_waits_given_up_; }
  /// terrain_source estimate: where the last solve's plane came from (landing, stance, fallback).
  [[nodiscard]] perception::StepPlaneSource terrainSource() const { return terrain_source_used_; }
  void setBusCounters(std::uint64_t rejected_invalid, std::uint64_t deadline_missed) {
    health_.rejected_invalid = rejected_invalid + rejected_;
    health_.deadline_missed = deadline_missed;
  }

 private:
  void solve(std::int64_t now_wall_ns);
  /// Lockstep, terrain_source estimate: an estimate announced for a scan at or before the state's
  /// tick (or, before any, the first one) has not arrived, and the wait for it was not given up.
  [[nodiscard]] bool terrainMissing() const;
  void setHealth(msg::HealthMode mode, std::string_view reason);

  MpcSettings settings_;
  interface::GaitSettings gait_settings_;
  const model::RobotModel& robot_;
  std::string name_;
  model::RobotData data_;
  Eigen::VectorXd q_, v_;  // scratch (nq, nv)
  MpcModel model_;
  MpcWorkspace workspace_;
  MpcPlan plan_{};
  PlanHistory history_{};  // the last plans: the wrench in force over the delay window
  GaitPhase predicted_gait_{};
  std::uint64_t predicted_touchdowns_{0};
  interface::Plan plan_out_ {};
  // inputs
  interface::TimeMode time_mode_ {
    interface::TimeMode::kUnknown
  };
  double step_s_{0.001};
  interface::MeasuredState state_ {};
  bool have_state_{false};
  bool state_solved_{false};
  bool repeat_owed_{false};
  std::int64_t last_state_wall_ns_{0};
  interface::GaitState gait_ {};
  bool have_gait_{false};
  interface::VelocityCommandSchedule commands_ {};
  // lockstep: a solve at tick t waits for the estimate of every scan announced at or before t
  // (docs/gait.md "Perception in the handshake")
  interface::TerrainEstimate terrain_ {};
  bool have_terrain_{false};
  bool terrain_waiting_{false};
  std::int64_t terrain_wait_start_ns_{0};   // wall time the current wait began
  std::uint64_t terrain_given_up_tick_{0};  // the announced scan tick no longer waited for
  bool terrain_first_given_up_{false};
  std::uint64_t terrain_waits_given_up_{0};
  perception::StepPlaneSource terrain_source_used_{perception::StepPlaneSource::kKinematics};
  bool terrain_on_fallback_{false};
  std::uint64_t next_solve_tick_{0};
  Vec3 external_force_{Vec3::Zero()}, external_torque_{Vec3::Zero()};
  double last_yaw_{0.0};
  // outputs
  msg::LocomotionPlan plan_msg_{};
  msg::LockstepAck ack_msg_{};
  msg::ServiceHealth health_{};
  msg::HealthMode last_mode_{msg::HealthMode::HEALTH_OK};
  bool mode_changed_{false};
  std::uint64_t solves_{0}, rejected_{0}, terrain_fallbacks_{0};
};

}  // namespace stride::mpc
