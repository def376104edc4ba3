// stride-plant: the plant service. Reads a scenario file, simulates the MIT Humanoid in ODE and
// speaks only through the bus.
//
//   stride-plant --scenario deploy/scenarios/stand_flat.yaml [--dds fast|cyclone|inproc]
//                [--domain N] [--mode lockstep|realtime] [--log-dir DIR] [--duration S]
//                [--model URDF] [--quiet] [--joint-pd KP,KD]
// Without --scenario: $STRIDE_SCENARIO, else deploy/scenarios/default.yaml.
// Logs (CSV + JSON summary): --log-dir, else $STRIDE_LOG_DIR (deploy/launch.sh sets it), else the
// scenario's log.folder.
// --joint-pd runs without the bus under the plant's own joint PD on the nominal posture (a
// stand-in controller to check a scenario, its contacts and its log).
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <sstream>
#include <string>

#include "service.hpp"
#include "stride/bus/bus.hpp"
#include "stride/model/robot_model.hpp"
#include "stride/plant/scenario.hpp"

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }

void usage() {
  std::fprintf(stderr,
               "usage: stride-plant [--scenario FILE] [--dds fast|cyclone|inproc] [--domain N]\n"
               "                    [--mode lockstep|realtime] [--log-dir DIR] [--duration S]\n"
               "                    [--model URDF] [--quiet] [--joint-pd KP,KD]\n"
               "logs go to --log-dir, else $STRIDE_LOG_DIR, else the scenario's log.folder\n");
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
  using namespace stride;
  std::string scenario_path, mode, log_dir, duration, model_path, joint_pd, ignored;
  bool quiet = false;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (option(argc, argv, i, "scenario", scenario_path) || option(argc, argv, i, "mode", mode) ||
          option(argc, argv, i, "log-dir", log_dir) ||
          option(argc, argv, i, "duration", duration) ||
          option(argc, argv, i, "model", model_path) ||
          option(argc, argv, i, "joint-pd", joint_pd) || option(argc, argv, i, "dds", ignored) ||
          option(argc, argv, i, "domain", ignored))
        continue;
      if (a == "--quiet") {
        quiet = true;
        continue;
      }
      if (a == "--help" || a == "-h") {
        usage();
        return 0;
      }
      throw std::invalid_argument("unknown argument '" + a + "'");
    }
    // no --scenario: $STRIDE_SCENARIO (deploy/launch.sh sets it), else the shipped default
    if (scenario_path.empty()) {
      const char* env = std::getenv("STRIDE_SCENARIO");
      scenario_path = env && *env ? env : STRIDE_PLANT_SCENARIO_DIR "/default.yaml";
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stride-plant: %s\n", e.what());
    usage();
    return plant::kExitBadInput;
  }

  plant::ServiceOptions options;
  try {
    options.scenario = plant::loadScenario(scenario_path);
    if (!mode.empty()) {
      if (mode == "lockstep")
        options.scenario.mode = plant::RunMode::kLockstep;
      else if (mode == "realtime")
        options.scenario.mode = plant::RunMode::kRealtime;
      else
        throw plant::ScenarioError("--mode = '" + mode + "': expected lockstep or realtime");
    }
    // logs: --log-dir, else $STRIDE_LOG_DIR (deploy/launch.sh sets it), else the scenario's folder
    if (log_dir.empty()) {
      const char* env = std::getenv("STRIDE_LOG_DIR");
      if (env && *env) log_dir = env;
    }
    if (!log_dir.empty()) options.scenario.log.folder = log_dir;
    if (!duration.empty()) {
      std::size_t used = 0;
      const double d = std::stod(duration, &used);
      if (used != duration.size() || !(d > 0.0))
        throw plant::ScenarioError("--duration = '" + duration + "': expected seconds > 0");
      options.scenario.duration = d;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stride-plant: %s\n", e.what());
    return plant::kExitBadInput;
  }
  options.quiet = quiet;
  options.stop = &g_stop;
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);

  try {
    const model::RobotModel robot =
        model::loadRobotModel(model_path.empty() ? model::defaultModelPath() : model_path);
    if (!joint_pd.empty()) {
      double kp = 0.0, kd = 0.0;
      char comma = 0;
      std::istringstream in(joint_pd);
      if (!(in >> kp >> comma >> kd) || comma != ',' || !(kp >= 0.0) || !(kd > 0.0))
        throw std::invalid_argument("--joint-pd = '" + joint_pd + "': expected KP,KD with KD > 0");
      return plant::runStandaloneJointPd(options, robot, kp, kd);
    }
    auto participant = bus::makeParticipant({.vendor = bus::vendorFromArgs(argc, argv),
                                             .domain_id = bus::domainFromArgs(argc, argv),
                                             .name = "plant"});
    return plant::runPlantService(options, robot, *participant);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stride-plant: %s\n", e.what());
    return plant::kExitBadInput;
  }
}
