// The measured robot state and the joint command as the controllers see them, and their messages.
//
//   msg::RobotState   <->  MeasuredState {seq, tick, t, q, v, contact, normal force}
//   msg::JointCommand <->  JointCommandData {answers, τ, PD terms}
//
// q and v follow common/model's layout (stride/model/layout.hpp). The message arrays are fixed at
// the MIT Humanoid's 18 joints, so the neutral types are fixed-size too and copying them never
// allocates.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "stride/interface/time.hpp"
#include "stride/model/layout.hpp"
#include "stride/msg/messages.hpp"

namespace stride::interface {

inline constexpr int kNumJoints = 18;  // the message contract's joint count
inline constexpr int kNq = model::layout::nq(kNumJoints);
inline constexpr int kNv = model::layout::nv(kNumJoints);
inline constexpr int kNumFeet = 2;  // 0 right, 1 left

using ConfigurationVector = Eigen::Matrix<double, kNq, 1>;
using VelocityVector = Eigen::Matrix<double, kNv, 1>;
using JointVector = Eigen::Matrix<double, kNumJoints, 1>;

/// The plant's measurement at one tick.
struct MeasuredState {
  std::uint64_t seq{0};   // header.seq of the RobotState (what a JointCommand answers)
  std::uint64_t tick{0};  // plant integration step
  TimeNs t{0};            // sim time
  ConfigurationVector q{ConfigurationVector::Zero()};  // (nq) [p_WB, (w, x, y, z), q_a]
  VelocityVector v{VelocityVector::Zero()};            // (nv) [v_B, ω_B, q̇_a]
  std::array<bool, kNumFeet> contact{};                // any contact point on the sole line
  std::array<double, kNumFeet> normal_force{};         // N, the sole's load cell
};

void readRobotState(const msg::RobotState& in, MeasuredState& out);
/// Fills every field but header.seq and header.wall_time_ns (the bus writer stamps them).
void writeRobotState(const MeasuredState& in, msg::RobotState& out);

/// Torques with optional joint PD terms, evaluated by the plant at its own rate:
/// τ = torque + kp (q_des − q) + kd (qd_des − q̇), clamped at the model's efforts.
struct JointCommandData {
  std::uint64_t state_seq{0};  // the RobotState it answers (0: none, e.g. a watchdog command)
  TimeNs t{0};                 // sim time of that state
  JointVector torque{JointVector::Zero()};
  bool pd_enabled{false};
  JointVector q_des{JointVector::Zero()};
  JointVector qd_des{JointVector::Zero()};
  JointVector kp{JointVector::Zero()};
  JointVector kd{JointVector::Zero()};
};

void readJointCommand(const msg::JointCommand& in, JointCommandData& out);
/// Fills every field but header.seq, header.wall_time_ns and header.source_id.
void writeJointCommand(const JointCommandData& in, msg::JointCommand& out);

}  // namespace stride::interface
