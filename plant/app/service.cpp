#include "service.hpp"

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <map>
#include <mutex>
#include <thread>

#include "stride/app/exit_codes.hpp"
#include "stride/interface/time.hpp"
#include "stride/plant/node.hpp"

namespace stride::plant {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

int runPlantService(const ServiceOptions& options, const model::RobotModel& robot,
                    bus::Participant& participant) {
  namespace topics = bus::topics;
  const Scenario& sc = options.scenario;
  PlantNode node(sc, robot);
  auto say = [&](const std::string& line) {
    if (!options.quiet) std::fprintf(stderr, "stride-plant: %s\n", line.c_str());
  };

  bus::Writer<msg::RobotState> state_out(participant, topics::kRobotState);
  bus::Writer<msg::ContactWrenches> contacts_out(participant, topics::kContactWrenches);
  bus::Writer<msg::HeightScan> scan_out(participant, topics::kHeightScan);
  bus::Writer<msg::SimClock> clock_out(participant, topics::kSimClock);
  bus::Writer<msg::ServiceHealth> health_out(participant, topics::kServiceHealth);
  bus::Writer<msg::VelocityCommand> velocity_out(participant, topics::kVelocityCommand);
  // disturbances and lockstep acks arrive on middleware threads, every one of them matters; the
  // queues are declared before the readers whose callbacks use them, so they outlive them
  std::mutex mutex;
  std::condition_variable ack_cv;
  std::deque<msg::Disturbance> disturbances;
  std::deque<msg::LockstepAck> acks;
  bus::Reader<msg::JointCommand> cmd_in(participant, topics::kJointCommand);
  bus::Reader<msg::Disturbance> dist_in(participant, topics::kDisturbance);
  bus::Reader<msg::LockstepAck> ack_in(participant, topics::kLockstepAck);
  bus::Reader<msg::GaitState> gait_in(participant, topics::kGaitState);
  bus::Reader<msg::LocomotionPlan> plan_in(participant, topics::kLocomotionPlan);
  dist_in.onData([&](const msg::Disturbance& d) {
    std::lock_guard lock(mutex);
    disturbances.push_back(d);
  });
  ack_in.onData([&](const msg::LockstepAck& a) {
    {
      std::lock_guard lock(mutex);
      acks.push_back(a);
    }
    ack_cv.notify_all();
  });
  auto drainEvents = [&] {
    std::lock_guard lock(mutex);
    while (!disturbances.empty()) {
      node.onDisturbance(disturbances.front());
      disturbances.pop_front();
    }
    while (!acks.empty()) {
      node.onLockstepAck(acks.front());
      acks.pop_front();
    }
  };
  msg::GaitState gait;
  msg::LocomotionPlan plan;
  auto takeRecords = [&] {
    if (gait_in.takeLatest(gait)) node.onGaitState(gait);
    if (plan_in.takeLatest(plan)) node.onPlan(plan);
  };

  const auto t0 = Clock::now();
  PlantOutputs out;
  auto publish = [&](bool force_state) {
    node.collectOutputs(force_state, secondsSince(t0), out);
    if (out.state && state_out.write(out.state_msg)) node.statePublished(state_out.lastSeq());
    if (out.contacts) (void)contacts_out.write(out.contacts_msg);
    if (out.clock) (void)clock_out.write(out.clock_msg);
    if (out.scan) (void)scan_out.write(out.scan_msg);
    if (out.velocity) (void)velocity_out.write(out.velocity_msg);
    if (out.health) {
      const auto c = cmd_in.status();
      out.health_msg.rejected_invalid += c.rejected_invalid;
      out.health_msg.deadline_missed += c.deadline_missed;
      (void)health_out.write(out.health_msg);
    }
  };

  msg::JointCommand cmd_msg{};
  std::string end_reason = "duration";
  int exit_code = app::kExitOk;
  say("scenario '" + sc.name + "' (" + sc.source + "), mode " + toString(sc.mode) + ", " +
      std::to_string(sc.duration) + " s");

  if (node.lockstep()) {
    publish(true);
    const auto timeout = std::chrono::duration<double>(sc.lockstep.timeout_s);
    const Clock::duration republish = std::chrono::milliseconds(100);
    while (!node.finished()) {
      if (options.stop && options.stop->load()) {
        end_reason = "interrupted";
        break;
      }
      // Wait for the command answering this tick's state and for the acks owed. Answers to any
      // copy of the state count: while waiting, the state is re-sent every 100 ms for a reader
      // that matched late (DDS discovery) or lost a sample; the copies are identical, so the
      // trajectory does not depend on which one is answered.
      const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
      auto next_resend = Clock::now() + republish;
      bool ready = false;
      bool stopped = false;
      while (true) {
        if (options.stop && options.stop->load()) {
          stopped = true;  // SIGTERM while waiting: stop cleanly, not after the timeout
          break;
        }
        drainEvents();
        if (node.commandReady() && node.acksReady()) {
          ready = true;
          break;
        }
        const auto now = Clock::now();
        if (now >= deadline) break;
        if (now >= next_resend) {
          if (state_out.write(out.state_msg)) node.statePublished(state_out.lastSeq());
          // and the tick's scan: perception acks scans, and a late-matched reader missed it
          if (out.scan) (void)scan_out.write(out.scan_msg);
          next_resend = now + republish;
        }
        const auto wait = std::min(
            {deadline - now, next_resend - now, Clock::duration(std::chrono::milliseconds(50))});
        if (!node.commandReady()) {
          if (cmd_in.waitFor(cmd_msg, wait)) node.onJointCommand(cmd_msg, interface::wallNowNs());
        } else {
          std::unique_lock lock(mutex);
          ack_cv.wait_for(lock, wait, [&] { return !acks.empty(); });
        }
      }
      if (stopped) {
        end_reason = "interrupted";
        break;
      }
      if (!ready && node.commandReady()) {
        // an acker is gone (killed, or its link cut): the plant steps on without it, and the
        // controller, whose plans stopped, stands (docs/reliability.md "Plans lost")
        node.dropAcker(node.waitingFor(), sc.lockstep.timeout_s);
        continue;  // wait again: the others, if any, still owe this tick
      }
      if (!ready) {
        const std::string who = node.waitingFor();
        end_reason = "timeout: no JointCommand answering RobotState seq " +
                     std::to_string(out.state_msg.header.seq) + " (tick " +
                     std::to_string(node.run().state().tick) + ") from '" + who + "' within " +
                     std::to_string(sc.lockstep.timeout_s) + " s";
        std::fprintf(stderr, "stride-plant: lockstep %s\n", end_reason.c_str());
        exit_code = app::kExitLockstepTimeout;
        break;
      }
      takeRecords();
      node.stepLockstep();
      publish(false);
    }
  } else {
    // wait (bounded) for a first command so the robot does not start on the damping fallback
    const auto start_deadline = Clock::now() + std::chrono::duration<double>(sc.lockstep.timeout_s);
    while (!node.haveCommand() && Clock::now() < start_deadline &&
           !(options.stop && options.stop->load())) {
      publish(true);
      if (cmd_in.waitFor(cmd_msg, std::chrono::milliseconds(10)))
        node.onJointCommand(cmd_msg, interface::wallNowNs());
    }
    if (!node.haveCommand())
      say("realtime: no JointCommand from '" + sc.lockstep.command_source + "' within " +
          std::to_string(sc.lockstep.timeout_s) + " s; starting on the damping fallback");
    const auto dt =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(sc.physics.dt));
    auto next = Clock::now();
    while (!node.finished()) {
      if (options.stop && options.stop->load()) {
        end_reason = "interrupted";
        break;
      }
      drainEvents();
      takeRecords();
      if (cmd_in.takeLatest(cmd_msg)) node.onJointCommand(cmd_msg, interface::wallNowNs());
      node.stepRealtime(interface::wallNowNs());
      publish(false);
      next += dt;
      const auto after = Clock::now();
      if (after > next + dt) {
        node.run().countDeadlineMiss("plant_tick");
        next = after;  // do not try to catch up a backlog
      } else {
        std::this_thread::sleep_until(next);
      }
    }
  }

  // no callback may run into the queues once the loop is done
  dist_in.onData(nullptr);
  ack_in.onData(nullptr);
  std::string path;
  // the middleware's own deadline accounting, per endpoint (the topic table's QoS deadlines)
  const std::map<std::string, std::uint64_t> dds_deadlines{
      {"stride/joint_command (dds reader)", cmd_in.status().deadline_missed},
      {"stride/robot_state (dds writer)", state_out.status().deadline_missed},
      {"stride/height_scan (dds writer)", scan_out.status().deadline_missed}};
  const RunSummary summary = node.finish(secondsSince(t0), end_reason, dds_deadlines, path);
  say("end: " + end_reason + "; sim " + std::to_string(summary.sim_time) + " s, fell " +
      (summary.fell ? "yes" : "no") + ", real-time factor " +
      std::to_string(summary.real_time_factor) + (path.empty() ? "" : ", summary " + path));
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
  return app::kExitOk;
}

}  // namespace stride::plant
