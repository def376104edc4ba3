#include "stride/interface/gait.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "stride/app/cli.hpp"
#include "stride/app/config.hpp"
#include "vectors.hpp"

namespace stride::interface {

const char* toString(GaitMode mode) {
  switch (mode) {
    case GaitMode::kStanding:
      return "standing";
    case GaitMode::kWeightShift:
      return "weight_shift";
    case GaitMode::kWalking:
      return "walking";
  }
  return "unknown";
}

const char* toString(TouchdownKind kind) {
  switch (kind) {
    case TouchdownKind::kNone:
      return "none";
    case TouchdownKind::kEarly:
      return "early";
    case TouchdownKind::kOnTime:
      return "on_time";
    case TouchdownKind::kLate:
      return "late";
    case TouchdownKind::kForced:
      return "forced";
  }
  return "unknown";
}

GaitSettings loadGaitSettings(const std::string& path) {
  const app::ConfigFile file(path);
  const app::ConfigNode r = file.root();
  GaitSettings s;
  r.read("T_st", s.T_st, app::Bounds::closed(0.1, 2.0));
  const app::ConfigNode td = r.child("touchdown");
  td.read("min_swing_fraction", s.min_swing_fraction, app::Bounds::closed(0.0, 1.0));
  td.read("force", s.touchdown_force, app::Bounds::nonNegative());
  td.read("ticks", s.touchdown_ticks, 1, 100);
  td.read("on_time_tolerance", s.on_time_tolerance, app::Bounds::nonNegative());
  td.read("max_descent_time", s.max_descent_time, app::Bounds::nonNegative());
  td.read("descent_speed", s.descent_speed, app::Bounds::nonNegative());
  const app::ConfigNode start = r.child("start");
  start.read("weight_shift_duration", s.weight_shift_duration, app::Bounds::closed(0.05, 5.0));
  start.readEnum("first_stance_foot", s.first_stance_foot, {{"right", 0}, {"left", 1}});
  const app::ConfigNode stop = r.child("stop");
  stop.read("after_steps", s.stop_after_steps, 0, 1000);
  stop.read("still_tolerance", s.still_tolerance, app::Bounds::nonNegative());
  file.finish();
  return s;
}

std::string defaultGaitConfigPath() {
  if (const char* p = std::getenv("STRIDE_GAIT_CONFIG"); p && *p) return p;
  return app::configPath("gait.yaml");
}

namespace {

using detail::get;
using detail::put;

msg::GaitMode toMessage(GaitMode m) {
  switch (m) {
    case GaitMode::kWeightShift:
      return msg::GaitMode::GAIT_WEIGHT_SHIFT;
    case GaitMode::kWalking:
      return msg::GaitMode::GAIT_WALKING;
    case GaitMode::kStanding:
      break;
  }
  return msg::GaitMode::GAIT_STANDING;
}
GaitMode fromMessage(msg::GaitMode m) {
  switch (m) {
    case msg::GaitMode::GAIT_WEIGHT_SHIFT:
      return GaitMode::kWeightShift;
    case msg::GaitMode::GAIT_WALKING:
      return GaitMode::kWalking;
    case msg::GaitMode::GAIT_STANDING:
      break;
  }
  return GaitMode::kStanding;
}
msg::TouchdownKind toMessage(TouchdownKind k) {
  switch (k) {
    case TouchdownKind::kEarly:
      return msg::TouchdownKind::TOUCHDOWN_EARLY;
    case TouchdownKind::kOnTime:
      return msg::TouchdownKind::TOUCHDOWN_ON_TIME;
    case TouchdownKind::kLate:
      return msg::TouchdownKind::TOUCHDOWN_LATE;
    case TouchdownKind::kForced:
      return msg::TouchdownKind::TOUCHDOWN_FORCED;
    case TouchdownKind::kNone:
      break;
  }
  return msg::TouchdownKind::TOUCHDOWN_NONE;
}
TouchdownKind fromMessage(msg::TouchdownKind k) {
  switch (k) {
    case msg::TouchdownKind::TOUCHDOWN_EARLY:
      return TouchdownKind::kEarly;
    case msg::TouchdownKind::TOUCHDOWN_ON_TIME:
      return TouchdownKind::kOnTime;
    case msg::TouchdownKind::TOUCHDOWN_LATE:
      return TouchdownKind::kLate;
    case msg::TouchdownKind::TOUCHDOWN_FORCED:
      return TouchdownKind::kForced;
    case msg::TouchdownKind::TOUCHDOWN_NONE:
      break;
  }
  return TouchdownKind::kNone;
}

double yawOf(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

}  // namespace

Vec3 lineFootNormal(const Eigen::Matrix3d& R_WF) {
  // A line foot lies along its x axis but may roll about it, so only the slope along the foot is
  // known: the plane through the foot's line and the horizontal axis across it.
  const Vec3 along = R_WF.col(0);
  Vec3 across = Vec3::UnitZ().cross(along);
  if (across.norm() < 1e-6) return Vec3::UnitZ();
  across.normalize();
  Vec3 n = along.cross(across);
  if (n.z() < 0.0) n = -n;
  return n.z() > 0.1 ? n.normalized() : Vec3::UnitZ();
}

void readGaitState(const msg::GaitState& in, GaitState& out) {
  out.state_seq = in.state_seq;
  out.tick = in.tick;
  out.t = in.header.sim_time_ns;
  out.mode = fromMessage(in.mode);
  out.stance_foot = in.stance_foot == 1 ? 1 : 0;
  out.stance_start = in.stance_start_ns;
  out.planned_touchdown = in.planned_touchdown_ns;
  out.stance_duration = in.stance_duration;
  out.stance_foot_position = get(in.stance_foot_position);
  out.stance_foot_yaw = in.stance_foot_yaw;
  out.stance_surface_normal = get(in.stance_surface_normal);
  out.late_descent = in.late_descent;
  out.steps = in.steps;
  out.early_touchdowns = in.early_touchdowns;
  out.on_time_touchdowns = in.on_time_touchdowns;
  out.late_touchdowns = in.late_touchdowns;
  out.forced_touchdowns = in.forced_touchdowns;
  const msg::TouchdownEvent& e = in.last_touchdown;
  TouchdownEvent& o = out.last_touchdown;
  o.foot = e.foot == 1 ? 1 : 0;
  o.kind = fromMessage(e.kind);
  o.tick = e.tick;
  o.time = e.time_ns;
  o.planned_time = e.planned_time_ns;
  o.liftoff_time = e.liftoff_time_ns;
  o.planned_position = get(e.planned_position);
  o.actual_position = get(e.actual_position);
  out.external_force = get(in.external_force_estimate);
  out.external_torque = get(in.external_torque_estimate);
}

void writeGaitState(const GaitState& in, msg::GaitState& out) {
  out.header.sim_time_ns = in.t;
  out.state_seq = in.state_seq;
  out.tick = in.tick;
  out.mode = toMessage(in.mode);
  out.contact_mode = in.singleSupport() ? stanceContactMode(in.stance_foot)
                                        : msg::ContactMode::CONTACT_DOUBLE_SUPPORT;
  out.stance_foot = static_cast<std::uint32_t>(in.stance_foot);
  out.stance_start_ns = in.stance_start;
  out.planned_touchdown_ns = in.planned_touchdown;
  out.stance_duration = in.stance_duration;
  put(in.stance_foot_position, out.stance_foot_position);
  out.stance_foot_yaw = in.stance_foot_yaw;
  put(in.stance_surface_normal, out.stance_surface_normal);
  out.late_descent = in.late_descent;
  out.steps = in.steps;
  out.early_touchdowns = in.early_touchdowns;
  out.on_time_touchdowns = in.on_time_touchdowns;
  out.late_touchdowns = in.late_touchdowns;
  out.forced_touchdowns = in.forced_touchdowns;
  const TouchdownEvent& e = in.last_touchdown;
  msg::TouchdownEvent& o = out.last_touchdown;
  o.foot = static_cast<std::uint32_t>(e.foot);
  o.kind = toMessage(e.kind);
  o.tick = e.tick;
  o.time_ns = e.time;
  o.planned_time_ns = e.planned_time;
  o.liftoff_time_ns = e.liftoff_time;
  put(e.planned_position, o.planned_position);
  put(e.actual_position, o.actual_position);
  put(in.external_force, out.external_force_estimate);
  put(in.external_torque, out.external_torque_estimate);
}

GaitStateMachine::GaitStateMachine(GaitSettings settings) : settings_(settings) {
  state_.stance_duration = settings_.T_st;
  state_.stance_foot = settings_.first_stance_foot;
}

bool GaitStateMachine::wantsToWalk(const VelocityCommand& c) const {
  switch (c.gait) {
    case GaitRequest::kStep:
      return true;
    case GaitRequest::kStand:
      return false;
    case GaitRequest::kAuto:
      break;
  }
  return !c.isStill(settings_.still_tolerance);
}

int GaitStateMachine::firstStanceFoot(const VelocityCommand& c) const {
  // the swing foot should be the one on the side the robot moves or turns to
  const double tol = settings_.still_tolerance;
  if (c.vy > tol) return 0;  // moving left: stand on the right, swing the left
  if (c.vy < -tol) return 1;
  if (c.yaw_rate > tol) return 0;
  if (c.yaw_rate < -tol) return 1;
  return settings_.first_stance_foot;
}

void GaitStateMachine::beginStance(const GaitInputs& in, int foot, TimeNs start) {
  state_.mode = GaitMode::kWalking;
  state_.stance_foot = foot;
  state_.stance_start = start;
  state_.planned_touchdown = start + settings_.stanceNs();
  state_.stance_foot_position = in.sole_position[static_cast<std::size_t>(foot)];
  const Eigen::Matrix3d& R = in.sole_rotation[static_cast<std::size_t>(foot)];
  state_.stance_foot_yaw = yawOf(R);
  state_.stance_surface_normal = lineFootNormal(R);
  state_.late_descent = false;
  contact_ticks_ = 0;
  swing_liftoff_ = start;
}

void GaitStateMachine::touchdown(const GaitInputs& in, TouchdownKind kind) {
  const int landed = 1 - state_.stance_foot;
  TouchdownEvent& e = state_.last_touchdown;
  e.foot = landed;
  e.kind = kind;
  e.tick = in.tick;
  e.time = in.t;
  e.planned_time = state_.planned_touchdown;
  e.liftoff_time = swing_liftoff_;
  e.planned_position = in.swing_target;
  e.actual_position = in.sole_position[static_cast<std::size_t>(landed)];
  ++state_.steps;
  switch (kind) {
    case TouchdownKind::kEarly:
      ++state_.early_touchdowns;
      break;
    case TouchdownKind::kOnTime:
      ++state_.on_time_touchdowns;
      break;
    case TouchdownKind::kLate:
      ++state_.late_touchdowns;
      break;
    case TouchdownKind::kForced:
      ++state_.forced_touchdowns;
      break;
    case TouchdownKind::kNone:
      break;
  }
  // stop at this touchdown: on request, or after stop_after_steps steps in place at zero velocity
  const VelocityCommand& c = in.command;
  const bool still = c.isStill(settings_.still_tolerance);
  still_steps_ = still ? still_steps_ + 1 : 0;
  const bool stop = c.gait == GaitRequest::kStand || (c.gait == GaitRequest::kAuto && still &&
                                                      still_steps_ >= settings_.stop_after_steps);
  if (stop) {
    stand(in);
    return;
  }
  beginStance(in, landed, in.t);
}

void GaitStateMachine::stand(const GaitInputs& in) {
  state_.mode = GaitMode::kStanding;
  state_.stance_start = in.t;
  state_.planned_touchdown = in.t;
  state_.late_descent = false;
  contact_ticks_ = 0;
  still_steps_ = 0;
}

const GaitState& GaitStateMachine::update(const GaitInputs& in) {
  state_.state_seq = in.state_seq;
  state_.tick = in.tick;
  state_.t = in.t;
  state_.stance_duration = settings_.T_st;
  if (!started_) {
    started_ = true;
    stand(in);
  }
  switch (state_.mode) {
    case GaitMode::kStanding:
      if (wantsToWalk(in.command) && in.planner_ready) {
        state_.mode = GaitMode::kWeightShift;
        state_.stance_foot = firstStanceFoot(in.command);
        state_.stance_start = in.t;
        state_.planned_touchdown = in.t + toNanoseconds(settings_.weight_shift_duration);
        state_.stance_foot_position =
            in.sole_position[static_cast<std::size_t>(state_.stance_foot)];
        state_.stance_foot_yaw =
            yawOf(in.sole_rotation[static_cast<std::size_t>(state_.stance_foot)]);
        still_steps_ = 0;
      }
      break;
    case GaitMode::kWeightShift:
      if (!wantsToWalk(in.command)) {
        stand(in);  // the request went away before the first lift-off
      } else if (in.t >= state_.planned_touchdown) {
        beginStance(in, state_.stance_foot, in.t);  // the other foot lifts off now
      }
      break;
    case GaitMode::kWalking: {
      const int swing = 1 - state_.stance_foot;
      const TimeNs elapsed = in.t - state_.stance_start;
      const bool armed = elapsed >= toNanoseconds(settings_.min_swing_fraction * settings_.T_st);
      const bool loaded =
          in.contact[static_cast<std::size_t>(swing)] &&
          in.normal_force[static_cast<std::size_t>(swing)] >= settings_.touchdown_force;
      contact_ticks_ = armed && loaded ? contact_ticks_ + 1 : 0;
      const TimeNs tolerance = toNanoseconds(settings_.on_time_tolerance);
      if (contact_ticks_ >= settings_.touchdown_ticks) {
        const TimeNs lateness = in.t - state_.planned_touchdown;
        const TouchdownKind kind = lateness < -tolerance  ? TouchdownKind::kEarly
                                   : lateness > tolerance ? TouchdownKind::kLate
                                                          : TouchdownKind::kOnTime;
        touchdown(in, kind);
      } else if (in.t >= state_.planned_touchdown + toNanoseconds(settings_.max_descent_time)) {
        touchdown(in, TouchdownKind::kForced);
      } else {
        state_.late_descent = in.t > state_.planned_touchdown + tolerance;
      }
      break;
    }
  }
  return state_;
}

}  // namespace stride::interface
