#include "stride/mpc/node.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "stride/interface/lockstep.hpp"
#include "stride/math/rotation.hpp"
#include "stride/mpc/plan_conversion.hpp"
#include "stride/perception/terrain_planes.hpp"

namespace stride::mpc {

namespace ifc = stride::interface;
namespace layout = model::layout;

Observation observeState(const model::RobotModel& robot, model::RobotData& data,
                         const ifc::MeasuredState& s, int stance_foot, double yaw_hint,
                         Eigen::VectorXd& q, Eigen::VectorXd& v) {
  if (q.size() != robot.nq()) q.resize(robot.nq());
  if (v.size() != robot.nv()) v.resize(robot.nv());
  q = s.q;
  v = s.v;
  Observation o;
  o.time = ifc::toSeconds(s.t);
  const Vec3 com = model::centerOfMass(robot, data, q);
  const Vec3 com_velocity = model::comJacobian(robot, data, q) * v;
  const Mat3 R_WB = layout::baseQuaternion(q).normalized().toRotationMatrix();
  Vec3 rpy = math::rotationToRpy(R_WB);
  rpy.z() = math::unwrapNear(rpy.z(), yaw_hint);
  const Vec3 omega_W = R_WB * layout::baseAngularVelocity(v);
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

GaitPhase gaitPhaseOf(const ifc::GaitState& gait, const ifc::GaitSettings& settings, double now) {
  GaitPhase p;
  p.stance_foot = gait.stance_foot;
  p.stance_yaw = gait.stance_foot_yaw;
  switch (gait.mode) {
    case ifc::GaitMode::kWalking:
      p.stance_start = ifc::toSeconds(gait.stance_start);
      break;
    case ifc::GaitMode::kWeightShift:
      p.stance_start = ifc::toSeconds(gait.planned_touchdown);  // the planned lift-off
      break;
    case ifc::GaitMode::kStanding:
      p.stance_start = now + settings.weight_shift_duration;
      break;
  }
  return p;
}

MpcNode::MpcNode(const MpcSettings& settings, const ifc::GaitSettings& gait,
                 const model::RobotModel& robot, std::string name)
    : settings_(settings),
      gait_settings_(gait),
      robot_(robot),
      name_(std::move(name)),
      data_(robot),
      q_(Eigen::VectorXd::Zero(robot.nq())),
      v_(Eigen::VectorXd::Zero(robot.nv())),
      model_(makeMpcModel(robot)),
      workspace_(settings, model_) {
  settings_.T_st = gait.T_st;  // one home of T_st: the gait's settings
  health_.service.assign(name_);
  health_.header.source_id.assign(name_);
  setHealth(msg::HealthMode::HEALTH_DEGRADED, "waiting for RobotState");
}

void MpcNode::setHealth(msg::HealthMode mode, std::string_view reason) {
  if (mode != last_mode_) {
    mode_changed_ = true;
    if (mode == msg::HealthMode::HEALTH_OK) {
      std::fprintf(stderr, "stride-%s: healthy\n", name_.c_str());
    } else {
      std::fprintf(stderr, "stride-%s: degraded: %.*s\n", name_.c_str(),
                   static_cast<int>(reason.size()), reason.data());
    }
  }
  health_.mode = mode;
  health_.reason.assign(reason);
  last_mode_ = mode;
}

bool MpcNode::healthChanged() {
  const bool c = mode_changed_;
  mode_changed_ = false;
  return c;
}

void MpcNode::onSimClock(const msg::SimClock& clock) {
  time_mode_ = clock.lockstep ? ifc::TimeMode::kLockstep : ifc::TimeMode::kRealtime;
  if (clock.step_s > 0.0) step_s_ = clock.step_s;
}

void MpcNode::onRobotState(const msg::RobotState& state, std::int64_t now_wall_ns) {
  ++health_.messages_in;
  if (!msg::isFinite(state)) {
    ++rejected_;
    return;
  }
  if (have_state_ && state.tick < state_.tick) return;  // older than the one held
  if (have_state_ && state.tick == state_.tick && state_solved_ && lockstep()) repeat_owed_ = true;
  if (!have_state_ || state.tick != state_.tick) state_solved_ = false;
  ifc::readRobotState(state, state_);
  have_state_ = true;
  last_state_wall_ns_ = now_wall_ns;
}

void MpcNode::onGaitState(const msg::GaitState& gait) {
  ++health_.messages_in;
  if (!msg::isFinite(gait)) {
    ++rejected_;
    return;
  }
  if (have_gait_ && gait.tick < gait_.tick) return;
  ifc::readGaitState(gait, gait_);
  have_gait_ = true;
}

void MpcNode::onVelocityCommand(const msg::VelocityCommand& command) {
  ++health_.messages_in;
  if (!msg::isFinite(command)) {
    ++rejected_;
    return;
  }
  ifc::VelocityCommand c;
  ifc::readVelocityCommand(command, c);
  commands_.receive(c);
}

void MpcNode::onTerrain(const msg::TerrainEstimate& terrain) {
  ++health_.messages_in;
  if (!msg::isFinite(terrain)) {
    ++rejected_;
    return;
  }
  ifc::readTerrainEstimate(terrain, terrain_);
  have_terrain_ = true;
}

bool MpcNode::terrainMissing() const {
  if (!lockstep() || settings_.terrain_source != TerrainSource::kEstimate) return false;
  if (!have_terrain_) return !terrain_first_given_up_;
  const std::uint64_t announced = terrain_.next_scan_tick;
  return announced != 0 && announced <= state_.tick && announced != terrain_given_up_tick_;
}

bool MpcNode::readyToSolve() const {
  return have_state_ && !state_solved_ && state_.tick >= next_solve_tick_ && have_gait_ &&
         gait_.tick == state_.tick && !terrainMissing();
}

bool MpcNode::step(std::int64_t now_wall_ns) {
  if (!have_state_) {
    ++health_.fallbacks;
    setHealth(msg::HealthMode::HEALTH_DEGRADED, "waiting for RobotState");
    return false;
  }
  if (lockstep()) {
    const bool due = !state_solved_ && state_.tick >= next_solve_tick_;
    const bool gait_in = have_gait_ && gait_.tick == state_.tick;
    if (due && gait_in && terrainMissing()) {
      // perception's estimate of a scan at or before this tick is owed: wait for it, bounded (it
      // may be gone)
      if (!terrain_waiting_) {
        terrain_waiting_ = true;
        terrain_wait_start_ns_ = now_wall_ns;
      }
      if (static_cast<double>(now_wall_ns - terrain_wait_start_ns_) * 1e-9 < kTerrainWaitS)
        return false;
      ++terrain_waits_given_up_;
      if (have_terrain_)
        terrain_given_up_tick_ = terrain_.next_scan_tick;
      else
        terrain_first_given_up_ = true;
      std::fprintf(stderr,
                   "stride-%s: lockstep: no TerrainEstimate for the scan announced at tick %llu "
                   "within %.1f s: planning without it\n",
                   name_.c_str(),
                   static_cast<unsigned long long>(have_terrain_ ? terrain_.next_scan_tick : 0),
                   kTerrainWaitS);
    } else if (!readyToSolve()) {
      if (!have_gait_ || gait_.tick < state_.tick) {
        if (due) setHealth(msg::HealthMode::HEALTH_DEGRADED, "waiting for GaitState");
      }
      return false;
    }
    terrain_waiting_ = false;
  } else {
    const double age = static_cast<double>(now_wall_ns - last_state_wall_ns_) * 1e-9;
    if (age > settings_.input_timeout_s) {
      ++health_.fallbacks;
      char reason[96];
      std::snprintf(reason, sizeof(reason), "RobotState stale: last one %.0f ms ago", age * 1e3);
      setHealth(msg::HealthMode::HEALTH_DEGRADED, reason);
      return false;
    }
    if (!have_gait_) {
      ++health_.fallbacks;
      setHealth(msg::HealthMode::HEALTH_DEGRADED, "waiting for GaitState");
      return false;
    }
    if (state_solved_) return false;  // no new state since the last solve
  }
  solve(now_wall_ns);
  return true;
}

void MpcNode::solve(std::int64_t now_wall_ns) {
  (void)now_wall_ns;
  const auto t_begin = std::chrono::steady_clock::now();
  const double t_obs = ifc::toSeconds(state_.t);
  GaitPhase gait = gaitPhaseOf(gait_, gait_settings_, t_obs);
  const Observation obs = observeState(robot_, data_, state_, gait.stance_foot, last_yaw_, q_, v_);
  last_yaw_ = obs.x(state::kRpy + 2);
  gait.stance_yaw = obs.stance_yaw;

  MpcInput in;
  in.external_force = external_force_;
  in.external_torque = external_torque_;
  if (settings_.use_external_wrench_estimate) {
    // the controller's momentum observer (GaitState), the same tick as the state
    in.external_force += gait_.external_force;
    in.external_torque += gait_.external_torque;
  }
  // delay compensation: solve from the state at the plan's arrival, t + d, predicted with the
  // wrench of the plans in force meanwhile (d = 0: the observation itself)
  const DelayPrediction predicted =
      predictOverDelay(model_, obs.x, gait, t_obs, settings_.delay_compensation_s, settings_.T_st,
                       history_, {in.external_force, in.external_torque},
                       workspace_.unmodeled_linear_accel, workspace_.unmodeled_rpy_accel);
  const double t = predicted.time;
  if (predicted.predicted && gait_.mode == ifc::GaitMode::kStanding) {
    // standing: the weight shift is planned as if it began at the plan's start
    predicted_gait_ = gaitPhaseOf(gait_, gait_settings_, t);
    predicted_gait_.stance_yaw = obs.stance_yaw;
  } else {
    predicted_gait_ = predicted.gait;
  }
  predicted_touchdowns_ += static_cast<std::uint64_t>(predicted.touchdowns);
  in.time = t;
  in.x = predicted.x;
  in.gait = predicted_gait_;
  if (plan_.valid) {
    in.u_applied = plan_.controlAt(t, in.gait.stance_foot);  // u_t: the previous plan's u at t
  } else {
    in.u_applied.setZero();
    in.u_applied(control::kForce + 2) = model_.mass * model_.gravity;
  }
  const ifc::VelocityCommand& c = commands_.at(state_.t);
  in.command = {c.vx, c.vy, c.yaw_rate};
  // terrain: the plane of the stance foot at its touchdown (the paper's tangent plane of the
  // current contact), or perception's estimate near the stance foot when configured and fresh
  const Vec3& n = gait_.stance_surface_normal;
  const Vec3 p = gait_.mode == ifc::GaitMode::kWalking && predicted.touchdowns == 0
                     ? gait_.stance_foot_position
                     : in.x.segment<3>(state::kFoot).eval();
  TerrainPlane stance_plane{n.z() > 0.1 ? n.normalized() : Vec3::UnitZ(), 0.0};
  stance_plane.offset = stance_plane.normal.dot(p);
  in.terrain = stance_plane;
  bool terrain_degraded = false;
  if (settings_.terrain_source == TerrainSource::kEstimate) {
    // perception's plane for the next foothold (eq. (terrain_plane)): the swing foot's landing
    // region, else the stance foot's region, else the stance plane above (DEGRADED, counted)
    const auto stance = static_cast<std::uint32_t>(in.gait.stance_foot);
    const std::uint32_t swing = 1 - stance;
    perception::PlaneSelectionSettings select;
    select.max_age_s = settings_.terrain_timeout_s;
    // where the MPC wants the swing foot: its last plan's foothold (perception centred the
    // landing region there); no such plan yet: any landing region of that foot
    Vec3 foothold = in.x.segment<3>(state::kFoot);
    bool have_foothold = false;
    for (int j = 0; plan_.valid && j < plan_.footstep_count && !have_foothold; ++j) {
      const PlannedFootstep& f = plan_.footsteps[static_cast<std::size_t>(j)];
      if (f.foot != static_cast<int>(swing)) continue;
      foothold = f.position;
      have_foothold = true;
    }
    if (!have_foothold) select.max_center_distance = 1e9;
    perception::Plane fallback;
    fallback.normal = stance_plane.normal;
    fallback.offset = stance_plane.offset;
    const perception::StepPlane chosen =
        perception::chooseStepPlane(terrain_, stance, swing, foothold,
                                    in.x.segment<3>(state::kFoot), state_.t, select, fallback);
    terrain_source_used_ = chosen.source;
    if (chosen.degraded() != terrain_on_fallback_) {
      // one line per change (the health mode also changes for other reasons every tick)
      terrain_on_fallback_ = chosen.degraded();
      std::fprintf(stderr, "stride-%s: terrain: %s\n", name_.c_str(),
                   terrain_on_fallback_
                       ? "perception's estimate missing or stale, on the stance foot's plane"
                       : "on perception's planes");
    }
    if (chosen.degraded()) {
      terrain_degraded = true;
      ++terrain_fallbacks_;
    } else {
      in.terrain = TerrainPlane{chosen.plane.normal, chosen.plane.offset};
    }
    // on sensed uneven ground the CoM height follows the lower of the stance foot and the next
    // foothold, not the landing plane under the CoM (docs/perception.md, "Walking on it")
    in.com_over_footholds = true;
  }

  const MpcStatus status = runMpc(settings_, model_, in, workspace_, plan_);
  history_.push(plan_);
  ++solves_;
  state_solved_ = true;
  const std::uint64_t period = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::llround(1.0 / (settings_.rate_hz * step_s_))));
  next_solve_tick_ = state_.tick + period;

  toPlan(plan_, settings_.T_st, plan_out_);
  plan_out_.observation_seq = state_.seq;
  plan_out_.observation_tick = state_.tick;
  plan_out_.observation_time = state_.t;
  plan_out_.next_observation_tick = lockstep() ? next_solve_tick_ : 0;
  ifc::writePlan(plan_out_, plan_msg_);
  plan_msg_.header.source_id.assign(name_);
  ++health_.messages_out;
  if (lockstep()) {
    ifc::writeLockstepAck({state_.tick, name_, next_solve_tick_}, ack_msg_);
    ack_msg_.header.sim_time_ns = state_.t;
    ack_msg_.header.source_id.assign(name_);
  }
  health_.header.sim_time_ns = state_.t;
  health_.solver_failures = static_cast<std::uint64_t>(workspace_.solver_failures);
  health_.loop_time_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t_begin).count();
  if (status != MpcStatus::kSolved) {
    ++health_.fallbacks;
    char reason[96];
    std::snprintf(reason, sizeof(reason), "MPC fallback (%s, QP %s)",
                  std::string(toString(status)).c_str(),
                  std::string(qp::toString(plan_.qp_status)).c_str());
    setHealth(msg::HealthMode::HEALTH_DEGRADED, reason);
  } else if (terrain_degraded) {
    ++health_.fallbacks;
    setHealth(msg::HealthMode::HEALTH_DEGRADED,
              "terrain estimate missing or stale: the stance foot's plane");
  } else {
    setHealth(msg::HealthMode::HEALTH_OK, "");
  }
}

}  // namespace stride::mpc
