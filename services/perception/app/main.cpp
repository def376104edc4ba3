// stride-perception: the terrain perception service. Subscribes HeightScan, RobotState,
// LocomotionPlan and SimClock; publishes TerrainEstimate (one per scan) and ServiceHealth.
//
//   stride-perception [--dds fast|cyclone|inproc] [--domain N] [--config
//   deploy/config/perception.yaml]
//                     [--model URDF] [--duration SECONDS] [--scenario FILE] [--ground-truth]
//                     [--quiet]
//
// --ground-truth (A/B experiments only): planes and grid come from the analytic terrain of the
// scenario (--scenario, else $STRIDE_SCENARIO) instead of the elevation map; the estimate says
// ground_truth = true. Without it --scenario is accepted and unused (deploy/launch.sh passes it to
// every service).
// Bad input (settings, model, scenario, arguments) exits with status 2 and one line naming the
// file, key and value.
#include <atomic>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "ground_truth.hpp"
#include "run.hpp"
#include "stride/bus/bus.hpp"
#include "stride/model/model.hpp"
#include "stride/perception/settings.hpp"
#include "stride/plant/scenario.hpp"

namespace {

constexpr int kExitBadInput = 2;
std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

void usage() {
  std::cerr << "usage: stride-perception [--dds fast|cyclone|inproc] [--domain N] [--config FILE]\n"
               "                         [--model URDF] [--duration S] [--scenario FILE]\n"
               "                         [--ground-truth] [--quiet]\n";
}

// --key value or --key=value
bool option(int argc, char** argv, int& i, const char* key, std::string& value) {
  const std::string a = argv[i];
  const std::string k = std::string("--") + key;
  if (a == k) {
    if (i + 1 >= argc) throw std::invalid_argument(k + " needs a value");
    value = argv[++i];
    return true;
  }
  if (a.rfind(k + "=", 0) == 0) {
    value = a.substr(k.size() + 1);
    return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  namespace perception = stride::perception;
  std::string config_path = perception::defaultSettingsPath();
  std::string model_path = stride::model::defaultModelPath();
  std::string duration = "0", scenario_path, ignored;
  bool ground_truth = false, quiet = false;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (option(argc, argv, i, "config", config_path) ||
          option(argc, argv, i, "model", model_path) ||
          option(argc, argv, i, "duration", duration) ||
          option(argc, argv, i, "scenario", scenario_path) ||
          option(argc, argv, i, "dds", ignored) || option(argc, argv, i, "domain", ignored))
        continue;
      if (a == "--ground-truth") {
        ground_truth = true;
      } else if (a == "--quiet") {
        quiet = true;
      } else if (a == "--help" || a == "-h") {
        usage();
        return 0;
      } else {
        throw std::invalid_argument("unknown argument '" + a + "'");
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "stride-perception: " << e.what() << "\n";
    usage();
    return kExitBadInput;
  }
  double duration_s = 0.0;
  {
    char* end = nullptr;
    duration_s = std::strtod(duration.c_str(), &end);
    if (end == duration.c_str() || *end != '\0' || !(duration_s >= 0.0)) {
      std::cerr << "stride-perception: --duration '" << duration
                << "' is not a non-negative number\n";
      return kExitBadInput;
    }
  }
  if (scenario_path.empty()) {
    if (const char* env = std::getenv("STRIDE_SCENARIO"); env && *env) scenario_path = env;
  }

  perception::RunOptions options;
  std::unique_ptr<stride::model::RobotModel> model;
  std::unique_ptr<perception::PlantTerrainTruth> truth;
  std::unique_ptr<stride::bus::Participant> participant;
  try {
    options.settings = perception::loadPerceptionSettings(config_path);
    model = std::make_unique<stride::model::RobotModel>(stride::model::loadRobotModel(model_path));
    if (ground_truth) {
      if (scenario_path.empty())
        throw std::invalid_argument("--ground-truth needs --scenario FILE (or $STRIDE_SCENARIO)");
      truth = std::make_unique<perception::PlantTerrainTruth>(
          stride::plant::loadScenario(scenario_path).terrain);
    }
    participant =
        stride::bus::makeParticipant({.vendor = stride::bus::vendorFromArgs(argc, argv),
                                      .domain_id = stride::bus::domainFromArgs(argc, argv),
                                      .name = "perception"});
  } catch (const std::exception& e) {
    std::cerr << "stride-perception: " << e.what() << "\n";
    return kExitBadInput;
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  if (!quiet)
    std::cerr << "stride-perception: running on " << stride::bus::toString(participant->vendor())
              << ", domain " << participant->domainId() << ", config " << config_path
              << (truth ? ", GROUND-TRUTH terrain of " + scenario_path : std::string()) << "\n";
  options.ground_truth = truth.get();
  options.stop = &g_stop;
  options.duration_s = duration_s;
  options.quiet = quiet;
  return perception::runPerceptionService(options, *model, *participant);
}
