#include "stride/wbc/node.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>

namespace stride::wbc {

namespace ifc = stride::interface;
namespace layout = model::layout;

namespace {

std::int64_t steadyNowNs() { return ifc::wallNowNs(); }

/// Minimum-jerk blend s(τ) and its derivatives over a duration T.
void minimumJerk(double tau, double T, double& s, double& ds, double& dds) {
  tau = std::clamp(tau, 0.0, 1.0);
  const double t2 = tau * tau, t3 = t2 * tau, t4 = t3 * tau, t5 = t4 * tau;
  s = 10 * t3 - 15 * t4 + 6 * t5;
  ds = (30 * t2 - 60 * t3 + 30 * t4) / T;
  dds = (60 * tau - 180 * t2 + 120 * t3) / (T * T);
}

constexpr double kStandBlendDuration = 1.0;  // s to bring the CoM over the support after walking
constexpr double kRecentreDuration = 2.0;    // s back over the centre after a stand on lost plans

}  // namespace

const char* toString(ServiceMode mode) {
  switch (mode) {
    case ServiceMode::kStarting:
      return "starting";
    case ServiceMode::kTracking:
      return "tracking";
    case ServiceMode::kStanding:
      return "standing";
    case ServiceMode::kNoPlan:
      return "no_plan";
    case ServiceMode::kQpFallback:
      return "qp_fallback";
    case ServiceMode::kInvalidState:
      return "invalid_state";
    case ServiceMode::kStateStale:
      return "state_stale";
  }
  return "unknown";
}

WbcNode::WbcNode(const model::RobotModel& model, const TscSettings& settings,
                 const ifc::GaitSettings& gait, std::string name)
    : controller_(model, settings),
      ws_(model, controller_.settings()),
      gait_(gait),
      wrench_observer_(settings.wrench_observer),
      name_(std::move(name)),
      q_(model.neutralConfiguration()),
      v_(Eigen::VectorXd::Zero(model.nv())) {
  reason_.reserve(128);  // mode changes do not allocate in the loop
  const TscSettings& s = controller_.settings();
  swing_shape_.height = s.swing.height;
  swing_shape_.pitch_blend = s.swing.pitch_blend;
  swing_shape_.min_replan_time = s.swing.min_replan_time;
  swing_shape_.touchdown_speed = s.swing.touchdown_speed;
  swing_shape_.descent_speed = gait.descent_speed;
}

void WbcNode::setMode(ServiceMode mode, const char* why) {
  if (mode != mode_) {
    std::cerr << "stride-" << name_ << ": mode " << toString(mode_) << " -> " << toString(mode)
              << " at t = " << ifc::toSeconds(last_state_sim_ns_) << " s"
              << (why[0] ? ": " : "") << why << "\n";
  }
  mode_ = mode;
  if (reason_ != why) reason_ = why;
}

void WbcNode::onSimClock(const msg::SimClock& clock) {
  time_mode_ = clock.lockstep ? ifc::TimeMode::kLockstep : ifc::TimeMode::kRealtime;
}

void WbcNode::onVelocityCommand(const msg::VelocityCommand& command) {
  ++messages_in_;
  if (!msg::isFinite(command)) {
    ++rejected_invalid_;
    return;
  }
  ifc::VelocityCommand c;
  ifc::readVelocityCommand(command, c);
  commands_.receive(c);
}

void WbcNode::onPlan(const msg::LocomotionPlan& plan) {
  ++messages_in_;
  if (!msg::isFinite(plan)) {
    ++rejected_invalid_;
    return;
  }
  // never replay an older plan as if it were new
  if (has_plan_ && plan.observation_sim_time_ns < plan_.observation_time) {
    ++plans_rejected_;
    return;
  }
  ifc::readPlan(plan, plan_);
  has_plan_ = true;
  plan_schedule_.received(plan.observation_tick, plan.next_observation_tick);
}

void WbcNode::buildFallbackPlan(const ifc::GaitState& gait, ifc::TimeNs t) {
  // The linear inverted pendulum over the stance foot c at the CoM's height h above it
  // (ω² = g/h): per horizontal axis x(τ) = c + (x₀ − c) cosh ωτ + (ẋ₀/ω) sinh ωτ. The swing foot
  // lands at the capture point ξ = x + ẋ/ω predicted for the scheduled touchdown,
  // ξ(τ) = c + (ξ₀ − c) e^{ωτ}, which takes the CoM's speed out; laterally it lands outward of it
  // by (w/2)(1 − tanh(ωT/2)), the offset of the LIP's in-place stepping orbit at width w
  // (the CoM then sways between the feet instead of coming to rest over one).
  const FallbackStepperSettings& fb = controller_.settings().fallback_stepper;
  const model::RobotModel& robot = controller_.model();
  const int st = gait.stance_foot, sw = 1 - st;
  const Eigen::Vector3d c = ws_.X_WF[static_cast<std::size_t>(st)].translation;
  const double yaw = gait.stance_foot_yaw;
  const Eigen::Vector3d p0 = ws_.data.com, v0 = ws_.data.com_velocity;
  const double g = -robot.gravity().z();
  const double h = std::max(0.3, standing_height_);
  const double omega = std::sqrt(g / h);
  const double m = robot.totalMass();
  ifc::Plan& plan = fallback_plan_;
  plan.observation_time = t;
  plan.horizon_start = t;
  plan.knot_dt = 0.02;
  const double to_touchdown = std::max(0.0, ifc::toSeconds(gait.planned_touchdown - t));
  plan.knot_count = std::clamp(static_cast<int>(std::ceil((to_touchdown + 0.2) / 0.02)) + 1, 2,
                               ifc::kMaxKnots);
  const Eigen::Vector3d rpy(0.0, 0.0, yaw);
  for (int k = 0; k < plan.knot_count; ++k) {
    const double tau = k * plan.knot_dt, ch = std::cosh(omega * tau), sh = std::sinh(omega * tau);
    ifc::PlanKnot& knot = plan.knots[static_cast<std::size_t>(k)];
    for (int i = 0; i < 2; ++i) {
      knot.com_position(i) = c(i) + (p0(i) - c(i)) * ch + v0(i) / omega * sh;
      knot.com_velocity(i) = (p0(i) - c(i)) * omega * sh + v0(i) * ch;
    }
    knot.com_position.z() = c.z() + h;
    knot.com_velocity.z() = 0.0;
    knot.rpy = rpy;
    knot.rpy_rate.setZero();
    knot.foot_position = c;
    knot.force = Eigen::Vector3d(m * omega * omega * (knot.com_position.x() - c.x()),
                                 m * omega * omega * (knot.com_position.y() - c.y()), m * g);
    knot.moment.setZero();
    knot.stance_foot = st;
  }
  // the foothold: the capture point at the touchdown, plus the lateral offset, within reach
  const double grow = std::exp(omega * to_touchdown);
  Eigen::Vector2d xi = c.head<2>() + (p0.head<2>() + v0.head<2>() / omega - c.head<2>()) * grow;
  const double side = sw == 1 ? 1.0 : -1.0;  // the left foot lands to the left
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  const Eigen::Vector2d d = xi - c.head<2>();
  double along = cy * d.x() + sy * d.y(), across = -sy * d.x() + cy * d.y();
  across += side * 0.5 * fb.step_width *
            (1.0 - std::tanh(0.5 * omega * gait.stance_duration));
  along = std::clamp(along, -fb.max_step_length, fb.max_step_length);
  across = side * std::clamp(side * across, 0.5 * fb.step_width, fb.max_step_width);
  ifc::Footstep& step = plan.footsteps[0];
  step.foot = sw;
  step.position = Eigen::Vector3d(c.x() + cy * along - sy * across,
                                  c.y() + sy * along + cy * across, c.z());
  step.yaw = yaw;
  step.normal = gait.stance_surface_normal;
  step.touchdown = gait.planned_touchdown;
  step.liftoff = gait.stance_start;
  plan.footstep_count = 1;
  plan.stance_foot = st;
  plan.stance_duration = gait.stance_duration;
  plan.stance_start = gait.stance_start;
  plan.stance_end = gait.planned_touchdown;
  plan.degraded = true;
}

bool WbcNode::planMissingFor(const msg::RobotState& state) const {
  if (!lockstep()) return false;
  // the first plan: the one solved from tick 0, which this controller answered
  if (await_first_plan_ && !plan_schedule_.any() && answered_ && state_.tick == 0 && state.tick > 0)
    return true;
  return plan_schedule_.missingFor(state.tick);
}

void WbcNode::planWaitTimedOut() {
  plan_schedule_.reset();
  await_first_plan_ = false;
}

bool WbcNode::updatePlanFreshness(ifc::TimeNs t) {
  const bool current = has_plan_ && t <= plan_.horizonEnd();
  const bool fresh =
      current && t - plan_.observation_time <=
                     ifc::toNanoseconds(controller_.settings().safety.plan_stale_s);
  if (has_plan_ && !fresh && !plans_lost_) {
    plans_lost_ = true;
    plans_lost_since_ = t;
    steps_at_loss_ = gait_.state().steps;
    ++plan_losses_;
  } else if (plans_lost_ && fresh) {
    plans_lost_ = false;
    const double gap = ifc::toSeconds(t - plans_lost_since_);
    plans_lost_seconds_ += gap;
    std::cerr << "stride-" << name_ << ": plans back at t = " << ifc::toSeconds(t) << " s after "
              << gap << " s without: walking as commanded again\n";
  }
  return fresh;
}

TscReference WbcNode::doubleSupportReference(const ifc::GaitState& gait, ifc::TimeNs t) {
  TscReference ref = controller_.standingReference(ws_, standing_height_);
  const double l_h = controller_.settings().contact.l_h, l_t = controller_.settings().contact.l_t;
  if (gait.mode == ifc::GaitMode::kWeightShift) {
    // move the CoM towards the first stance foot (minimum jerk), so that its lift-off unloads
    // the other foot
    const model::Placement& X = ws_.X_WF[static_cast<std::size_t>(gait.stance_foot)];
    const Eigen::Vector3d foot_center =
        0.5 * (X.act(Eigen::Vector3d(-l_h, 0, 0)) + X.act(Eigen::Vector3d(l_t, 0, 0)));
    const double T = std::max(1e-3, ifc::toSeconds(gait.planned_touchdown - gait.stance_start));
    double s = 0, ds = 0, dds = 0;
    minimumJerk(ifc::toSeconds(t - gait.stance_start) / T, T, s, ds, dds);
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d.head<2>() =
        controller_.settings().weight_shift.fraction * (foot_center - ref.com_position).head<2>();
    // from where a stand after lost plans left the CoM (stand_offset_), to the shift's target
    d.head<2>() -= stand_offset_;
    ref.com_position.head<2>() += stand_offset_;
    ref.com_position += s * d;
    ref.com_velocity = ds * d;
    ref.com_acceleration = dds * d;
    return ref;
  }
  stand_offset_.setZero();
  if (stand_offset_latched_.norm() > 0.0) {
    // standing after lost plans: over the capture point of the last touchdown (clamped into the
    // middle of the support), not over the support's centre: the CoM comes to rest without
    // overshooting towards one foot, whose line-foot partner would then unload. Once at rest,
    // back over the centre (minimum jerk, kRecentreDuration), as at start-up, so that a walk
    // that resumes starts its weight shift from there.
    const double since =
        ifc::toSeconds(t - stand_blend_start_) - 0.5 * kStandBlendDuration;
    double s = 0, ds = 0, dds = 0;
    minimumJerk(since / kRecentreDuration, kRecentreDuration, s, ds, dds);
    stand_offset_ = (1.0 - s) * stand_offset_latched_;
    ref.com_position.head<2>() += stand_offset_;
    if (!stand_blend_) {
      ref.com_velocity.head<2>() -= ds * stand_offset_latched_;
      ref.com_acceleration.head<2>() -= dds * stand_offset_latched_;
    }
    if (since >= kRecentreDuration) stand_offset_latched_.setZero();
  }
  if (stand_blend_) {
    // after walking: bring the CoM from where it was, at the speed it had, to over the support
    // and at the standing height, at rest (a quintic in each axis). A reference that starts at
    // rest asked the feet to stop 0.19 m/s of lateral CoM speed at K_D: a roll moment only
    // ±400 N of normal-force split could give, which lifted one foot and slammed it down.
    // (after lost plans: half the time, towards the capture point, so that the quintic does not
    // swing the CoM past its target towards one foot; measured over kill times, docs/reliability.md)
    const double T = stand_offset_.norm() > 0.0 || plans_lost_ ? 0.5 * kStandBlendDuration
                                                                : kStandBlendDuration;
    const double s = std::clamp(ifc::toSeconds(t - stand_blend_start_) / T, 0.0, 1.0);
    const double s2 = s * s, s3 = s2 * s, s4 = s3 * s, s5 = s4 * s;
    // quintic Hermite basis: position and velocity at s = 0, rest at the target at s = 1
    const double h0 = 1 - 10 * s3 + 15 * s4 - 6 * s5, dh0 = (-30 * s2 + 60 * s3 - 30 * s4) / T,
                 ddh0 = (-60 * s + 180 * s2 - 120 * s3) / (T * T);
    const double h1 = T * (s - 6 * s3 + 8 * s4 - 3 * s5), dh1 = 1 - 18 * s2 + 32 * s3 - 15 * s4,
                 ddh1 = (-36 * s + 96 * s2 - 60 * s3) / T;
    const Eigen::Vector3d d = stand_blend_from_ - ref.com_position;
    const Eigen::Vector3d& v0 = stand_blend_from_velocity_;
    ref.com_position += h0 * d + h1 * v0;
    ref.com_velocity = dh0 * d + dh1 * v0;
    ref.com_acceleration = ddh0 * d + ddh1 * v0;
    if (s >= 1.0) stand_blend_ = false;
  }
  return ref;
}

const msg::JointCommand& WbcNode::onRobotState(const msg::RobotState& state, std::int64_t now_ns) {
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
  if (lockstep() && answered_ && state.tick == state_.tick) {
    // the plant re-sends the state it waits on (DDS discovery, a lost sample): the same tick gets
    // the same command, not a second controller tick (which would advance the gait, the observer
    // and the QP's warm start, and make the run depend on how many copies arrived)
    command_.state_seq = state.header.seq;
    ++messages_out_;
    return command_;
  }
  ifc::readRobotState(state, state_);
  q_ = state_.q;
  v_ = state_.v;
  if (!controller_.updateState(q_, v_, ws_)) {
    ++rejected_invalid_;
    ++fallbacks_;
    setMode(ServiceMode::kInvalidState, "RobotState quaternion not unit: joint damping");
    dampingCommand(state.header.seq, state.header.sim_time_ns, command_);
    ++messages_out_;
    return command_;
  }
  const ifc::TimeNs t = state_.t;
  if (!standing_latched_) {
    // hold the CoM height the robot has now (or the configured one) above the mean sole height
    const double sole_z = 0.5 * (ws_.X_WF[0].translation.z() + ws_.X_WF[1].translation.z());
    const double configured = controller_.settings().standing_com_height;
    standing_height_ = configured > 0.0 ? configured : ws_.data.com.z() - sole_z;
    standing_latched_ = true;
  }

  // the plans: fresh while t is in the last plan's horizon and that plan is younger than
  // safety.plan_stale_s. Without a fresh plan (the planner died, the link is cut) the controller's
  // fallback stepper takes over: capture-point steps in place (buildFallbackPlan), then standing
  // at a touchdown until a fresh plan comes (docs/reliability.md "Plans lost").
  const bool plan_fresh = updatePlanFreshness(t);

  // the gait: contact events and the operator's request
  ifc::GaitInputs in;
  in.state_seq = state_.seq;
  in.tick = state_.tick;
  in.t = t;
  in.contact = state_.contact;
  in.normal_force = state_.normal_force;
  for (int f = 0; f < 2; ++f) {
    in.sole_position[static_cast<std::size_t>(f)] =
        ws_.X_WF[static_cast<std::size_t>(f)].translation;
    in.sole_rotation[static_cast<std::size_t>(f)] = ws_.X_WF[static_cast<std::size_t>(f)].rotation;
  }
  in.command = commands_.at(t);
  // without a fresh plan the gait does not start; while walking, the fallback stepper takes
  // fallback_stepper.steps steps in place, then the gait stops at a touchdown
  if (!plan_fresh) {
    const bool more = plans_lost_ && gait_.state().steps - steps_at_loss_ <
                                         static_cast<std::uint64_t>(
                                             controller_.settings().fallback_stepper.steps);
    in.command.vx = in.command.vy = in.command.yaw_rate = 0.0;
    in.command.gait = more ? ifc::GaitRequest::kStep : ifc::GaitRequest::kStand;
  }
  in.planner_ready = plan_fresh;
  in.swing_target = tracker_.swingTarget();
  const ifc::GaitState& gait = gait_.update(in);
  {
    // the momentum observer: trusted unless an unmodelled contact is possible (the swing foot on
    // the ground, the first ticks after a touchdown) or the last QP failed
    const int sw = gait.swingFoot();
    const double since_touchdown = ifc::toSeconds(t - gait.stance_start);
    const bool trusted =
        ws_.solution.status == TscStatus::kSolved &&
        !(sw >= 0 && state_.contact[static_cast<std::size_t>(sw)]) &&
        !(gait.singleSupport() &&
          since_touchdown < controller_.settings().wrench_observer.gate_after_touchdown);
    wrench_observer_.update(ifc::toSeconds(t), ws_.data.h_G, trusted);
  }
  if (gait.mode == ifc::GaitMode::kStanding && last_gait_mode_ == ifc::GaitMode::kWalking) {
    stand_blend_ = true;
    stand_blend_start_ = t;
    stand_blend_from_ = ws_.data.com;
    stand_blend_from_velocity_ = ws_.data.com_velocity;
    stand_offset_latched_.setZero();
    if (plans_lost_) {
      const double omega = std::sqrt(-controller_.model().gravity().z() /
                                     std::max(0.3, standing_height_));
      const Eigen::Vector2d centre =
          controller_.standingReference(ws_, standing_height_).com_position.head<2>();
      const Eigen::Vector2d xi =
          ws_.data.com.head<2>() + ws_.data.com_velocity.head<2>() / omega;
      const double r = 0.25 * controller_.settings().fallback_stepper.step_width;
      stand_offset_latched_ = (xi - centre).cwiseMax(-r).cwiseMin(r);
    }
  }
  last_gait_mode_ = gait.mode;
  ifc::writeGaitState(gait, gait_msg_);
  for (int i = 0; i < 3; ++i) {
    gait_msg_.external_force_estimate[static_cast<std::size_t>(i)] = wrench_observer_.estimate()(i);
    gait_msg_.external_torque_estimate[static_cast<std::size_t>(i)] =
        wrench_observer_.estimate()(3 + i);
  }
  gait_msg_.header.source_id.assign(name_);

  // references: the plan on the gait's stance, or standing balance in double support
  bool tracking = false, no_plan = false;
  if (gait.singleSupport()) {
    // the planner's plan while fresh, else the fallback stepper's
    const ifc::Plan* tracked = plan_fresh ? &plan_ : nullptr;
    if (!plan_fresh && plans_lost_) {
      buildFallbackPlan(gait, t);
      tracked = &fallback_plan_;
    }
    const PlanStatus ps = tracked
                              ? tracker_.evaluate(*tracked, gait, t, ws_, swing_shape_, ref_)
                              : PlanStatus::kEmpty;
    const bool on_plan = ps == PlanStatus::kOk;
    tracking = on_plan && plan_fresh;
    no_plan = !tracking;
    const Vector6d& u_d = ref_.foot_wrench[static_cast<std::size_t>(gait.stance_foot)];
    if (on_plan && u_d(2) > 0.0 &&
        controller_.settings().plan_feedforward == TscSettings::PlanFeedforward::kContactWrench) {
      // what the planned contact wrench does in the QP's own model (no external wrench): the
      // push the planner was told of brings its share of the planned motion by itself
      const model::RobotModel& robot = controller_.model();
      const Eigen::Vector3d r =
          ws_.X_WF[static_cast<std::size_t>(gait.stance_foot)].translation - ws_.data.com;
      const Eigen::Vector3d k_dot = r.cross(u_d.head<3>()) + u_d.tail<3>();
      ref_.com_acceleration = u_d.head<3>() / robot.totalMass() + robot.gravity();
      ref_.angular_momentum_rate = k_dot;
      ref_.torso_omega_dot = ws_.data.I_com.ldlt().solve(k_dot);
    }
    if (ps != PlanStatus::kOk) {
      // nothing to track in single support: hold the stance and bring the swing foot down in place
      ref_ = controller_.standingReference(ws_, standing_height_);
      ref_.contact = gait.stance_foot == 0 ? ContactState::kRightStance : ContactState::kLeftStance;
      ref_.com_position.head<2>() =
          ws_.X_WF[static_cast<std::size_t>(gait.stance_foot)].translation.head<2>();
      ref_.swing.position = ws_.X_WF[static_cast<std::size_t>(gait.swingFoot())].translation;
      ref_.wrench_follows_com_task = true;
    }
  } else {
    tracker_.reset();
    ref_ = doubleSupportReference(gait, t);
  }

  ref_.external_force = external_force_;
  ref_.external_torque = external_torque_;
  const TscStatus status = controller_.solve(ref_, ws_);
  if (status == TscStatus::kSolved) {
    if (tracking) {
      setMode(ServiceMode::kTracking, "");
    } else if (plans_lost_) {
      ++fallbacks_;
      setMode(ServiceMode::kNoPlan,
              gait.singleSupport()
                  ? "plans lost (none fresh within safety.plan_stale_s): capture-point steps, "
                    "then standing"
                  : "plans lost (none fresh within safety.plan_stale_s): standing until they "
                    "return");
    } else if (no_plan) {
      ++fallbacks_;
      setMode(ServiceMode::kNoPlan, has_plan_ ? "plan expired while walking: stopping"
                                              : "walking without a plan: stopping");
    } else {
      setMode(ServiceMode::kStanding, "");
    }
  } else {
    ++fallbacks_;
    setMode(ServiceMode::kQpFallback, "QP failed: gravity compensation + joint damping");
  }
  if (status == TscStatus::kSolved) {
    const Vector6d rate = ws_.data.A_G * ws_.solution.qdd + ws_.data.dA_G_v;
    wrench_observer_.predict(ifc::toSeconds(t), ws_.data.h_G, rate);
  }
  fillCommand(ws_.solution, state.header.seq, state.header.sim_time_ns);
  answered_ = true;
  ++messages_out_;
  loop_time_us_ = static_cast<double>(steadyNowNs() - start) * 1e-3;
  return command_;
}

bool WbcNode::checkStale(std::int64_t now_ns, msg::JointCommand& command) {
  if (lockstep()) return false;
  if (last_state_wall_ns_ == 0)
    last_state_wall_ns_ = now_ns;  // the clock starts at the first check
  const double age_s = static_cast<double>(now_ns - last_state_wall_ns_) * 1e-9;
  if (age_s <= controller_.settings().safety.state_stale_s) return false;
  setMode(ServiceMode::kStateStale, messages_in_ == 0 ? "no RobotState yet: joint damping"
                                                      : "RobotState stale: joint damping");
  ++fallbacks_;
  dampingCommand(0, last_state_sim_ns_, command);
  ++messages_out_;
  return true;
}

void WbcNode::fillCommand(const TscSolution& solution, std::uint64_t state_seq,
                          std::int64_t sim_time_ns) {
  ifc::JointCommandData c;
  c.state_seq = state_seq;
  c.t = sim_time_ns;
  const bool damping = solution.joint_damping > 0.0;
  c.pd_enabled = damping;
  c.torque = solution.tau;
  c.q_des = layout::jointPositions(q_);
  c.kd.setConstant(damping ? solution.joint_damping : 0.0);
  ifc::writeJointCommand(c, command_);
  command_.header.source_id.assign(name_);
}

void WbcNode::dampingCommand(std::uint64_t state_seq, std::int64_t sim_time_ns,
                             msg::JointCommand& cmd) {
  ifc::JointCommandData c;
  c.state_seq = state_seq;
  c.t = sim_time_ns;
  c.pd_enabled = true;
  c.kd.setConstant(controller_.settings().safety.damping_kd);
  ifc::writeJointCommand(c, cmd);
  cmd.header.source_id.assign(name_);
}

msg::ServiceHealth WbcNode::health() const {
  msg::ServiceHealth h;
  h.header.sim_time_ns = last_state_sim_ns_;
  h.header.source_id.assign(name_);
  h.service.assign(name_);
  switch (mode_) {
    case ServiceMode::kTracking:
    case ServiceMode::kStanding:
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
