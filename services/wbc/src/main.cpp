// stride-wbc: the whole-body controller service. Subscribes RobotState, LocomotionPlan and
// SimClock, publishes one JointCommand per RobotState and a ServiceHealth heartbeat (1 Hz and on
// mode change).
//
//   stride-wbc [--dds fast|cyclone|inproc] [--domain N] [--config deploy/config/tsc.yaml]
//              [--model URDF] [--duration SECONDS]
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

#include "stride/bus/bus.hpp"
#include "stride/model/model.hpp"
#include "stride/wbc/service.hpp"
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

std::int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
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

  namespace topics = stride::bus::topics;
  stride::wbc::WbcService service(*model, settings);
  stride::bus::Reader<stride::msg::RobotState> state_in(*participant, topics::kRobotState);
  stride::bus::Reader<stride::msg::LocomotionPlan> plan_in(*participant, topics::kLocomotionPlan);
  stride::bus::Reader<stride::msg::SimClock> clock_in(*participant, topics::kSimClock);
  stride::bus::Writer<stride::msg::JointCommand> command_out(*participant, topics::kJointCommand);
  stride::bus::Writer<stride::msg::ServiceHealth> health_out(*participant, topics::kServiceHealth);
  std::cerr << "stride-wbc: running on " << stride::bus::toString(participant->vendor())
            << ", domain " << participant->domainId() << ", config " << config_path << "\n";

  const std::int64_t start_ns = nowNs();
  std::int64_t last_health_ns = 0, last_stale_ns = 0;
  stride::wbc::ServiceMode last_mode = service.mode();
  stride::msg::RobotState state;
  stride::msg::LocomotionPlan plan;
  stride::msg::SimClock clock;
  stride::msg::JointCommand damping;
  constexpr std::int64_t kHealthPeriodNs = 1'000'000'000;
  constexpr std::int64_t kStalePeriodNs = 10'000'000;  // damping commands at 100 Hz while stale

  while (!g_stop) {
    if (clock_in.takeLatest(clock)) service.setLockstep(clock.lockstep);
    if (plan_in.takeLatest(plan)) service.onPlan(plan);
    if (state_in.waitFor(state, std::chrono::milliseconds(2))) {
      if (plan_in.takeLatest(plan)) service.onPlan(plan);  // a plan published for this tick
      command_out.write(service.onRobotState(state, nowNs()));
    }
    const std::int64_t now = nowNs();
    if (now - last_stale_ns >= kStalePeriodNs) {
      last_stale_ns = now;
      if (service.checkStale(now, damping)) command_out.write(damping);
    }
    if (now - last_health_ns >= kHealthPeriodNs || service.mode() != last_mode) {
      last_health_ns = now;
      last_mode = service.mode();
      const auto s = state_in.status(), p = plan_in.status();
      service.setBusCounters(s.rejected_invalid + p.rejected_invalid,
                             s.deadline_missed + p.deadline_missed);
      health_out.write(service.health());
    }
    if (duration_s > 0.0 && (now - start_ns) * 1e-9 >= duration_s) break;
  }
  const auto h = service.health();
  std::cerr << "stride-wbc: stopped: " << h.messages_in << " in, " << h.messages_out << " out, "
            << h.fallbacks << " fallback cycles, " << h.solver_failures << " QP failures, "
            << h.rejected_invalid << " rejected, mode " << stride::wbc::toString(service.mode())
            << "\n";
  return 0;
}
