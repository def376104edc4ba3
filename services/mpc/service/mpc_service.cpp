#include "stride/mpc/mpc_service.hpp"

#include <cmath>
#include <cstdio>

#include "stride/math/rotation.hpp"
#include "stride/mpc/msg_conversion.hpp"

namespace stride::mpc {

ServiceContract mpcServiceContract() {
  return {{bus::topics::kRobotState.spec.name, bus::topics::kTerrainEstimate.spec.name,
           bus::topics::kVelocityCommand.spec.name},
          {bus::topics::kLocomotionPlan.spec.name, bus::topics::kServiceHealth.spec.name}};
}

Observation observeRobotState(const model::RobotModel& robot, model::RobotData& data,
                              const msg::RobotState& s, int stance_foot, double yaw_hint,
                              Eigen::VectorXd& q, Eigen::VectorXd& v) {
  if (q.size() != robot.nq()) q.resize(robot.nq());
  if (v.size() != robot.nv()) v.resize(robot.nv());
  for (int i = 0; i < 3; ++i) q(i) = s.base_position[static_cast<std::size_t>(i)];
  for (int i = 0; i < 4; ++i) q(3 + i) = s.base_orientation[static_cast<std::size_t>(i)];
  for (int i = 0; i < 3; ++i) {
    v(i) = s.base_linear_velocity[static_cast<std::size_t>(i)];
    v(3 + i) = s.base_angular_velocity[static_cast<std::size_t>(i)];
  }
  const int nj = robot.numJoints();
  for (int j = 0; j < nj && j < static_cast<int>(s.joint_position.size()); ++j) {
    q(7 + j) = s.joint_position[static_cast<std::size_t>(j)];
    v(6 + j) = s.joint_velocity[static_cast<std::size_t>(j)];
  }
  Observation o;
  o.time = toSeconds(s.header.sim_time_ns);
  const Vec3 com = model::centerOfMass(robot, data, q);
  const Vec3 com_velocity = model::comJacobian(robot, data, q) * v;
  const Eigen::Quaterniond quat(q(3), q(4), q(5), q(6));
  const Mat3 R_WB = quat.normalized().toRotationMatrix();
  Vec3 rpy = math::rotationToRpy(R_WB);
  rpy.z() = math::unwrapNear(rpy.z(), yaw_hint);
  const Vec3 omega_W = R_WB * v.segment<3>(3);
  const model::Placement& sole =
      model::framePlacement(robot, data, robot.footFrame(static_cast<model::Foot>(stance_foot)));
  o.x.segment<3>(state::kPos) = com;
  o.x.segment<3>(state::kVel) = com_velocity;
  o.x.segment<3>(state::kRpy) = rpy;
  o.x.segment<3>(state::kRpyRate) = math::worldOmegaToRpyRate(rpy) * omega_W;
  o.x.segment<3>(state::kFoot) = sole.translation;
  o.stance_yaw = math::unwrapNear(std::atan2(sole.rotation(1, 0), sole.rotation(0, 0)), rpy.z());
  return o;
}

MpcService::MpcService(bus::Participant& participant, const MpcSettings& settings,
                       const model::RobotModel& robot)
    : settings_(settings),
      robot_(robot),
      data_(robot),
      q_(Eigen::VectorXd::Zero(robot.nq())),
      v_(Eigen::VectorXd::Zero(robot.nv())),
      model_(makeMpcModel(robot)),
      workspace_(settings, model_),
      state_in_(participant, bus::topics::kRobotState),
      terrain_in_(participant, bus::topics::kTerrainEstimate),
      command_in_(participant, bus::topics::kVelocityCommand),
      plan_out_(participant, bus::topics::kLocomotionPlan),
      health_out_(participant, bus::topics::kServiceHealth) {
  health_.service.assign("mpc");
}

void MpcService::publishHealth(msg::HealthMode mode, std::string_view reason, bool force) {
  const bool changed = mode != last_mode_;
  if (changed && mode != msg::HealthMode::HEALTH_OK) {
    std::fprintf(stderr, "stride-mpc: degraded: %.*s\n", static_cast<int>(reason.size()),
                 reason.data());
  } else if (changed) {
    std::fprintf(stderr, "stride-mpc: healthy again\n");
  }
  health_.mode = mode;
  health_.reason.assign(reason);
  const bus::EndpointStatus in = state_in_.status();
  health_.rejected_invalid = in.rejected_invalid + terrain_in_.status().rejected_invalid +
                             command_in_.status().rejected_invalid;
  health_.deadline_missed = in.deadline_missed + plan_out_.status().deadline_missed;
  health_.solver_failures = static_cast<std::uint64_t>(workspace_.solver_failures);
  last_mode_ = mode;
  // a heartbeat every 10 cycles, and at once when the mode changes
  if (force || changed || cycles_ % 10 == 0) {
    health_.header.sim_time_ns = state_.header.sim_time_ns;
    health_.header.source_id.assign("mpc");
    (void)health_out_.write(health_);
  }
}

bool MpcService::cycle(std::chrono::steady_clock::time_point now) {
  const auto t_begin = std::chrono::steady_clock::now();
  ++cycles_;
  bool new_state = false;
  if (state_in_.takeLatest(state_)) {
    new_state = true;
    have_state_ = true;
    last_state_rx_ = now;
    ++health_.messages_in;
  }
  msg::VelocityCommand cmd;
  if (command_in_.takeLatest(cmd)) {
    command_ = readVelocityCommand(cmd);
    ++health_.messages_in;
  }
  if (terrain_in_.takeLatest(terrain_msg_)) {
    have_terrain_ = true;
    ++health_.messages_in;
  }
  if (!have_state_) {
    ++health_.fallbacks;
    publishHealth(msg::HealthMode::HEALTH_DEGRADED, "waiting for RobotState", false);
    return false;
  }
  const double age = std::chrono::duration<double>(now - last_state_rx_).count();
  if (age > settings_.input_timeout_s) {
    ++health_.fallbacks;
    char reason[96];
    std::snprintf(reason, sizeof(reason), "RobotState stale: last one %.0f ms ago", age * 1e3);
    publishHealth(msg::HealthMode::HEALTH_DEGRADED, reason, false);
    return false;
  }
  if (!new_state) {
    publishHealth(last_mode_, health_.reason.view(), false);
    return false;
  }

  // the fixed-timing gait schedule (the paper's Sec. III-C), started on the foot in contact
  const double t = toSeconds(state_.header.sim_time_ns);
  if (!gait_started_) {
    gait_ = {state_.foot_contact[0] || !state_.foot_contact[1] ? kRightFoot : kLeftFoot, t, 0.0};
    gait_started_ = true;
  }
  while (t >= gait_.stance_start + settings_.T_st) {
    gait_.stance_foot = otherFoot(gait_.stance_foot);
    gait_.stance_start += settings_.T_st;
  }
  const Observation obs =
      observeRobotState(robot_, data_, state_, gait_.stance_foot, last_yaw_, q_, v_);
  last_yaw_ = obs.x(state::kRpy + 2);
  gait_.stance_yaw = obs.stance_yaw;

  MpcInput in;
  in.time = t;
  in.x = obs.x;
  if (plan_.valid) {
    in.u_applied = plan_.controlAt(t, gait_.stance_foot);
  } else {
    in.u_applied.setZero();
    in.u_applied(control::kForce + 2) = model_.mass * model_.gravity;
  }
  in.gait = gait_;
  in.command = command_;
  const Vec3 foot = obs.x.segment<3>(state::kFoot);
  std::optional<TerrainPlane> plane;
  if (have_terrain_) plane = readTerrainPlane(terrain_msg_, foot);
  in.terrain = plane ? *plane : TerrainPlane::flat(foot.z());  // flat at the stance foot until then

  const MpcStatus status = runMpc(settings_, model_, in, workspace_, plan_);
  writePlanMessage(plan_, settings_.T_st, state_.header.seq, plan_msg_);
  plan_msg_.header.sim_time_ns = state_.header.sim_time_ns;
  plan_msg_.header.source_id.assign("mpc");
  if (plan_out_.write(plan_msg_)) ++health_.messages_out;
  health_.loop_time_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t_begin).count();
  if (status == MpcStatus::kSolved) {
    publishHealth(msg::HealthMode::HEALTH_OK, "", false);
  } else {
    ++health_.fallbacks;
    char reason[96];
    std::snprintf(reason, sizeof(reason), "MPC fallback (%s, QP %s)",
                  std::string(toString(status)).c_str(),
                  std::string(qp::toString(plan_.qp_status)).c_str());
    publishHealth(msg::HealthMode::HEALTH_DEGRADED, reason, false);
  }
  return true;
}

}  // namespace stride::mpc
