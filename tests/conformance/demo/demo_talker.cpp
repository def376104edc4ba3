// stride-demo-talker: a stand-in plant for the bus demo. Publishes RobotState at --rate Hz
// (default 200) with joints swinging on sines, and a ServiceHealth heartbeat at 1 Hz, until
// SIGINT/SIGTERM or --count samples.
//
//   stride-demo-talker --dds fast|cyclone --domain N [--rate HZ] [--count N] [--scenario FILE]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "demo_common.hpp"
#include "stride/bus/bus.hpp"

int main(int argc, char** argv) {
  using namespace std::chrono;
  namespace bus = stride::bus;
  stride::demo::installStopHandlers();
  try {
    const double rate_hz = stride::demo::numberOption(argc, argv, "--rate", 200.0);
    const double count = stride::demo::numberOption(argc, argv, "--count", 1e18);
    auto participant = bus::makeParticipant({.vendor = bus::vendorFromArgs(argc, argv),
                                             .domain_id = bus::domainFromArgs(argc, argv),
                                             .name = "demo-talker"});
    bus::Writer<stride::msg::RobotState> state_out(*participant, bus::topics::kRobotState);
    bus::Writer<stride::msg::ServiceHealth> health_out(*participant, bus::topics::kServiceHealth);
    std::printf("demo-talker: %s, domain %d, RobotState at %.0f Hz on %.*s\n",
                std::string(bus::toString(participant->vendor())).c_str(), participant->domainId(),
                rate_hz, static_cast<int>(bus::topics::kRobotState.spec.name.size()),
                bus::topics::kRobotState.spec.name.data());
    std::fflush(stdout);

    const auto period = duration_cast<steady_clock::duration>(duration<double>(1.0 / rate_hz));
    auto next = steady_clock::now();
    auto next_health = next;
    stride::msg::RobotState state{};
    state.header.source_id.assign("demo-talker");
    state.base_orientation = {1.0, 0.0, 0.0, 0.0};
    state.base_position = {0.0, 0.0, 0.62};
    for (std::uint64_t tick = 1; !stride::demo::g_stop.load() && tick <= count; ++tick) {
      const double t = static_cast<double>(tick) / rate_hz;
      state.tick = tick;
      state.header.sim_time_ns = static_cast<std::int64_t>(t * 1e9);
      for (std::size_t j = 0; j < state.joint_position.size(); ++j) {
        const double w = 2.0 * M_PI * (0.5 + 0.1 * static_cast<double>(j));
        state.joint_position[j] = 0.3 * std::sin(w * t);
        state.joint_velocity[j] = 0.3 * w * std::cos(w * t);
      }
      state.foot_contact = {std::sin(M_PI * t) >= 0.0, std::sin(M_PI * t) <= 0.0};
      (void)state_out.write(state);
      if (steady_clock::now() >= next_health) {
        stride::msg::ServiceHealth health{};
        health.header.source_id.assign("demo-talker");
        health.header.sim_time_ns = state.header.sim_time_ns;
        health.service.assign("demo-talker");
        health.mode = stride::msg::HealthMode::HEALTH_OK;
        health.messages_out = state_out.status().samples;
        (void)health_out.write(health);
        next_health += seconds(1);
      }
      next += period;
      std::this_thread::sleep_until(next);
    }
    std::printf("demo-talker: stopped after %llu samples\n",
                static_cast<unsigned long long>(state_out.status().samples));
    return 0;
  } catch (const bus::BusError& e) {
    std::fprintf(stderr, "demo-talker: %s\n", e.what());
    return 2;
  }
}
