// stride-wbc: the whole-body controller service. Subscribes RobotState, LocomotionPlan and
// SimClock, publishes one JointCommand per RobotState and a ServiceHealth heartbeat (1 Hz and on
// mode change).
//
//   stride-wbc [--dds fast|cyclone|inproc] [--domain N] [--config deploy/config/tsc.yaml]
//              [--model URDF] [--duration SECONDS] [--scenario FILE (accepted, unused)]
//
// Bad configuration (settings file, model file, DDS vendor) exits with status 2 and one line naming
// the file, key and value.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <thread>

#include "run.hpp"
#include "stride/bus/bus.hpp"
#include "stride/model/model.hpp"
#include "stride/wbc/settings.hpp"

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

std::string argValue(int argc, char** argv, const char* name, std::string fallback) {
  const std::size_t n = std::strlen(name);
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], name) == 0 && i + 1 < argc) return argv[i + 1];
    if (std::strncmp(argv[i], name, n) == 0 && argv[i][n] == '=') return argv[i] + n + 1;
  }
  return fallback;
}

std::string defaultConfigPath() {
  if (const char* dir = std::getenv("STRIDE_CONFIG_DIR"); dir && *dir)
    return std::string(dir) + "/tsc.yaml";
  return std::string(STRIDE_SOURCE_DIR) + "/deploy/config/tsc.yaml";
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  const std::string config_path = argValue(argc, argv, "--config", defaultConfigPath());
  const std::string model_path = argValue(argc, argv, "--model", stride::model::defaultModelPath());
  double duration_s = 0.0;
  {
    const std::string d = argValue(argc, argv, "--duration", "0");
    char* end = nullptr;
    duration_s = std::strtod(d.c_str(), &end);
    if (end == d.c_str() || *end != '\0' || !(duration_s >= 0.0)) {
      std::cerr << "stride-wbc: --duration '" << d << "' is not a non-negative number\n";
      return 2;
    }
  }

  stride::wbc::TscSettings settings;
  std::unique_ptr<stride::model::RobotModel> model;
  std::unique_ptr<stride::bus::Participant> participant;
  try {
    settings = stride::wbc::loadTscSettings(config_path);
    model = std::make_unique<stride::model::RobotModel>(stride::model::loadRobotModel(model_path));
    participant =
        stride::bus::makeParticipant({.vendor = stride::bus::vendorFromArgs(argc, argv),
                                      .domain_id = stride::bus::domainFromArgs(argc, argv),
                                      .name = "wbc"});
  } catch (const std::exception& e) {
    std::cerr << "stride-wbc: " << e.what() << "\n";
    return 2;
  }

  std::cerr << "stride-wbc: running on " << stride::bus::toString(participant->vendor())
            << ", domain " << participant->domainId() << ", config " << config_path << "\n";
  stride::wbc::RunOptions options;
  options.settings = settings;
  options.stop = &g_stop;
  options.duration_s = duration_s;
  return stride::wbc::runWbcService(options, *model, *participant);
}
