#include "stride/plant/node.hpp"

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "stride/interface/command.hpp"
#include "stride/interface/gait.hpp"
#include "stride/interface/plan.hpp"
#include "stride/interface/state.hpp"

namespace stride::plant {

namespace ifc = stride::interface;

namespace {

constexpr std::string_view kSourceId = "plant";
constexpr double kCommandLead = 0.1;  // s: the velocity schedule goes out this far ahead

template <class Msg>
void stamp(Msg& m, double sim_time) {
  m.header.sim_time_ns = ifc::toNanoseconds(sim_time);
  m.header.source_id.assign(kSourceId);
}

void copy3(const Eigen::Vector3d& v, std::array<double, 3>& out) { out = {v.x(), v.y(), v.z()}; }

const char* statusName(msg::SolveStatus s) {
  switch (s) {
    case msg::SolveStatus::SOLVE_SOLVED:
      return "solved";
    case msg::SolveStatus::SOLVE_MAX_ITERATIONS:
      return "max_iterations";
    case msg::SolveStatus::SOLVE_PRIMAL_INFEASIBLE:
      return "primal_infeasible";
    case msg::SolveStatus::SOLVE_DUAL_INFEASIBLE:
      return "dual_infeasible";
    case msg::SolveStatus::SOLVE_NUMERICAL_ERROR:
      return "numerical_error";
    case msg::SolveStatus::SOLVE_INVALID_INPUT:
      return "invalid_input";
    case msg::SolveStatus::SOLVE_NOT_RUN:
      return "not_run";
  }
  return "unknown";
}

}  // namespace

PlantNode::PlantNode(const Scenario& scenario, const model::RobotModel& robot)
    : scenario_(scenario), model_(robot, scenario.physics), run_(scenario_, model_) {
  // perception acks the HeightScans it fuses (docs/gait.md "Lockstep"): with scanning off it owes
  // nothing, and a plant that waited for it would wait for the timeout at the first tick
  std::vector<std::string> ack_from;
  for (const std::string& service : scenario_.lockstep.ack_from)
    if (service != "perception" || run_.scanPeriodTicks() > 0) ack_from.push_back(service);
  acks_.setServices(ack_from);
  command_ = run_.plant().makeCommand();
  incoming_ = run_.plant().makeCommand();
  damping_ = run_.plant().makeCommand();
  damping_.pd_enabled = true;
  damping_.kd.setConstant(scenario_.realtime.fallback_damping);
  // the run records, bounded: allocated and their pages touched here, so that neither the memory
  // nor a page fault comes in a tick (the soak saw the plant's RSS rise by 200 kB/min while they
  // filled: docs/reliability.md "The soak")
  touchdowns_.reserve(4096);
  gaps_.reserve(1024);
  plans_.reserve(1 << 14);
  touchdowns_.resize(touchdowns_.capacity());
  touchdowns_.clear();
  gaps_.resize(gaps_.capacity());
  gaps_.clear();
  plans_.resize(plans_.capacity());
  plans_.clear();
}

void PlantNode::say(const std::string& line) const {
  std::fprintf(stderr, "stride-plant: %s\n", line.c_str());
}

void PlantNode::onJointCommand(const msg::JointCommand& command, ifc::TimeNs now_wall) {
  ++messages_in_;
  if (!msg::isFinite(command)) {
    run_.countInvalidCommand();
    return;
  }
  if (lockstep()) {
    // only an answer to a copy of this tick's state counts (answers to older ticks are late)
    if (answered_ || command.state_seq < first_seq_ || command.state_seq > last_seq_) {
      ++ignored_answers_;
      return;
    }
  }
  ifc::JointCommandData c;
  ifc::readJointCommand(command, c);
  if (incoming_.torque.size() != ifc::kNumJoints) {
    run_.countInvalidCommand();
    return;
  }
  incoming_.torque = c.torque;
  incoming_.q_des = c.q_des;
  incoming_.qd_des = c.qd_des;
  incoming_.kp = c.kp;
  incoming_.kd = c.kd;
  incoming_.pd_enabled = c.pd_enabled;
  command_ = incoming_;
  if (lockstep()) {
    answered_ = true;
  } else {
    if (damping_on_ && have_command_ && !gaps_.empty() && gaps_.back().back_at < 0.0) {
      // the end of a gap that reached damping (the controller died or hung)
      CommandGapRecord& g = gaps_.back();
      g.back_at = run_.state().time;
      g.wall_s = ifc::toSeconds(now_wall - last_command_wall_);
      say("realtime: JointCommand back at t = " + std::to_string(g.back_at) + " s after " +
          std::to_string(g.wall_s) + " s without (held from t = " + std::to_string(g.held_from) +
          " s, damped from t = " + std::to_string(g.damping_from) + " s)");
    } else if (stale_) {
      if (!damping_on_) ++hold_only_gaps_;
      say("realtime: JointCommand back at t = " + std::to_string(run_.state().time) + " s");
    }
    stale_ = damping_on_ = false;
    health_mode_ = msg::HealthMode::HEALTH_OK;
    health_reason_.clear();
    last_command_wall_ = now_wall;
    have_command_ = true;
  }
}

void PlantNode::onDisturbance(const msg::Disturbance& d) {
  ++messages_in_;
  if (!msg::isFinite(d)) return;
  DisturbanceEvent e;
  e.start = ifc::toSeconds(d.start_time_ns);
  e.duration = ifc::toSeconds(d.duration_ns);
  e.force = Eigen::Vector3d(d.force[0], d.force[1], d.force[2]);
  e.torque = Eigen::Vector3d(d.torque[0], d.torque[1], d.torque[2]);
  run_.injectDisturbance(e);
}

void PlantNode::onLockstepAck(const msg::LockstepAck& ack) {
  ++messages_in_;
  const bool was_dropped = acks_.dropped(ack.service.view());
  acks_.receive(ack.tick, ack.service.view(), ack.next_tick);
  if (was_dropped)
    say("lockstep: '" + std::string(ack.service.view()) + "' acks again (tick " +
        std::to_string(ack.tick) + ", next " + std::to_string(ack.next_tick) +
        "): waiting for it again from then");
}

void PlantNode::dropAcker(const std::string& service, double waited_s) {
  if (!acks_.drop(service)) return;
  ++acks_dropped_;
  say("lockstep: no LockstepAck from '" + service + "' for tick " +
      std::to_string(run_.state().tick) + " (t = " + std::to_string(run_.state().time) +
      " s) within " + std::to_string(waited_s) +
      " s: stepping on without it until it acks again (docs/reliability.md)");
}

void PlantNode::onGaitState(const msg::GaitState& gait) {
  ++messages_in_;
  if (!msg::isFinite(gait)) return;
  gait_ = gait;
  // a new touchdown since the last state seen (two cannot happen within one sample's gap: they
  // are at least half a stance apart)
  if (gait.steps > recorded_steps_ &&
      gait.last_touchdown.kind != msg::TouchdownKind::TOUCHDOWN_NONE) {
    ifc::GaitState g;
    ifc::readGaitState(gait, g);
    const ifc::TouchdownEvent& e = g.last_touchdown;
    TouchdownRecord r;
    r.foot = e.foot;
    r.kind = ifc::toString(e.kind);
    r.tick = e.tick;
    r.time = ifc::toSeconds(e.time);
    r.planned_time = ifc::toSeconds(e.planned_time);
    r.liftoff_time = ifc::toSeconds(e.liftoff_time);
    r.planned = e.planned_position;
    r.actual = e.actual_position;
    r.terrain_minus_plan = run_.terrain().height(e.actual_position.x(), e.actual_position.y()) -
                           e.planned_position.z();
    if (touchdowns_.size() < touchdowns_.capacity()) touchdowns_.push_back(r);
    recorded_steps_ = gait.steps;
  }
}

void PlantNode::onPlan(const msg::LocomotionPlan& plan) {
  ++messages_in_;
  if (plan.observation_tick == last_plan_tick_ && !plans_.empty()) return;
  last_plan_tick_ = plan.observation_tick;
  PlanRecord r;
  r.time = ifc::toSeconds(plan.observation_sim_time_ns);
  r.source = std::string(plan.header.source_id.view());
  r.status = statusName(plan.stats.status);
  r.iterations = static_cast<int>(plan.stats.iterations);
  r.solve_time_us = plan.stats.solve_time_us;
  r.total_time_us = plan.stats.total_time_us;
  r.degraded = plan.degraded;
  if (plans_.size() < plans_.capacity()) plans_.push_back(r);
}

void PlantNode::statePublished(std::uint64_t seq) {
  if (lockstep() && first_seq_ != 0) {  // a copy of this tick's state: a re-send
    ++state_resends_;
    if (run_.state().tick > 0) ++state_resends_after_start_;
  }
  if (first_seq_ == 0 || seq < first_seq_) first_seq_ = seq;
  last_seq_ = std::max(last_seq_, seq);
}

bool PlantNode::acksReady() const { return acks_.satisfied(run_.state().tick); }

std::string PlantNode::waitingFor() const {
  if (!answered_) return scenario_.lockstep.command_source;
  return std::string(acks_.missing(run_.state().tick));
}

void PlantNode::stepLockstep() {
  const auto t0 = std::chrono::steady_clock::now();
  run_.step(command_);
  answered_ = false;
  first_seq_ = last_seq_ = 0;
  loop_time_us_ =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
}

void PlantNode::stepRealtime(ifc::TimeNs now_wall) {
  const auto t0 = std::chrono::steady_clock::now();
  const double age = ifc::toSeconds(now_wall - last_command_wall_);
  const double deadline = scenario_.realtime.command_deadline_s;
  const double grace = scenario_.realtime.grace_period_s;
  const PlantCommand* apply = &command_;
  if (!have_command_ || age > deadline + grace) {
    if (!damping_on_) {
      say("realtime: JointCommand stale beyond the grace period at t = " +
          std::to_string(run_.state().time) + " s: joint damping");
      if (have_command_ && gaps_.size() < gaps_.capacity()) {
        CommandGapRecord g;
        g.held_from = stale_ ? stale_since_ : run_.state().time;
        g.damping_from = run_.state().time;
        gaps_.push_back(g);
      }
      damping_on_ = true;
      health_mode_ = msg::HealthMode::HEALTH_SAFE_STOP;
      health_reason_ = "no JointCommand: joint damping";
    }
    run_.countDampingTick();
    if (have_command_ && !gaps_.empty() && gaps_.back().back_at < 0.0) ++gaps_.back().damping_ticks;
    apply = &damping_;
  } else if (age > deadline) {
    if (!stale_) {
      stale_ = true;
      stale_since_ = run_.state().time;
      run_.countDeadlineMiss("stride/joint_command");
      say("realtime: JointCommand missed its deadline at t = " + std::to_string(run_.state().time) +
          " s: holding the last command");
      health_mode_ = msg::HealthMode::HEALTH_DEGRADED;
      health_reason_ = "JointCommand stale: holding the last command";
    }
    run_.countHoldTick();
  }
  run_.step(*apply);
  loop_time_us_ =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
}

void writeRobotState(const PlantState& s, msg::RobotState& out) {
  ifc::MeasuredState m;
  m.tick = s.tick;
  m.t = ifc::toNanoseconds(s.time);
  m.q = s.q;
  m.v = s.v;
  for (std::size_t f = 0; f < 2; ++f) {
    m.contact[f] = s.feet[f].in_contact;
    m.normal_force[f] = s.feet[f].normal_force;
  }
  ifc::writeRobotState(m, out);
  out.header.source_id.assign(kSourceId);
}

void writeHeightScan(const HeightScanData& scan, msg::HeightScan& out) {
  stamp(out, scan.sim_time);
  copy3(scan.sensor_position, out.sensor_position);
  const std::size_t n =
      std::min<std::size_t>(out.samples.size(), static_cast<std::size_t>(scan.sample_count));
  out.sample_count = static_cast<std::uint32_t>(n);
  for (std::size_t i = 0; i < n; ++i) {
    copy3(scan.position[i], out.samples[i].position);
    out.samples[i].valid = scan.valid[i];
  }
  for (std::size_t i = n; i < out.samples.size(); ++i) out.samples[i] = msg::HeightSample{};
}

void PlantNode::collectOutputs(bool force_state, double wall_seconds, PlantOutputs& out) {
  const PlantState& s = run_.state();
  out.state = force_state || run_.stateDue();
  if (out.state) writeRobotState(s, out.state_msg);
  out.contacts = run_.contactDue();
  if (out.contacts) {
    stamp(out.contacts_msg, s.time);
    for (std::size_t f = 0; f < 2; ++f) {
      const FootContactState& in = s.feet[f];
      msg::FootWrench& w = out.contacts_msg.feet[f];
      w.in_contact = in.in_contact;
      copy3(in.force_W, w.force);
      copy3(in.torque_W, w.torque);
      copy3(in.cop_W, w.cop);
    }
  }
  out.clock = run_.clockDue();
  if (out.clock) {
    stamp(out.clock_msg, s.time);
    out.clock_msg.tick = s.tick;
    out.clock_msg.sim_time_ns = ifc::toNanoseconds(s.time);
    out.clock_msg.step_s = scenario_.physics.dt;
    out.clock_msg.lockstep = lockstep();
    out.clock_msg.real_time_factor = wall_seconds > 0.0 ? s.time / wall_seconds : 0.0;
  }
  out.scan = run_.scanDue();
  if (out.scan) {
    writeHeightScan(run_.scan(), out.scan_msg);
    // lockstep: perception acks this tick and announces the next scan's (docs/gait.md)
    out.scan_msg.tick = s.tick;
    out.scan_msg.next_tick = s.tick + run_.scanPeriodTicks();
  }
  // the velocity schedule: each entry once, kCommandLead ahead of the time it applies (so that in
  // lockstep every service switches at that tick), one per tick; the newest repeated at the rate
  out.velocity = false;
  const auto& schedule = scenario_.velocity_commands;
  if (next_command_ < schedule.size() && schedule[next_command_].time <= s.time + kCommandLead) {
    published_command_ = next_command_++;
    have_published_command_ = true;
    out.velocity = true;
  } else if (have_published_command_ && run_.velocityCommandDue()) {
    out.velocity = true;
  }
  if (out.velocity) {
    const VelocityCommandPoint& p = schedule[published_command_];
    ifc::VelocityCommand c;
    c.vx = p.vx;
    c.vy = p.vy;
    c.yaw_rate = p.yaw_rate;
    c.gait = p.gait;
    c.effective = ifc::toNanoseconds(p.time);
    ifc::writeVelocityCommand(c, out.velocity_msg);
    out.velocity_msg.header.source_id.assign(kSourceId);
  }
  out.health = run_.healthDue();
  if (out.health) {
    msg::ServiceHealth& h = out.health_msg;
    stamp(h, s.time);
    h.service.assign("plant");
    h.mode = health_mode_;
    h.reason.assign(health_reason_);
    h.messages_in = messages_in_;
    h.messages_out = messages_out_;
    h.deadline_missed = run_.deadlineMissesTotal();
    h.rejected_invalid = run_.invalidCommands();
    h.fallbacks = run_.fallbackTicks();
    h.solver_failures = 0;
    h.loop_time_us = loop_time_us_;
  }
  messages_out_ += out.state + out.contacts + out.clock + out.scan + out.velocity + out.health;
}

RunSummary PlantNode::finish(double wall_seconds, const std::string& end_reason,
                             const std::map<std::string, std::uint64_t>& extra_deadline_misses,
                             std::string& path) {
  RunSummary summary = run_.summary(wall_seconds, end_reason);
  for (const auto& [topic, count] : extra_deadline_misses) summary.deadline_misses[topic] = count;
  summary.touchdowns = touchdowns_;
  summary.plans = plans_;
  summary.steps = gait_.steps;
  summary.early_touchdowns = gait_.early_touchdowns;
  summary.on_time_touchdowns = gait_.on_time_touchdowns;
  summary.late_touchdowns = gait_.late_touchdowns;
  summary.forced_touchdowns = gait_.forced_touchdowns;
  summary.lockstep_acks_dropped = acks_dropped_;
  summary.command_gaps = gaps_;
  summary.hold_only_gaps = hold_only_gaps_;
  summary.lockstep_state_resends = state_resends_;
  summary.lockstep_state_resends_after_start = state_resends_after_start_;
  summary.lockstep_ignored_answers = ignored_answers_;
  path = run_.writeSummary(summary);
  return summary;
}

}  // namespace stride::plant
