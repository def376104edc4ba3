#include "stride/planners/app.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <set>
#include <stdexcept>
#include <string_view>
#include <thread>

#include "stride/bus/bus.hpp"
#include "stride/planners/config.hpp"
#include "stride/planners/node.hpp"

namespace stride::planners {

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// --name VALUE or --name=VALUE; every argument must be one of the known options
struct Args {
  std::map<std::string, std::string> values;
  Args(int argc, char** argv) {
    static const std::set<std::string> known = {"--config", "--rate",  "--duration", "--dds",
                                                "--domain", "--model", "--scenario"};
    for (int i = 1; i < argc; ++i) {
      std::string a(argv[i]);
      std::string value;
      if (const auto eq = a.find('='); eq != std::string::npos) {
        value = a.substr(eq + 1);
        a = a.substr(0, eq);
      } else if (known.count(a) && i + 1 < argc) {
        value = argv[++i];
      } else {
        throw UsageError("argument '" + a +
                         "': " + (known.count(a) ? "needs a value" : "unknown option"));
      }
      if (!known.count(a)) throw UsageError("argument '" + a + "': unknown option");
      values[a] = value;
    }
  }
  [[nodiscard]] const std::string* get(const std::string& name) const {
    const auto it = values.find(name);
    return it == values.end() ? nullptr : &it->second;
  }
};

double positiveNumber(const std::string& text, const std::string& name) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !(v > 0.0) || !std::isfinite(v)) {
    throw UsageError("argument " + name + " = '" + text + "': expected a positive number");
  }
  return v;
}

}  // namespace

int runLipPlannerApp(int argc, char** argv, const PlannerAppSpec& spec) {
  const std::string tag = "stride-" + spec.name;
  std::unique_ptr<model::RobotModel> robot;
  std::unique_ptr<LipPlanner> planner;
  std::unique_ptr<bus::Participant> participant;
  double rate_hz = 50.0, duration = 0.0;
  std::string config;
  try {
    const Args args(argc, argv);
    config = args.get("--config") ? *args.get("--config") : spec.default_config;
    const std::string model_path =
        args.get("--model") ? *args.get("--model") : model::defaultModelPath();
    robot = std::make_unique<model::RobotModel>(model::loadRobotModel(model_path));
    planner = spec.make(config, *robot, rate_hz);
    if (const std::string* r = args.get("--rate")) rate_hz = positiveNumber(*r, "--rate");
    if (rate_hz > 1000.0)
      throw UsageError("argument --rate = '" + *args.get("--rate") + "': expected at most 1000 Hz");
    if (const std::string* d = args.get("--duration")) duration = positiveNumber(*d, "--duration");
    participant = bus::makeParticipant({.vendor = bus::vendorFromArgs(argc, argv),
                                        .domain_id = bus::domainFromArgs(argc, argv),
                                        .name = spec.name});
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", tag.c_str(), e.what());
    return 2;
  }

  try {
    LipPlannerNode node(*robot, *planner);
    bus::Reader<msg::RobotState> state_in(*participant, bus::topics::kRobotState);
    bus::Reader<msg::VelocityCommand> command_in(*participant, bus::topics::kVelocityCommand);
    bus::Writer<msg::LocomotionPlan> plan_out(*participant, bus::topics::kLocomotionPlan);
    bus::Writer<msg::ServiceHealth> health_out(*participant, bus::topics::kServiceHealth);
    auto state = std::make_unique<msg::RobotState>();
    auto plan = std::make_unique<msg::LocomotionPlan>();
    msg::VelocityCommand command;
    msg::ServiceHealth health;
    health.service.assign(spec.name);
    health.header.source_id.assign(spec.name);

    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    std::fprintf(stderr, "%s: planning at %.1f Hz on %s, domain %d, config %s\n", tag.c_str(),
                 rate_hz, std::string(bus::toString(participant->vendor())).c_str(),
                 participant->domainId(), config.c_str());
    const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(1.0 / rate_hz));
    const auto start = std::chrono::steady_clock::now();
    auto next = start, last_health = start - std::chrono::seconds(2);
    msg::HealthMode mode = msg::HealthMode::HEALTH_DEGRADED;
    std::string reason = "waiting for RobotState";
    bool mode_changed = true;
    while (!g_stop) {
      const auto now = std::chrono::steady_clock::now();
      if (duration > 0.0 && now - start >= std::chrono::duration<double>(duration)) break;
      while (command_in.takeLatest(command)) node.onVelocityCommand(command);
      if (state_in.takeLatest(*state)) {
        const auto t0 = std::chrono::steady_clock::now();
        const std::uint64_t failed_before = node.counters().failed_plans;
        if (node.onRobotState(*state, *plan) && plan_out.write(*plan)) ++health.messages_out;
        health.loop_time_us =
            std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0)
                .count();
        const bool failed = node.counters().failed_plans != failed_before;
        const msg::HealthMode m =
            failed ? msg::HealthMode::HEALTH_DEGRADED : msg::HealthMode::HEALTH_OK;
        const std::string why = failed ? "plan failed: previous plan kept" : "";
        mode_changed = mode_changed || m != mode;
        mode = m;
        reason = why;
      }
      if (mode_changed || now - last_health >= std::chrono::seconds(1)) {
        if (mode_changed && mode != msg::HealthMode::HEALTH_OK) {
          std::fprintf(stderr, "%s: degraded: %s\n", tag.c_str(), reason.c_str());
        }
        const NodeCounters& c = node.counters();
        health.mode = mode;
        health.reason.assign(reason);
        health.messages_in = c.states_in + c.commands_in;
        health.rejected_invalid = c.rejected_invalid + state_in.status().rejected_invalid +
                                  command_in.status().rejected_invalid;
        health.fallbacks = c.failed_plans;
        health.solver_failures = c.failed_plans;
        health.header.sim_time_ns = state->header.sim_time_ns;
        (void)health_out.write(health);
        last_health = now;
        mode_changed = false;
      }
      next += period;
      if (next < now) next = now;  // overran: do not try to catch up
      std::this_thread::sleep_until(next);
    }
    const NodeCounters& c = node.counters();
    std::fprintf(stderr, "%s: stopped (states in %llu, plans out %llu, failed plans %llu)\n",
                 tag.c_str(), static_cast<unsigned long long>(c.states_in),
                 static_cast<unsigned long long>(c.plans_out),
                 static_cast<unsigned long long>(c.failed_plans));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", tag.c_str(), e.what());
    return 1;
  }
}

}  // namespace stride::planners
