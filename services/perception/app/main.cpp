// stride-perception: the terrain perception service. Subscribes HeightScan, RobotState,
// LocomotionPlan and SimClock; publishes TerrainEstimate (one per scan) and ServiceHealth.
//
//   stride-perception [--dds fast|cyclone|inproc] [--domain N] [--config FILE]
//                     [--model URDF] [--duration SECONDS] [--scenario FILE] [--ground-truth]
//                     [--quiet]
//
// --ground-truth (A/B experiments only): planes and grid come from the analytic terrain of the
// scenario (--scenario, else $STRIDE_SCENARIO) instead of the elevation map; the estimate says
// ground_truth = true. Without it --scenario is accepted and unused (deploy/launch.sh passes it to
// every service).
// Exit codes (stride/app/exit_codes.hpp): 0 stopped or --duration reached, 1 internal error, 2 bad
// input (settings, model, scenario, arguments), with one line naming the file, key and value.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>

#include "run.hpp"
#include "stride/app/cli.hpp"
#include "stride/app/exit_codes.hpp"
#include "stride/bus/bus.hpp"
#include "stride/model/model.hpp"
#include "stride/perception/ground_truth.hpp"
#include "stride/perception/settings.hpp"
#include "stride/plant/scenario.hpp"

int main(int argc, char** argv) {
  using namespace stride;
  app::CommandLine cli("stride-perception",
                       "[--dds fast|cyclone|inproc] [--domain N] [--config FILE]\n"
                       "                         [--model URDF] [--duration S] [--scenario FILE]\n"
                       "                         [--ground-truth] [--quiet]");
  cli.option("dds").option("domain").option("config").option("model").option("duration");
  cli.option("scenario").flag("ground-truth").flag("quiet");
  if (!cli.parse(argc, argv)) return cli.exitCode();
  const app::StopFlag stop;

  const std::string config_path = cli.value("config", perception::defaultSettingsPath());
  std::string scenario_path = cli.value("scenario", "");
  if (scenario_path.empty()) {
    if (const char* env = std::getenv("STRIDE_SCENARIO"); env && *env) scenario_path = env;
  }
  const bool quiet = cli.has("quiet");

  perception::RunOptions options;
  std::unique_ptr<model::RobotModel> robot;
  std::unique_ptr<perception::PlantTerrainTruth> truth;
  std::unique_ptr<bus::Participant> participant;
  try {
    options.duration_s = cli.seconds("duration", 0.0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());  // names the program already
    return app::kExitBadInput;
  }
  try {
    options.settings = perception::loadPerceptionSettings(config_path);
    robot = std::make_unique<model::RobotModel>(
        model::loadRobotModel(cli.value("model", model::defaultModelPath())));
    if (cli.has("ground-truth")) {
      if (scenario_path.empty())
        throw std::invalid_argument("--ground-truth needs --scenario FILE (or $STRIDE_SCENARIO)");
      truth = std::make_unique<perception::PlantTerrainTruth>(
          plant::loadScenario(scenario_path).terrain);
    }
    participant = bus::makeParticipant({.vendor = bus::vendorFromArgs(argc, argv),
                                        .domain_id = bus::domainFromArgs(argc, argv),
                                        .name = "perception"});
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stride-perception: %s\n", e.what());
    return app::kExitBadInput;
  }
  if (!quiet)
    std::fprintf(stderr, "stride-perception: running on %s, domain %d, config %s%s\n",
                 std::string(bus::toString(participant->vendor())).c_str(), participant->domainId(),
                 config_path.c_str(),
                 truth ? (", GROUND-TRUTH terrain of " + scenario_path).c_str() : "");
  options.ground_truth = truth.get();
  options.stop = stop.flag();
  options.quiet = quiet;
  try {
    return perception::runPerceptionService(options, *robot, *participant);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stride-perception: %s\n", e.what());
    return app::kExitFailure;
  }
}
