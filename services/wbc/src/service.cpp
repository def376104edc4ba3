#include "stride/wbc/service.hpp"

#include <chrono>
#include <iostream>

namespace stride::wbc {

namespace {
constexpr int kBaseQ = 7;  // joint positions start after p_WB (3) and the quaternion (4)
constexpr int kBaseV = 6;  // joint velocities start after v_B (3) and ω_B (3)

std::int64_t steadyNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace

const char* toString(ServiceMode mode) {
  switch (mode) {
    case ServiceMode::kStarting:
      return "starting";
    case ServiceMode::kTracking:
      return "tracking";
    case ServiceMode::kStanding:
      return "standing";
    case ServiceMode::kQpFallback:
      return "qp_fallback";
    case ServiceMode::kInvalidState:
      return "invalid_state";
    case ServiceMode::kStateStale:
      return "state_stale";
  }
  return "unknown";
}

void stateToModel(const msg::RobotState& s, Eigen::Ref<Eigen::VectorXd> q,
                  Eigen::Ref<Eigen::VectorXd> v) {
  for (int i = 0; i < 3; ++i) {
    q(i) = s.base_position[i];
    v(i) = s.base_linear_velocity[i];
    v(3 + i) = s.base_angular_velocity[i];
  }
  for (int i = 0; i < 4; ++i) q(3 + i) = s.base_orientation[i];
  for (int j = 0; j < kNumJoints; ++j) {
    q(kBaseQ + j) = s.joint_position[j];
    v(kBaseV + j) = s.joint_velocity[j];
  }
}

WbcService::WbcService(const model::RobotModel& model, const TscSettings& settings,
                       std::string name)
    : controller_(model, settings),
      ws_(model, controller_.settings()),
      name_(std::move(name)),
      q_(model.neutralConfiguration()),
      v_(Eigen::VectorXd::Zero(model.nv())) {
  reason_.reserve(128);  // mode changes do not allocate in the loop
}

void WbcService::setMode(ServiceMode mode, const char* why) {
  if (mode != mode_) {
    std::cerr << "stride-wbc: mode " << toString(mode_) << " -> " << toString(mode) << ": " << why
              << "\n";
  }
  mode_ = mode;
  if (reason_ != why) reason_ = why;
}

void WbcService::onPlan(const msg::LocomotionPlan& plan) {
  ++messages_in_;
  if (!msg::isFinite(plan)) {
    ++rejected_invalid_;
    return;
  }
  plan_ = plan;
  has_plan_ = true;
}

const msg::JointCommand& WbcService::onRobotState(const msg::RobotState& state,
                                                  std::int64_t now_ns) {
  const std::int64_t start = steadyNowNs();
  ++messages_in_;
  last_state_wall_ns_ = now_ns;
  last_state_sim_ns_ = state.header.sim_time_ns;
  if (!msg::isFinite(state)) {
    ++rejected_invalid_;
    ++fallbacks_;
    setMode(ServiceMode::kInvalidState, "RobotState with NaN/inf rejected: joint damping");
    dampingCommand(state.header.seq, state.header.sim_time_ns, command_);
    ++messages_out_;
    return command_;
  }
  stateToModel(state, q_, v_);
  if (!controller_.updateState(q_, v_, ws_)) {
    ++rejected_invalid_;
    ++fallbacks_;
    setMode(ServiceMode::kInvalidState, "RobotState quaternion not unit: joint damping");
    dampingCommand(state.header.seq, state.header.sim_time_ns, command_);
    ++messages_out_;
    return command_;
  }

  // reference: the plan at the state's sim time, else standing balance
  PlanStatus plan_status = PlanStatus::kEmpty;
  if (has_plan_) {
    plan_status = tracker_.evaluate(plan_, state.header.sim_time_ns, ws_,
                                    controller_.settings().swing.height, ref_);
  }
  const bool tracking = plan_status == PlanStatus::kOk;
  if (tracking) {
    standing_latched_ = false;
  } else {
    tracker_.reset();
    if (!standing_latched_) {
      // hold the CoM height the robot has now (or the configured one) above the mean sole height
      const double sole_z = 0.5 * (ws_.X_WF[0].translation.z() + ws_.X_WF[1].translation.z());
      const double configured = controller_.settings().standing_com_height;
      standing_height_ = configured > 0.0 ? configured : ws_.data.com.z() - sole_z;
      standing_latched_ = true;
    }
    ref_ = controller_.standingReference(ws_, standing_height_);
  }

  const TscStatus status = controller_.solve(ref_, ws_);
  if (status == TscStatus::kSolved) {
    if (tracking) {
      setMode(ServiceMode::kTracking, "");
    } else {
      ++fallbacks_;
      setMode(ServiceMode::kStanding,
              has_plan_ ? "plan expired: standing balance" : "no plan: standing balance");
    }
  } else {
    ++fallbacks_;
    setMode(ServiceMode::kQpFallback, "QP failed: gravity compensation + joint damping");
  }
  fillCommand(ws_.solution, state.header.seq, state.header.sim_time_ns);
  ++messages_out_;
  loop_time_us_ = (steadyNowNs() - start) * 1e-3;
  return command_;
}

bool WbcService::checkStale(std::int64_t now_ns, msg::JointCommand& command) {
  if (lockstep_) return false;
  if (last_state_wall_ns_ == 0)
    last_state_wall_ns_ = now_ns;  // the clock starts at the first check
  const double age_s = (now_ns - last_state_wall_ns_) * 1e-9;
  if (age_s <= controller_.settings().safety.state_stale_s) return false;
  setMode(ServiceMode::kStateStale, messages_in_ == 0 ? "no RobotState yet: joint damping"
                                                      : "RobotState stale: joint damping");
  ++fallbacks_;
  dampingCommand(0, last_state_sim_ns_, command);
  ++messages_out_;
  return true;
}

void WbcService::fillCommand(const TscSolution& solution, std::uint64_t state_seq,
                             std::int64_t sim_time_ns) {
  msg::JointCommand& cmd = command_;
  cmd.header.sim_time_ns = sim_time_ns;
  cmd.header.source_id.assign(name_);
  cmd.state_seq = state_seq;
  const bool damping = solution.joint_damping > 0.0;
  cmd.pd_enabled = damping;
  for (int j = 0; j < kNumJoints; ++j) {
    cmd.torque[j] = solution.tau(j);
    cmd.q_des[j] = q_(kBaseQ + j);
    cmd.qd_des[j] = 0.0;
    cmd.kp[j] = 0.0;
    cmd.kd[j] = damping ? solution.joint_damping : 0.0;
  }
}

void WbcService::dampingCommand(std::uint64_t state_seq, std::int64_t sim_time_ns,
                                msg::JointCommand& cmd) {
  cmd.header.sim_time_ns = sim_time_ns;
  cmd.header.source_id.assign(name_);
  cmd.state_seq = state_seq;
  cmd.pd_enabled = true;
  const double kd = controller_.settings().safety.damping_kd;
  for (int j = 0; j < kNumJoints; ++j) {
    cmd.torque[j] = 0.0;
    cmd.q_des[j] = 0.0;
    cmd.qd_des[j] = 0.0;
    cmd.kp[j] = 0.0;
    cmd.kd[j] = kd;
  }
}

msg::ServiceHealth WbcService::health() const {
  msg::ServiceHealth h;
  h.header.sim_time_ns = last_state_sim_ns_;
  h.header.source_id.assign(name_);
  h.service.assign(name_);
  switch (mode_) {
    case ServiceMode::kTracking:
      h.mode = msg::HealthMode::HEALTH_OK;
      break;
    case ServiceMode::kStateStale:
      h.mode = msg::HealthMode::HEALTH_SAFE_STOP;
      break;
    default:
      h.mode = msg::HealthMode::HEALTH_DEGRADED;
      break;
  }
  h.reason.assign(reason_);
  h.messages_in = messages_in_;
  h.messages_out = messages_out_;
  h.rejected_invalid = rejected_invalid_ + rejected_at_bus_;
  h.deadline_missed = deadline_missed_;
  h.fallbacks = fallbacks_;
  h.solver_failures = ws_.qp_failures;
  h.loop_time_us = loop_time_us_;
  return h;
}

}  // namespace stride::wbc
