#include "stride/interface/state.hpp"

namespace stride::interface {

namespace layout = model::layout;

void readRobotState(const msg::RobotState& in, MeasuredState& out) {
  out.seq = in.header.seq;
  out.tick = in.tick;
  out.t = in.header.sim_time_ns;
  for (int i = 0; i < 3; ++i) {
    layout::basePosition(out.q)(i) = in.base_position[i];
    layout::baseLinearVelocity(out.v)(i) = in.base_linear_velocity[i];
    layout::baseAngularVelocity(out.v)(i) = in.base_angular_velocity[i];
  }
  for (int i = 0; i < 4; ++i) layout::baseQuaternionCoeffs(out.q)(i) = in.base_orientation[i];
  for (int j = 0; j < kNumJoints; ++j) {
    layout::jointPosition(out.q, j) = in.joint_position[j];
    layout::jointVelocity(out.v, j) = in.joint_velocity[j];
  }
  for (int f = 0; f < kNumFeet; ++f) {
    out.contact[f] = in.foot_contact[f];
    out.normal_force[f] = in.foot_normal_force[f];
  }
}

void writeRobotState(const MeasuredState& in, msg::RobotState& out) {
  out.header.sim_time_ns = in.t;
  out.tick = in.tick;
  for (int i = 0; i < 3; ++i) {
    out.base_position[i] = layout::basePosition(in.q)(i);
    out.base_linear_velocity[i] = layout::baseLinearVelocity(in.v)(i);
    out.base_angular_velocity[i] = layout::baseAngularVelocity(in.v)(i);
  }
  for (int i = 0; i < 4; ++i) out.base_orientation[i] = layout::baseQuaternionCoeffs(in.q)(i);
  for (int j = 0; j < kNumJoints; ++j) {
    out.joint_position[j] = layout::jointPosition(in.q, j);
    out.joint_velocity[j] = layout::jointVelocity(in.v, j);
  }
  for (int f = 0; f < kNumFeet; ++f) {
    out.foot_contact[f] = in.contact[f];
    out.foot_normal_force[f] = in.normal_force[f];
  }
}

void readJointCommand(const msg::JointCommand& in, JointCommandData& out) {
  out.state_seq = in.state_seq;
  out.t = in.header.sim_time_ns;
  out.pd_enabled = in.pd_enabled;
  for (int j = 0; j < kNumJoints; ++j) {
    out.torque(j) = in.torque[j];
    out.q_des(j) = in.q_des[j];
    out.qd_des(j) = in.qd_des[j];
    out.kp(j) = in.kp[j];
    out.kd(j) = in.kd[j];
  }
}

void writeJointCommand(const JointCommandData& in, msg::JointCommand& out) {
  out.header.sim_time_ns = in.t;
  out.state_seq = in.state_seq;
  out.pd_enabled = in.pd_enabled;
  for (int j = 0; j < kNumJoints; ++j) {
    out.torque[j] = in.torque(j);
    out.q_des[j] = in.q_des(j);
    out.qd_des[j] = in.qd_des(j);
    out.kp[j] = in.kp(j);
    out.kd[j] = in.kd(j);
  }
}

}  // namespace stride::interface
