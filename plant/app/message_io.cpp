#include "message_io.hpp"

#include <algorithm>
#include <cmath>

namespace stride::plant::io {
namespace {
template <class Msg>
void stamp(Msg& m, double sim_time) {
  m.header.sim_time_ns = toNs(sim_time);
  m.header.source_id.assign(kSourceId);
}
void copy3(const Eigen::Vector3d& v, std::array<double, 3>& out) {
  for (int i = 0; i < 3; ++i) out[static_cast<size_t>(i)] = v(i);
}
}  // namespace

void writeRobotState(const PlantState& s, msg::RobotState& out) {
  stamp(out, s.time);
  out.tick = s.tick;
  for (size_t i = 0; i < 3; ++i) out.base_position[i] = s.q(static_cast<int>(i));
  for (size_t i = 0; i < 4; ++i) out.base_orientation[i] = s.q(3 + static_cast<int>(i));
  for (size_t i = 0; i < 3; ++i) {
    out.base_linear_velocity[i] = s.v(static_cast<int>(i));
    out.base_angular_velocity[i] = s.v(3 + static_cast<int>(i));
  }
  const size_t nj = std::min<size_t>(out.joint_position.size(), static_cast<size_t>(s.tau.size()));
  for (size_t j = 0; j < nj; ++j) {
    out.joint_position[j] = s.q(7 + static_cast<int>(j));
    out.joint_velocity[j] = s.v(6 + static_cast<int>(j));
  }
  for (size_t f = 0; f < 2; ++f) out.foot_contact[f] = s.feet[f].in_contact;
}

bool readJointCommand(const msg::JointCommand& in, PlantCommand& c) {
  const auto nj = static_cast<size_t>(c.torque.size());
  if (nj != in.torque.size()) return false;
  for (size_t j = 0; j < nj; ++j) {
    const int k = static_cast<int>(j);
    c.torque(k) = in.torque[j];
    c.q_des(k) = in.q_des[j];
    c.qd_des(k) = in.qd_des[j];
    c.kp(k) = in.kp[j];
    c.kd(k) = in.kd[j];
  }
  c.pd_enabled = in.pd_enabled;
  return true;
}

void writeJointCommand(const PlantCommand& c, uint64_t state_seq, msg::JointCommand& out) {
  out.state_seq = state_seq;
  const size_t nj = std::min<size_t>(out.torque.size(), static_cast<size_t>(c.torque.size()));
  for (size_t j = 0; j < nj; ++j) {
    const int k = static_cast<int>(j);
    out.torque[j] = c.torque(k);
    out.q_des[j] = c.q_des(k);
    out.qd_des[j] = c.qd_des(k);
    out.kp[j] = c.kp(k);
    out.kd[j] = c.kd(k);
  }
  out.pd_enabled = c.pd_enabled;
}

void writeContactWrenches(const PlantState& s, msg::ContactWrenches& out) {
  stamp(out, s.time);
  for (size_t f = 0; f < 2; ++f) {
    const FootContactState& in = s.feet[f];
    msg::FootWrench& w = out.feet[f];
    w.in_contact = in.in_contact;
    copy3(in.force_W, w.force);
    copy3(in.torque_W, w.torque);
    copy3(in.cop_W, w.cop);
  }
}

void writeHeightScan(const HeightScanData& scan, msg::HeightScan& out) {
  stamp(out, scan.sim_time);
  copy3(scan.sensor_position, out.sensor_position);
  const size_t n = std::min<size_t>(out.samples.size(), static_cast<size_t>(scan.sample_count));
  out.sample_count = static_cast<decltype(out.sample_count)>(n);
  for (size_t i = 0; i < n; ++i) {
    copy3(scan.position[i], out.samples[i].position);
    out.samples[i].valid = scan.valid[i];
  }
  for (size_t i = n; i < out.samples.size(); ++i) out.samples[i] = msg::HeightSample{};
}

DisturbanceEvent readDisturbance(const msg::Disturbance& in) {
  DisturbanceEvent e;
  e.start = static_cast<double>(in.start_time_ns) * 1e-9;
  e.duration = static_cast<double>(in.duration_ns) * 1e-9;
  e.force = Eigen::Vector3d(in.force[0], in.force[1], in.force[2]);
  e.torque = Eigen::Vector3d(in.torque[0], in.torque[1], in.torque[2]);
  return e;
}

void writeVelocityCommand(const VelocityCommandPoint& p, double sim_time,
                          msg::VelocityCommand& out) {
  stamp(out, sim_time);
  out.vx = p.vx;
  out.vy = p.vy;
  out.yaw_rate = p.yaw_rate;
}

}  // namespace stride::plant::io
