// stride-plant: the plant service. Reads a scenario file, simulates the MIT Humanoid in ODE and
// speaks only through the bus.
//
//   stride-plant --scenario deploy/scenarios/stand_flat.yaml [--dds fast|cyclone|inproc]
//                [--domain N] [--mode lockstep|realtime] [--ack-from mpc,...] [--log-dir DIR]
//                [--duration S] [--model URDF] [--quiet] [--joint-pd KP,KD]
// Without --scenario: $STRIDE_SCENARIO, else deploy/scenarios/default.yaml.
// --ack-from replaces the scenario's lockstep.ack_from (deploy/launch.sh passes the planners it
// starts). Logs (CSV + JSON summary): --log-dir, else $STRIDE_LOG_DIR (deploy/launch.sh sets it),
// else the scenario's log.folder.
// --joint-pd runs without the bus under the plant's own joint PD on the nominal posture (a
// stand-in controller to check a scenario, its contacts and its log).
// Exit codes (stride/app/exit_codes.hpp): 0 the run reached its end (fallen or not: read the
// summary), 2 bad input, 3 lockstep timeout (the message names the silent service).
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <sstream>
#include <string>

#include "service.hpp"
#include "stride/app/cli.hpp"
#include "stride/app/exit_codes.hpp"
#include "stride/bus/bus.hpp"
#include "stride/model/robot_model.hpp"
#include "stride/plant/scenario.hpp"

int main(int argc, char** argv) {
  using namespace stride;
  app::CommandLine cli(
      "stride-plant",
      "[--scenario FILE] [--dds fast|cyclone|inproc] [--domain N]\n"
      "                    [--mode lockstep|realtime] [--ack-from NAME,...]\n"
      "                    [--log-dir DIR] [--duration S] [--model URDF] [--quiet]\n"
      "                    [--joint-pd KP,KD]\n"
      "logs go to --log-dir, else $STRIDE_LOG_DIR, else the scenario's log.folder");
  cli.option("scenario").option("dds").option("domain").option("mode").option("ack-from");
  cli.option("log-dir").option("duration").option("model").option("joint-pd").flag("quiet");
  if (!cli.parse(argc, argv)) return cli.exitCode();
  const app::StopFlag stop;

  plant::ServiceOptions options;
  try {
    std::string scenario_path = cli.value("scenario", "");
    // no --scenario: $STRIDE_SCENARIO (deploy/launch.sh sets it), else the shipped default
    if (scenario_path.empty()) {
      const char* env = std::getenv("STRIDE_SCENARIO");
      scenario_path = env && *env ? env : STRIDE_PLANT_SCENARIO_DIR "/default.yaml";
    }
    options.scenario = plant::loadScenario(scenario_path);
    if (const auto mode = cli.value("mode")) {
      if (*mode == "lockstep")
        options.scenario.mode = plant::RunMode::kLockstep;
      else if (*mode == "realtime")
        options.scenario.mode = plant::RunMode::kRealtime;
      else
        throw plant::ScenarioError("stride-plant: --mode = '" + *mode +
                                   "': expected lockstep or realtime");
    }
    if (const auto ack = cli.value("ack-from")) {
      options.scenario.lockstep.ack_from.clear();
      std::stringstream in(*ack);
      for (std::string name; std::getline(in, name, ',');)
        if (!name.empty()) options.scenario.lockstep.ack_from.push_back(name);
    }
    std::string log_dir = cli.value("log-dir", "");
    if (log_dir.empty()) {
      const char* env = std::getenv("STRIDE_LOG_DIR");
      if (env && *env) log_dir = env;
    }
    if (!log_dir.empty()) options.scenario.log.folder = log_dir;
    if (cli.has("duration")) options.scenario.duration = cli.seconds("duration", 0.0, true);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stride-plant: %s\n", e.what());
    return app::kExitBadInput;
  }
  options.quiet = cli.has("quiet");
  options.stop = stop.flag();

  try {
    const model::RobotModel robot =
        model::loadRobotModel(cli.value("model", model::defaultModelPath()));
    if (const auto joint_pd = cli.value("joint-pd")) {
      double kp = 0.0, kd = 0.0;
      char comma = 0;
      std::istringstream in(*joint_pd);
      if (!(in >> kp >> comma >> kd) || comma != ',' || !(kp >= 0.0) || !(kd > 0.0))
        throw std::invalid_argument("--joint-pd = '" + *joint_pd + "': expected KP,KD with KD > 0");
      return plant::runStandaloneJointPd(options, robot, kp, kd);
    }
    auto participant = bus::makeParticipant({.vendor = bus::vendorFromArgs(argc, argv),
                                             .domain_id = bus::domainFromArgs(argc, argv),
                                             .name = "plant"});
    return plant::runPlantService(options, robot, *participant);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stride-plant: %s\n", e.what());
    return app::kExitBadInput;
  }
}
