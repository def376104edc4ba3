#include "run.hpp"

#include <chrono>
#include <iostream>

#include "stride/wbc/service.hpp"

namespace stride::wbc {

namespace {
std::int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace

int runWbcService(const RunOptions& options, const model::RobotModel& robot,
                  bus::Participant& participant) {
  namespace topics = bus::topics;
  WbcService service(robot, options.settings);
  bus::Reader<msg::RobotState> state_in(participant, topics::kRobotState);
  bus::Reader<msg::LocomotionPlan> plan_in(participant, topics::kLocomotionPlan);
  bus::Reader<msg::SimClock> clock_in(participant, topics::kSimClock);
  bus::Writer<msg::JointCommand> command_out(participant, topics::kJointCommand);
  bus::Writer<msg::ServiceHealth> health_out(participant, topics::kServiceHealth);

  const std::int64_t start_ns = nowNs();
  std::int64_t last_health_ns = 0, last_stale_ns = 0;
  ServiceMode last_mode = service.mode();
  msg::RobotState state;
  msg::LocomotionPlan plan;
  msg::SimClock clock;
  msg::JointCommand damping;
  constexpr std::int64_t kHealthPeriodNs = 1'000'000'000;
  constexpr std::int64_t kStalePeriodNs = 10'000'000;  // damping commands at 100 Hz while stale

  while (!(options.stop && options.stop->load())) {
    if (clock_in.takeLatest(clock)) service.setLockstep(clock.lockstep);
    if (plan_in.takeLatest(plan)) service.onPlan(plan);
    if (state_in.waitFor(state, std::chrono::milliseconds(2))) {
      if (plan_in.takeLatest(plan)) service.onPlan(plan);  // a plan published for this tick
      command_out.write(service.onRobotState(state, nowNs()));
    }
    const std::int64_t now = nowNs();
    if (now - last_stale_ns >= kStalePeriodNs) {
      last_stale_ns = now;
      if (service.checkStale(now, damping)) command_out.write(damping);
    }
    if (now - last_health_ns >= kHealthPeriodNs || service.mode() != last_mode) {
      last_health_ns = now;
      last_mode = service.mode();
      const auto s = state_in.status(), p = plan_in.status();
      service.setBusCounters(s.rejected_invalid + p.rejected_invalid,
                             s.deadline_missed + p.deadline_missed);
      health_out.write(service.health());
    }
    if (options.duration_s > 0.0 && (now - start_ns) * 1e-9 >= options.duration_s) break;
  }
  if (!options.quiet) {
    const auto h = service.health();
    std::cerr << "stride-wbc: stopped: " << h.messages_in << " in, " << h.messages_out << " out, "
              << h.fallbacks << " fallback cycles, " << h.solver_failures << " QP failures, "
              << service.workspace().qp_fallbacks
              << " QPs handed from the active set to the interior point, " << h.rejected_invalid
              << " rejected, mode " << toString(service.mode()) << "\n";
  }
  return 0;
}

}  // namespace stride::wbc
