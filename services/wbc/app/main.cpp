// stride-wbc: the whole-body controller service. Subscribes RobotState, LocomotionPlan,
// VelocityCommand and SimClock; publishes a GaitState and a JointCommand per RobotState and a
// ServiceHealth heartbeat (1 Hz and on mode change).
//
//   stride-wbc [--dds fast|cyclone|inproc] [--domain N] [--config deploy/config/tsc.yaml]
//              [--gait deploy/config/gait.yaml] [--model URDF] [--duration SECONDS]
//              [--scenario FILE] [--faults TEXT]... [--plan-wait-timeout S] [--await-first-plan]
//              [--quiet]
//
// --scenario and --faults (or $STRIDE_LINK_FAULTS) give link faults on the plans it reads
// (docs/bus.md "Link faults"); --plan-wait-timeout bounds, in lockstep, the wait for a plan the
// planner announced (default 2 s, below the plant's 5 s lockstep timeout; then it stops waiting
// until a plan comes: docs/reliability.md).
// --await-first-plan (lockstep, a planner in the stack; deploy/launch.sh passes it when it starts
// one) waits the same way for the first plan, which no earlier plan announces (docs/gait.md).
//
// Exit codes (stride/app/exit_codes.hpp): 0 stopped, 2 bad configuration, model, argument or DDS
// vendor (one line naming the file, key and value).
#include <iostream>
#include <memory>
#include <string>

#include "run.hpp"
#include "stride/app/cli.hpp"
#include "stride/app/exit_codes.hpp"
#include "stride/bus/bus.hpp"
#include "stride/model/model.hpp"
#include "stride/wbc/settings.hpp"

int main(int argc, char** argv) {
  using namespace stride;
  app::CommandLine cli(
      "stride-wbc",
      "[--dds fast|cyclone|inproc] [--domain N] [--config FILE] [--gait FILE]\n"
      "                  [--model URDF] [--duration S] [--scenario FILE]\n"
      "                  [--faults TEXT] [--plan-wait-timeout S] [--await-first-plan]\n"
      "                  [--quiet]");
  cli.option("dds").option("domain").option("config").option("gait").option("model");
  cli.option("duration").option("scenario").option("faults").option("plan-wait-timeout");
  cli.flag("quiet").flag("await-first-plan");
  if (!cli.parse(argc, argv)) return cli.exitCode();
  const app::StopFlag stop;

  wbc::RunOptions options;
  std::unique_ptr<model::RobotModel> robot;
  std::unique_ptr<bus::Participant> participant;
  const std::string config_path = cli.value("config", app::configPath("tsc.yaml"));
  try {
    options.duration_s = cli.seconds("duration", 0.0);
    options.plan_wait_timeout_s = cli.seconds("plan-wait-timeout", options.plan_wait_timeout_s);
    options.faults = bus::loadLinkFaults(argc, argv);
    options.settings = wbc::loadTscSettings(config_path);
    options.gait =
        interface::loadGaitSettings(cli.value("gait", interface::defaultGaitConfigPath()));
    robot = std::make_unique<model::RobotModel>(
        model::loadRobotModel(cli.value("model", model::defaultModelPath())));
    participant = bus::makeParticipant({.vendor = bus::vendorFromArgs(argc, argv),
                                        .domain_id = bus::domainFromArgs(argc, argv),
                                        .name = "wbc"});
  } catch (const std::exception& e) {
    std::cerr << "stride-wbc: " << e.what() << "\n";
    return app::kExitBadInput;
  }
  options.quiet = cli.has("quiet");
  options.await_first_plan = cli.has("await-first-plan");
  options.stop = stop.flag();
  std::cerr << "stride-wbc: running on " << bus::toString(participant->vendor()) << ", domain "
            << participant->domainId() << ", config " << config_path << "\n";
  try {
    return wbc::runWbcService(options, *robot, *participant);
  } catch (const std::exception& e) {
    std::cerr << "stride-wbc: " << e.what() << "\n";
    return app::kExitFailure;
  }
}
