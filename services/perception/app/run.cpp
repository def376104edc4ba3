#include "run.hpp"

#include <chrono>
#include <iostream>
#include <memory>
#include <mutex>

#include "stride/perception/node.hpp"

namespace stride::perception {

namespace {
std::int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace

int runPerceptionService(const RunOptions& options, const model::RobotModel& robot,
                         bus::Participant& participant) {
  namespace topics = bus::topics;
  PerceptionNode node(robot, options.settings);
  node.setGroundTruth(options.ground_truth);
  // Every plan reaches the node (not only the newest): in lockstep the regions of a scan come from
  // the newest plan of a tick before the scan's, which a keep-latest read could skip. The node is
  // used under `node_mutex` from here on (the plan callback runs on a middleware thread).
  std::mutex node_mutex;
  bus::Reader<msg::HeightScan> scan_in(participant, topics::kHeightScan);
  bus::Reader<msg::RobotState> state_in(participant, topics::kRobotState);
  bus::Reader<msg::LocomotionPlan> plan_in(participant, topics::kLocomotionPlan);
  bus::Reader<msg::SimClock> clock_in(participant, topics::kSimClock);
  bus::Writer<msg::TerrainEstimate> estimate_out(participant, topics::kTerrainEstimate);
  bus::Writer<msg::ServiceHealth> health_out(participant, topics::kServiceHealth);
  bus::Writer<msg::LockstepAck> ack_out(participant, topics::kLockstepAck);
  plan_in.onData([&](const msg::LocomotionPlan& plan) {
    std::lock_guard lock(node_mutex);
    node.onPlan(plan, nowNs());
  });
  std::unique_lock lock(node_mutex);

  // large messages live here, not on the stack of every iteration
  auto scan = std::make_unique<msg::HeightScan>();
  msg::RobotState state;
  msg::SimClock clock;
  // lockstep: how long a scan waits for its tick's state and the plans announced before it (the
  // plant waits lockstep.timeout_s, 5 s by default, for this service's ack)
  constexpr auto kLockstepInputWait = std::chrono::milliseconds(1000);

  const std::int64_t start_ns = nowNs();
  const auto health_period_ns = static_cast<std::int64_t>(options.settings.health.period_s * 1e9);
  std::int64_t last_health_ns = 0;
  std::uint64_t write_failures = 0;
  NodeMode last_mode = node.mode();
  auto publishHealth = [&](std::int64_t now) {
    last_health_ns = now;
    last_mode = node.mode();
    const auto s = scan_in.status(), r = state_in.status(), p = plan_in.status(),
               e = estimate_out.status();
    node.setBusCounters(s.rejected_invalid + r.rejected_invalid + p.rejected_invalid,
                        s.deadline_missed + r.deadline_missed + e.deadline_missed);
    health_out.write(node.health());
  };

  // lockstep: the tick acked last; a re-sent state of it means the plant is still waiting (the
  // ack went out before its reader had matched), so the estimate and the ack go out again
  bool acked = false;
  std::uint64_t acked_tick = 0;
  // no scan is fused before the plant's SimClock says lockstep or realtime (it is transient-local:
  // it comes with discovery); in lockstep the plant re-sends the scan it waits on
  bool clock_seen = false;
  while (!(options.stop && options.stop->load())) {
    if (clock_in.takeLatest(clock)) {
      node.setLockstep(clock.lockstep);
      clock_seen = true;
    }
    if (state_in.takeLatest(state)) {
      node.onRobotState(state, nowNs());
      if (clock.lockstep && acked && state.tick == acked_tick) {
        write_failures += estimate_out.write(node.estimate()) ? 0 : 1;
        (void)ack_out.write(node.ack());
      }
    }
    lock.unlock();
    bool have_scan = false;
    if (clock_seen) {
      have_scan = scan_in.waitFor(*scan, std::chrono::milliseconds(5));
    } else if (clock_in.waitFor(clock, std::chrono::milliseconds(5))) {
      lock.lock();
      node.setLockstep(clock.lockstep);
      clock_seen = true;
      continue;
    }
    lock.lock();
    if (have_scan) {
      // the plant writes a tick's state before its scan: take that state first; in lockstep wait
      // (bounded) for the state of the scan's tick and the plans announced before it
      if (state_in.takeLatest(state)) node.onRobotState(state, nowNs());
      const auto give_up = std::chrono::steady_clock::now() + kLockstepInputWait;
      while (!node.inputsReadyFor(scan->tick) && std::chrono::steady_clock::now() < give_up &&
             !(options.stop && options.stop->load())) {
        lock.unlock();
        const bool got = state_in.waitFor(state, std::chrono::milliseconds(1));
        lock.lock();
        if (got) node.onRobotState(state, nowNs());
      }
      if (!node.inputsReadyFor(scan->tick)) node.inputsMissed();
      if (const msg::TerrainEstimate* estimate = node.onHeightScan(*scan, nowNs())) {
        write_failures += estimate_out.write(*estimate) ? 0 : 1;
        // after the estimate: the plant steps on once every ack of this tick is in
        if (clock.lockstep && node.acked()) {
          (void)ack_out.write(node.ack());
          acked = true;
          acked_tick = node.ack().tick;
        }
      }
    }
    const std::int64_t now = nowNs();
    node.checkStale(now);
    if (now - last_health_ns >= health_period_ns || node.mode() != last_mode) {
      if (!options.quiet && node.mode() != last_mode)
        std::cerr << "stride-perception: " << toString(node.mode())
                  << (node.reason()[0] ? std::string(": ") + node.reason() : std::string()) << "\n";
      publishHealth(now);
    }
    if (options.duration_s > 0.0 && (now - start_ns) * 1e-9 >= options.duration_s) break;
  }
  if (!options.quiet) {
    const auto h = node.health();
    std::cerr << "stride-perception: stopped: " << h.messages_in << " in, " << h.messages_out
              << " estimates, " << write_failures << " write failures, " << h.solver_failures
              << " regions without a plane, " << h.fallbacks << " estimates on the nominal step, "
              << h.rejected_invalid << " rejected, last update " << h.loop_time_us << " us, mode "
              << toString(node.mode()) << "\n";
  }
  return 0;
}

}  // namespace stride::perception
