// The MPC planner as a bus service (the thin shell around the library): it subscribes RobotState,
// TerrainEstimate and VelocityCommand, and publishes LocomotionPlan and ServiceHealth. All planning
// logic stays in stride::mpc; this layer only observes, schedules and converts.
#pragma once

#include <array>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "stride/bus/bus.hpp"
#include "stride/model/model.hpp"
#include "stride/mpc/mpc.hpp"

namespace stride::mpc {

/// The interface contract of stride-mpc: topic names (from the bus table) and their roles.
struct ServiceContract {
  std::array<std::string_view, 3> subscribes;
  std::array<std::string_view, 2> publishes;
};
[[nodiscard]] ServiceContract mpcServiceContract();

/// The aSRBM state of the robot, from a RobotState and the model: CoM position and velocity
/// (composite CoM, J_com v), torso roll-pitch-yaw (yaw unwrapped near `yaw_hint`) and its rate
/// Θ̇ = E(Θ)⁻¹ R ω_B, and the stance foot's sole position and heading.
struct Observation {
  StateVector x{StateVector::Zero()};
  double stance_yaw{0.0};
  double time{0.0};
};
/// `q` and `v` are scratch of sizes nq and nv (resized when they are not, which allocates).
[[nodiscard]] Observation observeRobotState(const model::RobotModel& robot, model::RobotData& data,
                                            const msg::RobotState& state, int stance_foot,
                                            double yaw_hint, Eigen::VectorXd& q,
                                            Eigen::VectorXd& v);

class MpcService {
 public:
  MpcService(bus::Participant& participant, const MpcSettings& settings,
             const model::RobotModel& robot);

  /// One planner cycle at wall time `now`: take the newest inputs, solve on a new RobotState,
  /// publish the plan; report health. Returns true when a plan was published.
  bool cycle(std::chrono::steady_clock::time_point now);

  [[nodiscard]] const msg::ServiceHealth& health() const { return health_; }
  [[nodiscard]] const MpcPlan& plan() const { return plan_; }

 private:
  void publishHealth(msg::HealthMode mode, std::string_view reason, bool force);

  MpcSettings settings_;
  const model::RobotModel& robot_;
  model::RobotData data_;
  Eigen::VectorXd q_, v_;  // scratch (nq, nv)
  MpcModel model_;
  MpcWorkspace workspace_;
  MpcPlan plan_{};
  bus::Reader<msg::RobotState> state_in_;
  bus::Reader<msg::TerrainEstimate> terrain_in_;
  bus::Reader<msg::VelocityCommand> command_in_;
  bus::Writer<msg::LocomotionPlan> plan_out_;
  bus::Writer<msg::ServiceHealth> health_out_;
  msg::RobotState state_{};
  msg::TerrainEstimate terrain_msg_{};
  msg::LocomotionPlan plan_msg_{};
  msg::ServiceHealth health_{};
  bool have_state_{false};
  bool have_terrain_{false};
  VelocityCommand command_{};
  std::chrono::steady_clock::time_point last_state_rx_{};
  GaitPhase gait_{};
  bool gait_started_{false};
  double last_yaw_{0.0};
  msg::HealthMode last_mode_{msg::HealthMode::HEALTH_OK};
  long long cycles_{0};
};

}  // namespace stride::mpc
