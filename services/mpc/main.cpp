// stride-mpc: the orientation-aware MPC planner as a bus service.
//
//   stride-mpc [--config deploy/config/mpc.yaml] [--rate HZ] [--duration S] [--dds
//   fast|cyclone|inproc]
//              [--domain N] [--model URDF]
// Publishes LocomotionPlan at the configured rate (default 50 Hz) from the newest RobotState.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>
#include <thread>

#include "stride/bus/bus.hpp"
#include "stride/model/model.hpp"
#include "stride/mpc/mpc_service.hpp"
#include "stride/mpc/settings.hpp"

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

// --name VALUE or --name=VALUE
const char* option(int argc, char** argv, std::string_view name) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view a(argv[i]);
    if (a == name && i + 1 < argc) return argv[i + 1];
    if (a.size() > name.size() && a.substr(0, name.size()) == name && a[name.size()] == '=') {
      return argv[i] + name.size() + 1;
    }
  }
  return nullptr;
}

double number(const char* text, std::string_view name) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !(v > 0.0)) {
    throw std::runtime_error("stride-mpc: " + std::string(name) + " '" + text +
                             "' is not a positive number");
  }
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const char* config = option(argc, argv, "--config");
    stride::mpc::MpcSettings settings =
        stride::mpc::loadMpcSettings(config ? config : STRIDE_MPC_CONFIG_DIR "/mpc.yaml");
    if (const char* rate = option(argc, argv, "--rate")) {
      settings.rate_hz = number(rate, "--rate");
      stride::mpc::validateMpcSettings(settings, "--rate");
    }
    double duration = 0.0;
    if (const char* d = option(argc, argv, "--duration")) duration = number(d, "--duration");
    const char* model_path = option(argc, argv, "--model");
    const auto robot =
        stride::model::loadRobotModel(model_path ? model_path : stride::model::defaultModelPath());
    auto participant =
        stride::bus::makeParticipant({.vendor = stride::bus::vendorFromArgs(argc, argv),
                                      .domain_id = stride::bus::domainFromArgs(argc, argv),
                                      .name = "mpc"});
    stride::mpc::MpcService service(*participant, settings, robot);

    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    std::fprintf(stderr, "stride-mpc: planning at %.1f Hz on %s, domain %d\n", settings.rate_hz,
                 std::string(stride::bus::toString(participant->vendor())).c_str(),
                 participant->domainId());
    const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(1.0 / settings.rate_hz));
    const auto start = std::chrono::steady_clock::now();
    auto next = start;
    while (!g_stop) {
      const auto now = std::chrono::steady_clock::now();
      if (duration > 0.0 && now - start >= std::chrono::duration<double>(duration)) break;
      (void)service.cycle(now);
      next += period;
      if (next < now) next = now;  // overran: do not try to catch up
      std::this_thread::sleep_until(next);
    }
    const auto& h = service.health();
    std::fprintf(stderr,
                 "stride-mpc: stopped (plans out %llu, fallbacks %llu, solver failures %llu)\n",
                 static_cast<unsigned long long>(h.messages_out),
                 static_cast<unsigned long long>(h.fallbacks),
                 static_cast<unsigned long long>(h.solver_failures));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stride-mpc: %s\n", e.what());
    return 1;
  }
}
