// stride-wbc: the whole-body controller service. Subscribes RobotState, LocomotionPlan,
// VelocityCommand and SimClock; publishes a GaitState and a JointCommand per RobotState and a
// ServiceHealth heartbeat (1 Hz and on mode change).
//
//   stride-wbc [--dds fast|cyclone|inproc] [--domain N] [--config deploy/config/tsc.yaml]
//              [--gait deploy/config/gait.yaml] [--model URDF] [--duration SECONDS]
//              [--scenario FILE (accepted, unused)] [--quiet]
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
  app::CommandLine cli("stride-wbc",
                       "[--dds fast|cyclone|inproc] [--domain N] [--config FILE] [--gait FILE]\n"
                       "                  [--model URDF] [--duration S] [--quiet]");
  cli.option("dds").option("domain").option("config").option("gait").option("model");
  cli.option("duration").option("scenario").flag("quiet");
  if (!cli.parse(argc, argv)) return cli.exitCode();
  const app::StopFlag stop;

  wbc::RunOptions options;
  std::unique_ptr<model::RobotModel> robot;
  std::unique_ptr<bus::Participant> participant;
  const std::string config_path = cli.value("config", app::configPath("tsc.yaml"));
  try {
    options.duration_s = cli.seconds("duration", 0.0);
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
