#include "run.hpp"

#include <chrono>
#include <iostream>
#include <memory>

#include "stride/bus/faults.hpp"
#include "stride/interface/plant_run.hpp"
#include "stride/interface/time.hpp"
#include "stride/wbc/node.hpp"

namespace stride::wbc {

int runWbcService(const RunOptions& options, const model::RobotModel& robot,
                  bus::Participant& participant) {
  namespace topics = bus::topics;
  using interface::wallNowNs;
  auto node_ptr = std::make_unique<WbcNode>(robot, options.settings, options.gait);
  bus::Reader<msg::RobotState> state_in(participant, topics::kRobotState);
  // a faulty link on the plans (docs/bus.md "Link faults"; the MPC on another host)
  bus::FaultyReader<msg::LocomotionPlan> plan_in(
      participant, topics::kLocomotionPlan,
      options.faults.find(topics::kLocomotionPlan.spec.name, bus::FaultSide::kReader, "wbc"));
  // in lockstep a delayed plan is not awaited at the tick it announced (it is due later, or
  // lost): the controller takes what the link has released by each tick's sim time, so such a run
  // depends on the DDS timing too (docs/reliability.md)
  const bool await_plans = !plan_in.faulty();
  node_ptr->awaitFirstPlan(await_plans && options.await_first_plan);
  bus::Reader<msg::VelocityCommand> command_in(participant, topics::kVelocityCommand);
  bus::Reader<msg::SimClock> clock_in(participant, topics::kSimClock);
  bus::Writer<msg::JointCommand> command_out(participant, topics::kJointCommand);
  bus::Writer<msg::GaitState> gait_out(participant, topics::kGaitState);
  bus::Writer<msg::ServiceHealth> health_out(participant, topics::kServiceHealth);

  const std::int64_t start_ns = wallNowNs();
  std::int64_t last_health_ns = 0, last_stale_ns = 0;
  ServiceMode last_mode = node_ptr->mode();
  msg::RobotState state;
  msg::LocomotionPlan plan;
  msg::VelocityCommand velocity;
  msg::SimClock clock;
  msg::JointCommand damping;
  std::uint64_t plan_waits = 0, plan_wait_timeouts = 0, plant_restarts = 0;
  interface::PlantRunWatch plant_runs;
  // of the fallback cycles: joint damping at start-up, before the first RobotState and SimClock
  std::uint64_t start_up_damping = 0;
  bool state_seen = false, clock_seen = false;
  constexpr std::int64_t kHealthPeriodNs = 1'000'000'000;
  constexpr std::int64_t kStalePeriodNs = 10'000'000;  // damping commands at 100 Hz while stale
  // lockstep: how long to wait for an announced plan before answering without it
  const auto plan_wait_limit = std::chrono::duration<double>(options.plan_wait_timeout_s);

  auto takeInputs = [&] {
    if (clock_in.takeLatest(clock)) {
      node_ptr->onSimClock(clock);
      clock_seen = true;
    }
    while (command_in.takeLatest(velocity)) node_ptr->onVelocityCommand(velocity);
    if (plan_in.takeLatest(plan)) node_ptr->onPlan(plan);
  };

  while (!(options.stop && options.stop->load())) {
    takeInputs();
    if (state_in.waitFor(state, std::chrono::milliseconds(2))) {
      if (plant_runs.newRun(state.tick, wallNowNs())) {
        // a new plant run (the plant was restarted): its sim time starts again, and the gait,
        // the plans and the QP's warm start of the old run mean nothing in it
        std::cerr << "stride-wbc: a new plant run (tick " << state.tick << " after tick "
                  << plant_runs.previousTick() << " and " << plant_runs.silenceS()
                  << " s without a RobotState): starting over\n";
        node_ptr = std::make_unique<WbcNode>(robot, options.settings, options.gait);
        node_ptr->awaitFirstPlan(await_plans && options.await_first_plan);
        last_mode = node_ptr->mode();
        ++plant_restarts;
      }
      state_seen = true;
      plan_in.advance(state.header.sim_time_ns);  // the link's sim clock (lockstep faults)
      takeInputs();                               // a plan or command published for this tick
      if (await_plans && node_ptr->planMissingFor(state)) {
        // lockstep: the planner announced a plan for an earlier tick; it is on its way
        ++plan_waits;
        const auto deadline =
            std::chrono::steady_clock::now() +
            std::chrono::duration_cast<std::chrono::steady_clock::duration>(plan_wait_limit);
        while (node_ptr->planMissingFor(state) && std::chrono::steady_clock::now() < deadline &&
               !(options.stop && options.stop->load())) {
          if (plan_in.waitFor(plan, std::chrono::milliseconds(5))) node_ptr->onPlan(plan);
        }
        if (node_ptr->planMissingFor(state)) {
          ++plan_wait_timeouts;
          node_ptr->planWaitTimedOut();
          std::cerr << "stride-wbc: lockstep: the plan announced for tick "
                    << "before " << state.tick << " did not come within "
                    << options.plan_wait_timeout_s
                    << " s; not waiting for plans until one comes (the held plan, then "
                       "standing)\n";
        }
      }
      const msg::JointCommand& command = node_ptr->onRobotState(state, wallNowNs());
      gait_out.write(node_ptr->gaitState());
      command_out.write(command);
    }
    const std::int64_t now = wallNowNs();
    if (now - last_stale_ns >= kStalePeriodNs) {
      last_stale_ns = now;
      if (node_ptr->checkStale(now, damping)) {
        command_out.write(damping);
        if (!state_seen || !clock_seen) ++start_up_damping;
      }
    }
    if (now - last_health_ns >= kHealthPeriodNs || node_ptr->mode() != last_mode) {
      last_health_ns = now;
      last_mode = node_ptr->mode();
      const auto s = state_in.status(), p = plan_in.status();
      node_ptr->setBusCounters(s.rejected_invalid + p.rejected_invalid,
                               s.deadline_missed + p.deadline_missed);
      health_out.write(node_ptr->health());
    }
    if (options.duration_s > 0.0 &&
        static_cast<double>(now - start_ns) * 1e-9 >= options.duration_s)
      break;
  }
  if (plan_in.faulty())
    (void)bus::writeFaultReport("wbc", {{plan_in.spec(), plan_in.faultCounters()}});
  {
    const auto s = state_in.status(), p = plan_in.status();
    node_ptr->setBusCounters(s.rejected_invalid + p.rejected_invalid,
                             s.deadline_missed + p.deadline_missed);
  }
  const auto h = node_ptr->health();
  if (options.report) {
    *options.report = {.messages_in = h.messages_in,
                       .messages_out = h.messages_out,
                       .fallback_cycles = h.fallbacks,
                       .start_up_damping = start_up_damping,
                       .qp_failures = h.solver_failures,
                       .qp_hand_overs = node_ptr->workspace().qp_fallbacks,
                       .rejected_invalid = h.rejected_invalid,
                       .deadline_missed = h.deadline_missed,
                       .stale_plans_rejected = node_ptr->plansRejected(),
                       .plan_waits = plan_waits,
                       .plan_wait_timeouts = plan_wait_timeouts,
                       .plan_losses = node_ptr->planLosses(),
                       .steps = node_ptr->gait().steps};
  }
  if (!options.quiet) {
    std::cerr << "stride-wbc: stopped: " << h.messages_in << " in, " << h.messages_out << " out, "
              << h.fallbacks << " fallback cycles, " << start_up_damping
              << " damping cycles before the first state and clock, " << h.solver_failures
              << " QP failures, " << node_ptr->workspace().qp_fallbacks
              << " QP hand-overs (active set to interior point), " << h.rejected_invalid
              << " rejected, " << h.deadline_missed << " deadline misses, "
              << node_ptr->plansRejected() << " stale plans rejected, " << plan_waits
              << " lockstep plan waits, " << plan_wait_timeouts << " plan-wait timeouts, "
              << node_ptr->planLosses() << " plan losses, " << node_ptr->gait().steps << " steps, "
              << plant_restarts << " new plant runs, mode " << toString(node_ptr->mode()) << "\n";
  }
  return 0;
}

}  // namespace stride::wbc
