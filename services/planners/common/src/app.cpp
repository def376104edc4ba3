#include "stride/planners/app.hpp"

#include <chrono>
#include <cstdio>
#include <exception>
#include <string>
#include <thread>

#include "stride/app/cli.hpp"
#include "stride/app/exit_codes.hpp"
#include "stride/bus/bus.hpp"
#include "stride/interface/time.hpp"
#include "stride/planners/node.hpp"

namespace stride::planners {

int runLipPlannerApp(int argc, char** argv, const PlannerAppSpec& spec) {
  const std::string tag = "stride-" + spec.name;
  app::CommandLine cli(tag,
                       "[--config FILE] [--gait FILE] [--rate HZ] [--duration S]\n"
                       "                  [--dds fast|cyclone|inproc] [--domain N] [--model URDF]");
  cli.option("config").option("gait").option("rate").option("duration").option("dds");
  cli.option("domain").option("model").option("scenario");
  if (!cli.parse(argc, argv)) return cli.exitCode();
  const app::StopFlag stop;

  std::unique_ptr<model::RobotModel> robot;
  std::unique_ptr<LipPlanner> planner;
  std::unique_ptr<LipPlannerNode> node;
  std::unique_ptr<bus::Participant> participant;
  double rate_hz = 50.0, duration = 0.0;
  const std::string config = cli.value("config", spec.default_config);
  try {
    robot = std::make_unique<model::RobotModel>(
        model::loadRobotModel(cli.value("model", model::defaultModelPath())));
    planner = spec.make(config, *robot, rate_hz);
    if (cli.has("rate")) rate_hz = cli.number("rate", rate_hz);
    if (!(rate_hz > 0.0 && rate_hz <= 1000.0)) {
      throw std::invalid_argument("--rate = '" + cli.value("rate", "") +
                                  "': expected a rate in (0, 1000] Hz");
    }
    duration = cli.seconds("duration", 0.0);
    const interface::GaitSettings gait =
        interface::loadGaitSettings(cli.value("gait", interface::defaultGaitConfigPath()));
    node = std::make_unique<LipPlannerNode>(*robot, *planner, gait, rate_hz);
    participant = bus::makeParticipant({.vendor = bus::vendorFromArgs(argc, argv),
                                        .domain_id = bus::domainFromArgs(argc, argv),
                                        .name = spec.name});
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", tag.c_str(), e.what());
    return app::kExitBadInput;
  }

  try {
    namespace topics = bus::topics;
    bus::Reader<msg::SimClock> clock_in(*participant, topics::kSimClock);
    bus::Reader<msg::RobotState> state_in(*participant, topics::kRobotState);
    bus::Reader<msg::GaitState> gait_in(*participant, topics::kGaitState);
    bus::Reader<msg::VelocityCommand> command_in(*participant, topics::kVelocityCommand);
    bus::Writer<msg::LocomotionPlan> plan_out(*participant, topics::kLocomotionPlan);
    bus::Writer<msg::LockstepAck> ack_out(*participant, topics::kLockstepAck);
    bus::Writer<msg::ServiceHealth> health_out(*participant, topics::kServiceHealth);
    std::fprintf(stderr, "%s: planning at %.1f Hz on %s, domain %d, config %s\n", tag.c_str(),
                 rate_hz, std::string(bus::toString(participant->vendor())).c_str(),
                 participant->domainId(), config.c_str());

    using Clock = std::chrono::steady_clock;
    const auto period =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));
    const auto start = Clock::now();
    auto next_realtime = start;
    auto last_health = start - std::chrono::seconds(10);
    auto clock = std::make_unique<msg::SimClock>();
    auto state = std::make_unique<msg::RobotState>();
    auto gait_msg = std::make_unique<msg::GaitState>();
    msg::VelocityCommand command;
    auto take = [&] {
      if (clock_in.takeLatest(*clock)) node->onSimClock(*clock);
      if (command_in.takeLatest(command)) node->onVelocityCommand(command);
      if (gait_in.takeLatest(*gait_msg)) node->onGaitState(*gait_msg);
      if (state_in.takeLatest(*state)) node->onRobotState(*state, interface::wallNowNs());
    };
    while (!stop.requested()) {
      const auto now = Clock::now();
      if (duration > 0.0 && now - start >= std::chrono::duration<double>(duration)) break;
      if (node->clockSeen() && node->lockstep()) {
        // sim time: plan as soon as the due tick's state and gait are in (stride-mpc's loop)
        take();
        if (node->step(interface::wallNowNs()) || node->takeRepeatOwed()) {
          (void)plan_out.write(node->planMessage());
          (void)ack_out.write(node->ackMessage());
        } else if (!node->readyToSolve()) {
          if (state_in.waitFor(*state, std::chrono::milliseconds(1)))
            node->onRobotState(*state, interface::wallNowNs());
          if (gait_in.takeLatest(*gait_msg)) node->onGaitState(*gait_msg);
        }
      } else {
        // wall time: one cycle per period on the newest inputs
        std::this_thread::sleep_until(next_realtime);
        take();
        if (node->clockSeen() && node->step(interface::wallNowNs()))
          (void)plan_out.write(node->planMessage());
        next_realtime += period;
        if (next_realtime < Clock::now()) next_realtime = Clock::now();  // no backlog
      }
      if (node->healthChanged() || Clock::now() - last_health >= std::chrono::seconds(1)) {
        last_health = Clock::now();
        const auto s = state_in.status(), g = gait_in.status(), c = command_in.status();
        node->setBusCounters(
            s.rejected_invalid + g.rejected_invalid + c.rejected_invalid,
            s.deadline_missed + g.deadline_missed + plan_out.status().deadline_missed);
        (void)health_out.write(node->health());
      }
    }
    const NodeCounters& c = node->counters();
    std::fprintf(stderr, "%s: stopped (plans out %llu, failed plans %llu, late stances %llu)\n",
                 tag.c_str(), static_cast<unsigned long long>(c.plans_out),
                 static_cast<unsigned long long>(c.failed_plans),
                 static_cast<unsigned long long>(c.late_stances));
    return app::kExitOk;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", tag.c_str(), e.what());
    return app::kExitFailure;
  }
}

}  // namespace stride::planners
