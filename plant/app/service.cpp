#include "service.hpp"

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <mutex>
#include <set>
#include <thread>

#include "message_io.hpp"
#include "stride/plant/scenario_run.hpp"

namespace stride::plant {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Everything the service writes, and the one place that decides what is due after a tick.
struct Outputs {
  bus::Writer<msg::RobotState> state;
  bus::Writer<msg::ContactWrenches> contacts;
  bus::Writer<msg::HeightScan> scan;
  bus::Writer<msg::SimClock> clock;
  bus::Writer<msg::ServiceHealth> health;
  bus::Writer<msg::VelocityCommand> velocity;
  msg::RobotState state_msg{};
  msg::ContactWrenches contacts_msg{};
  msg::HeightScan scan_msg{};
  msg::SimClock clock_msg{};
  msg::ServiceHealth health_msg{};
  msg::VelocityCommand velocity_msg{};

  explicit Outputs(bus::Participant& p)
      : state(p, bus::topics::kRobotState),
        contacts(p, bus::topics::kContactWrenches),
        scan(p, bus::topics::kHeightScan),
        clock(p, bus::topics::kSimClock),
        health(p, bus::topics::kServiceHealth),
        velocity(p, bus::topics::kVelocityCommand) {}
};

}  // namespace

int runPlantService(const ServiceOptions& options, const model::RobotModel& robot,
                    bus::Participant& participant) {
  const Scenario& sc = options.scenario;
  const PlantModel plant_model(robot, sc.physics);
  ScenarioRun run(sc, plant_model);
  const bool lockstep = sc.mode == RunMode::kLockstep;
  auto say = [&](const std::string& line) {
    if (!options.quiet) std::fprintf(stderr, "stride-plant: %s\n", line.c_str());
  };

  Outputs out(participant);
  bus::Reader<msg::JointCommand> cmd_in(participant, bus::topics::kJointCommand);
  bus::Reader<msg::Disturbance> dist_in(participant, bus::topics::kDisturbance);
  bus::Reader<msg::LockstepAck> ack_in(participant, bus::topics::kLockstepAck);

  // disturbances and lockstep acks arrive on middleware threads; queue them for the loop
  std::mutex mutex;
  std::condition_variable ack_cv;
  std::deque<DisturbanceEvent> pending_disturbances;
  std::set<std::pair<uint64_t, std::string>> acks;
  dist_in.onData([&](const msg::Disturbance& d) {
    std::lock_guard lock(mutex);
    pending_disturbances.push_back(io::readDisturbance(d));
  });
  ack_in.onData([&](const msg::LockstepAck& a) {
    {
      std::lock_guard lock(mutex);
      acks.emplace(a.tick, std::string(a.service.view()));
    }
    ack_cv.notify_all();
  });

  const auto t0 = Clock::now();
  uint64_t tick_overruns = 0, stale_episodes = 0, messages_in = 0, messages_out = 0;
  double loop_time_us = 0.0;  // the last tick's step + publish compute time
  std::string health_reason;
  msg::HealthMode health_mode = msg::HealthMode::HEALTH_OK;

  auto publish = [&](bool force_state) {
    const PlantState& s = run.state();
    if (force_state || run.stateDue()) {
      io::writeRobotState(s, out.state_msg);
      messages_out += out.state.write(out.state_msg);
    }
    if (run.contactDue()) {
      io::writeContactWrenches(s, out.contacts_msg);
      messages_out += out.contacts.write(out.contacts_msg);
    }
    if (run.clockDue()) {
      out.clock_msg.header.sim_time_ns = io::toNs(s.time);
      out.clock_msg.header.source_id.assign(io::kSourceId);
      out.clock_msg.tick = s.tick;
      out.clock_msg.sim_time_ns = io::toNs(s.time);
      out.clock_msg.step_s = sc.physics.dt;
      out.clock_msg.lockstep = lockstep;
      const double wall = secondsSince(t0);
      out.clock_msg.real_time_factor = wall > 0.0 ? s.time / wall : 0.0;
      messages_out += out.clock.write(out.clock_msg);
    }
    if (run.scanDue()) {
      io::writeHeightScan(run.scan(), out.scan_msg);
      messages_out += out.scan.write(out.scan_msg);
    }
    if (run.velocityCommandDue()) {
      io::writeVelocityCommand(run.velocityCommandAt(s.time), s.time, out.velocity_msg);
      messages_out += out.velocity.write(out.velocity_msg);
    }
    if (run.healthDue()) {
      msg::ServiceHealth& h = out.health_msg;
      h.header.sim_time_ns = io::toNs(s.time);
      h.header.source_id.assign(io::kSourceId);
      h.service.assign("plant");
      h.mode = health_mode;
      h.reason.assign(health_reason);
      h.messages_in = messages_in;
      h.messages_out = messages_out;
      h.deadline_missed = run.deadlineMissesTotal() + cmd_in.status().deadline_missed;
      h.rejected_invalid = cmd_in.status().rejected_invalid;
      h.fallbacks = run.fallbackTicks();  // realtime ticks on a held command or on damping
      h.solver_failures = 0;
      h.loop_time_us = loop_time_us;
      messages_out += out.health.write(h);
    }
  };
  auto drainDisturbances = [&] {
    std::lock_guard lock(mutex);
    while (!pending_disturbances.empty()) {
      run.injectDisturbance(pending_disturbances.front());
      pending_disturbances.pop_front();
    }
  };

  PlantCommand command = run.plant().makeCommand();
  PlantCommand incoming = run.plant().makeCommand();
  msg::JointCommand cmd_msg{};
  std::string end_reason = "duration";
  int exit_code = kExitOk;
  say("scenario '" + sc.name + "' (" + sc.source + "), mode " + toString(sc.mode) + ", " +
      std::to_string(sc.duration) + " s");

  if (lockstep) {
    publish(true);
    const auto timeout = std::chrono::duration<double>(sc.lockstep.timeout_s);
    while (!run.finished()) {
      if (options.stop && options.stop->load()) {
        end_reason = "interrupted";
        break;
      }
      drainDisturbances();
      // a tick whose state went out waits for the command answering it (JointCommand.state_seq)
      if (run.stateDue() || run.state().tick == 0) {
        // Answers to any copy of this tick's state count: while waiting, the state is re-sent
        // every 100 ms for a reader that matched late (DDS discovery) or lost a sample. The copies
        // are identical, so the trajectory does not depend on which one is answered.
        const uint64_t expected = out.state.lastSeq();
        const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
        const Clock::duration republish = std::chrono::milliseconds(100);
        bool answered = false;
        while (!answered) {
          const auto left = deadline - Clock::now();
          if (left <= Clock::duration::zero()) break;
          if (!cmd_in.waitFor(cmd_msg, std::min(left, republish))) {
            if (deadline - Clock::now() > Clock::duration::zero())
              messages_out += out.state.write(out.state_msg);
            continue;
          }
          ++messages_in;
          if (cmd_msg.state_seq < expected || cmd_msg.state_seq > out.state.lastSeq())
            continue;  // an answer to an older tick's state
          if (!io::readJointCommand(cmd_msg, incoming)) {
            run.countInvalidCommand();
            continue;
          }
          command = incoming;
          answered = true;
        }
        const uint64_t tick = run.state().tick;
        for (const std::string& who : sc.lockstep.ack_from) {
          if (!answered) break;
          std::unique_lock lock(mutex);
          if (!ack_cv.wait_until(lock, deadline, [&] { return acks.count({tick, who}) > 0; })) {
            answered = false;
            end_reason =
                "timeout: no LockstepAck for tick " + std::to_string(tick) + " from '" + who + "'";
          }
        }
        if (!sc.lockstep.ack_from.empty()) {
          std::lock_guard lock(mutex);
          acks.erase(acks.begin(), acks.upper_bound({tick, std::string(1, '\x7f')}));
        }
        if (!answered) {
          if (end_reason == "duration")
            end_reason = "timeout: no JointCommand answering RobotState seq " +
                         std::to_string(expected) + " (tick " + std::to_string(run.state().tick) +
                         ") from '" + sc.lockstep.command_source + "' within " +
                         std::to_string(sc.lockstep.timeout_s) + " s";
          std::fprintf(stderr, "stride-plant: lockstep %s\n", end_reason.c_str());
          exit_code = kExitLockstepTimeout;
          break;
        }
      }
      const auto tick_start = Clock::now();
      run.step(command);
      publish(false);
      loop_time_us = 1e6 * secondsSince(tick_start);
    }
  } else {
    // wait (bounded) for a first command so the robot does not start on the damping fallback
    const auto start_deadline = Clock::now() + std::chrono::duration<double>(sc.lockstep.timeout_s);
    bool have_command = false;
    while (!have_command && Clock::now() < start_deadline) {
      publish(true);
      if (cmd_in.waitFor(cmd_msg, std::chrono::milliseconds(10)) &&
          io::readJointCommand(cmd_msg, incoming)) {
        command = incoming;
        have_command = true;
        ++messages_in;
      }
    }
    if (!have_command)
      say("realtime: no JointCommand from '" + sc.lockstep.command_source + "' within " +
          std::to_string(sc.lockstep.timeout_s) + " s; starting on the damping fallback");
    const auto dt =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(sc.physics.dt));
    const auto deadline = std::chrono::duration<double>(sc.realtime.command_deadline_s);
    const auto grace = std::chrono::duration<double>(sc.realtime.grace_period_s);
    auto last_command_wall = have_command ? Clock::now() : Clock::now() - deadline - grace;
    bool stale = !have_command, damping = !have_command;
    PlantCommand damping_command = run.plant().makeCommand();
    damping_command.pd_enabled = true;
    damping_command.kd.setConstant(sc.realtime.fallback_damping);
    auto next = Clock::now();
    while (!run.finished()) {
      if (options.stop && options.stop->load()) {
        end_reason = "interrupted";
        break;
      }
      drainDisturbances();
      const auto now = Clock::now();
      if (cmd_in.takeLatest(cmd_msg)) {
        ++messages_in;
        if (io::readJointCommand(cmd_msg, incoming)) {
          command = incoming;
          last_command_wall = now;
          if (stale)
            say("realtime: JointCommand back at t = " + std::to_string(run.state().time) + " s");
          stale = damping = false;
          health_mode = msg::HealthMode::HEALTH_OK;
          health_reason.clear();
        } else {
          run.countInvalidCommand();
        }
      }
      const auto age = now - last_command_wall;
      const PlantCommand* apply = &command;
      if (age > deadline + grace) {
        if (!damping) {
          say("realtime: JointCommand stale beyond the grace period at t = " +
              std::to_string(run.state().time) + " s: joint damping");
          damping = true;
          health_mode = msg::HealthMode::HEALTH_SAFE_STOP;
          health_reason = "no JointCommand: joint damping";
        }
        run.countDampingTick();
        apply = &damping_command;
      } else if (age > deadline) {
        if (!stale) {
          stale = true;
          ++stale_episodes;
          run.countDeadlineMiss(std::string(bus::topics::kJointCommand.spec.name));
          say("realtime: JointCommand missed its deadline at t = " +
              std::to_string(run.state().time) + " s: holding the last command");
          health_mode = msg::HealthMode::HEALTH_DEGRADED;
          health_reason = "JointCommand stale: holding the last command";
        }
        run.countHoldTick();
      }
      const auto tick_start = Clock::now();
      run.step(*apply);
      publish(false);
      loop_time_us = 1e6 * secondsSince(tick_start);
      next += dt;
      const auto after = Clock::now();
      if (after > next + dt) {
        ++tick_overruns;
        run.countDeadlineMiss("plant_tick");
        next = after;  // do not try to catch up a backlog
      } else {
        std::this_thread::sleep_until(next);
      }
    }
  }

  RunSummary summary = run.summary(secondsSince(t0), end_reason);
  // the middleware's own deadline accounting, per endpoint (the topic table's QoS deadlines)
  summary.deadline_misses[std::string(bus::topics::kJointCommand.spec.name) + " (dds reader)"] =
      cmd_in.status().deadline_missed;
  summary.deadline_misses[std::string(bus::topics::kRobotState.spec.name) + " (dds writer)"] =
      out.state.status().deadline_missed;
  summary.deadline_misses[std::string(bus::topics::kHeightScan.spec.name) + " (dds writer)"] =
      out.scan.status().deadline_missed;
  const std::string path = run.writeSummary(summary);
  say("end: " + end_reason + "; sim " + std::to_string(summary.sim_time) + " s, fell " +
      (summary.fell ? "yes" : "no") + ", real-time factor " +
      std::to_string(summary.real_time_factor) + (path.empty() ? "" : ", summary " + path));
  (void)tick_overruns;
  (void)stale_episodes;
  return exit_code;
}

int runStandaloneJointPd(const ServiceOptions& options, const model::RobotModel& robot, double kp,
                         double kd) {
  const Scenario& sc = options.scenario;
  const PlantModel plant_model(robot, sc.physics);
  ScenarioRun run(sc, plant_model);
  PlantCommand pd = run.plant().makeCommand();
  pd.pd_enabled = true;
  pd.q_des = robot.nominalConfiguration().tail(robot.numJoints());
  pd.kp.setConstant(kp);
  pd.kd.setConstant(kd);
  const auto t0 = Clock::now();
  std::string end_reason = "duration";
  while (!run.finished()) {
    if (options.stop && options.stop->load()) {
      end_reason = "interrupted";
      break;
    }
    run.step(pd);
  }
  if (run.fell()) end_reason = "fell";
  RunSummary summary = run.summary(secondsSince(t0), end_reason);
  summary.mode = "standalone_joint_pd";  // no bus, no lockstep partner
  const std::string path = run.writeSummary(summary);
  if (!options.quiet)
    std::fprintf(stderr,
                 "stride-plant: joint-PD stand-in, %s: sim %.3f s in %.3f s wall (x%.1f), fell %s, "
                 "min torso height %.3f m, log %s\n",
                 end_reason.c_str(), summary.sim_time, summary.wall_time, summary.real_time_factor,
                 summary.fell ? "yes" : "no", summary.min_torso_height, path.c_str());
  return kExitOk;
}

}  // namespace stride::plant
