// The messages of the robot standing still in its nominal posture: a RobotState, and the joint-PD
// stand-in for a controller as a JointCommand. Link stride::model and stride::msg.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>

#include "stride/msg/messages.hpp"
#include "stride/test_support/robot.hpp"

namespace stride::test_support {

/// A RobotState of the robot at rest in its nominal configuration (soles on z = 0), both feet in
/// contact, at sim time `sim_time_ns` (tick = the 1 ms tick of that time) with header seq `seq`.
inline msg::RobotState nominalRobotState(std::int64_t sim_time_ns, std::uint64_t seq = 0) {
  const model::RobotModel& r = robotModel();
  const Eigen::VectorXd& q = r.nominalConfiguration();
  msg::RobotState s;
  for (int i = 0; i < 3; ++i) s.base_position[static_cast<std::size_t>(i)] = q(i);
  for (int i = 0; i < 4; ++i) s.base_orientation[static_cast<std::size_t>(i)] = q(3 + i);
  for (int j = 0; j < r.numJoints(); ++j) s.joint_position[static_cast<std::size_t>(j)] = q(7 + j);
  s.foot_contact = {true, true};
  s.header.sim_time_ns = sim_time_ns;
  s.header.seq = seq;
  s.tick = static_cast<std::uint64_t>(sim_time_ns / 1'000'000);
  return s;
}

/// The joint-PD stand-in for a controller, as a JointCommand: hold the nominal posture with the
/// plant's joint PD (kp N m/rad, kd N m s/rad on every joint, no feed-forward torque). kp 400,
/// kd 8 hold the 24 kg robot standing on its line feet; kp 150 does not (the ankle-knee-hip chain
/// is then softer than gravity's destabilising stiffness, m g h ≈ 150 N m/rad).
inline msg::JointCommand nominalJointPdCommand(double kp = 400.0, double kd = 8.0) {
  const model::RobotModel& r = robotModel();
  msg::JointCommand c{};
  c.pd_enabled = true;
  for (int j = 0; j < r.numJoints(); ++j) {
    const auto i = static_cast<std::size_t>(j);
    c.q_des[i] = r.nominalConfiguration()(7 + j);
    c.kp[i] = kp;
    c.kd[i] = kd;
  }
  return c;
}

}  // namespace stride::test_support
