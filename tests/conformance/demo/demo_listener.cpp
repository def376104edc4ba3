// stride-demo-listener: the other end of the bus demo. Subscribes to RobotState, prints once a
// second the rate, the one-way latency (the writer's CLOCK_MONOTONIC stamp against ours: valid on
// one machine, also across network namespaces) and the deadline misses.
//
//   stride-demo-listener --dds fast|cyclone --domain N [--expect N] [--timeout S]
// With --expect N it exits 0 after N samples with increasing sequence numbers, or 1 when they
// have not arrived within --timeout seconds (default 10).
#include <chrono>
#include <cstdio>
#include <thread>

#include "demo_common.hpp"
#include "stride/bus/bus.hpp"

int main(int argc, char** argv) {
  using namespace std::chrono;
  namespace bus = stride::bus;
  stride::demo::installStopHandlers();
  try {
    const double expect = stride::demo::numberOption(argc, argv, "--expect", 1e18);
    const bool expecting = expect < 1e18;
    const double timeout_s = stride::demo::numberOption(argc, argv, "--timeout", 10.0);
    auto participant = bus::makeParticipant({.vendor = bus::vendorFromArgs(argc, argv),
                                             .domain_id = bus::domainFromArgs(argc, argv),
                                             .name = "demo-listener"});
    bus::Reader<stride::msg::RobotState> state_in(*participant, bus::topics::kRobotState);
    std::printf("demo-listener: %s, domain %d, listening\n",
                std::string(bus::toString(participant->vendor())).c_str(), participant->domainId());
    std::fflush(stdout);

    const auto start = steady_clock::now();
    auto report_at = start + seconds(1);
    std::uint64_t last_seq = 0, in_order = 0, window = 0;
    double latency_sum_us = 0.0;
    stride::msg::RobotState state{};
    while (!stride::demo::g_stop.load()) {
      if (state_in.waitFor(state, milliseconds(50))) {
        const double latency_us =
            static_cast<double>(bus::detail::monotonicNowNs() - state.header.wall_time_ns) / 1e3;
        latency_sum_us += latency_us;
        ++window;
        if (state.header.seq > last_seq) ++in_order;
        last_seq = state.header.seq;
      }
      if (steady_clock::now() >= report_at) {
        const auto s = state_in.status();
        std::printf(
            "demo-listener: %llu Hz, mean latency %.0f us, seq %llu, tick %llu, "
            "deadline missed %llu\n",
            static_cast<unsigned long long>(window),
            window ? latency_sum_us / static_cast<double>(window) : 0.0,
            static_cast<unsigned long long>(last_seq), static_cast<unsigned long long>(state.tick),
            static_cast<unsigned long long>(s.deadline_missed));
        std::fflush(stdout);
        window = 0;
        latency_sum_us = 0.0;
        report_at += seconds(1);
      }
      if (expecting && static_cast<double>(in_order) >= expect) {
        std::printf("demo-listener: received %llu samples in order: done\n",
                    static_cast<unsigned long long>(in_order));
        return 0;
      }
      if (expecting && steady_clock::now() - start > duration<double>(timeout_s)) {
        std::fprintf(stderr, "demo-listener: only %llu of %.0f samples within %.1f s\n",
                     static_cast<unsigned long long>(in_order), expect, timeout_s);
        return 1;
      }
    }
    return 0;
  } catch (const bus::BusError& e) {
    std::fprintf(stderr, "demo-listener: %s\n", e.what());
    return 2;
  }
}
