// stride-shm-stream: one side of the no-loss check of docs/conformance.md ("Shared memory"). The
// publisher writes --count RobotState and --count JointCommand samples at --rate on the table's
// reliable 1 kHz topics, after both writers have matched; the subscriber (a separate process)
// counts what arrives on each topic: samples, sequence gaps (a header.seq that skips), repeats
// and reorderings. It passes when every sample arrived exactly once and in order.
//
//   stride-shm-stream --role pub|sub --dds fast|cyclone --domain D [--count N] [--rate HZ]
//                     [--timeout-s S]
//
// The last line of each side is "OK ..." or "FAIL ..."; exit status 0 or 1 (2: usage, BusError).
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "stride/bus/bus.hpp"

namespace {

namespace bus = stride::bus;
namespace msg = stride::msg;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

// What the subscriber saw of one topic (updated on the middleware thread only).
struct StreamCount {
  std::atomic<std::uint64_t> samples{0}, gaps{0}, missing{0}, repeats{0}, last_seq{0},
      first_gap_after{0};
  void see(std::uint64_t seq) {
    const std::uint64_t last = last_seq.load();
    if (seq == last + 1) {
    } else if (seq > last + 1) {
      if (gaps++ == 0) first_gap_after = last;
      missing += seq - last - 1;
    } else {
      ++repeats;  // a repeat or an older sample
      ++samples;
      return;
    }
    last_seq = seq;
    ++samples;
  }
};

int runSub(bus::Participant& p, std::uint64_t count, double timeout_s) {
  bus::Reader<msg::RobotState> state_in(p, bus::topics::kRobotState);
  bus::Reader<msg::JointCommand> command_in(p, bus::topics::kJointCommand);
  StreamCount state, command;
  state_in.onData([&](const msg::RobotState& m) { state.see(m.header.seq); });
  command_in.onData([&](const msg::JointCommand& m) { command.see(m.header.seq); });
  std::printf("sub: ready\n");
  std::fflush(stdout);
  const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (Clock::now() < end && (state.last_seq < count || command.last_seq < count)) {
    std::this_thread::sleep_for(5ms);
  }
  std::this_thread::sleep_for(100ms);  // anything late or repeated after the last one
  const bool ok = state.samples == count && command.samples == count && state.gaps == 0 &&
                  command.gaps == 0 && state.repeats == 0 && command.repeats == 0;
  auto line = [](const char* name, const StreamCount& c) {
    return std::string(name) + " " + std::to_string(c.samples.load()) + " samples, " +
           std::to_string(c.gaps.load()) + " gaps (" + std::to_string(c.missing.load()) +
           " missing" +
           (c.gaps > 0 ? ", the first after seq " + std::to_string(c.first_gap_after.load()) : "") +
           "), " + std::to_string(c.repeats.load()) + " repeated/old, last seq " +
           std::to_string(c.last_seq.load());
  };
  std::printf("%s sub: expected %llu each; %s; %s\n", ok ? "OK" : "FAIL",
              static_cast<unsigned long long>(count), line("robot_state", state).c_str(),
              line("joint_command", command).c_str());
  return ok ? 0 : 1;
}

int runPub(bus::Participant& p, std::uint64_t count, double rate_hz, double timeout_s) {
  bus::Writer<msg::RobotState> state_out(p, bus::topics::kRobotState);
  bus::Writer<msg::JointCommand> command_out(p, bus::topics::kJointCommand);
  const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
  while ((state_out.status().matched < 1 || command_out.status().matched < 1) &&
         Clock::now() < end) {
    std::this_thread::sleep_for(5ms);
  }
  if (state_out.status().matched < 1 || command_out.status().matched < 1) {
    std::printf("FAIL pub: the subscriber was not discovered within %.0f s\n", timeout_s);
    return 1;
  }
  // matched on both sides of the discovery exchange: let the reader side finish its half (a
  // Fast DDS writer reports the match when it has seen the reader, and the reader's own match,
  // or Cyclone's iceoryx subscription, can follow a few milliseconds later)
  std::this_thread::sleep_for(500ms);
  msg::RobotState state{};
  state.base_orientation[0] = 1.0;
  msg::JointCommand command{};
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));
  auto next = Clock::now();
  std::uint64_t failures = 0;
  for (std::uint64_t i = 1; i <= count; ++i) {
    state.tick = i;
    if (!state_out.write(state)) ++failures;
    if (!command_out.write(command)) ++failures;
    next += period;
    std::this_thread::sleep_until(next);
  }
  // stay until the subscriber is gone, so that reliable repairs can still be sent
  while (state_out.status().matched > 0 && Clock::now() < end) std::this_thread::sleep_for(10ms);
  std::printf("%s pub: wrote %llu + %llu samples at %.0f Hz, %llu write failures\n",
              failures == 0 ? "OK" : "FAIL", static_cast<unsigned long long>(state_out.lastSeq()),
              static_cast<unsigned long long>(command_out.lastSeq()), rate_hz,
              static_cast<unsigned long long>(failures));
  return failures == 0 ? 0 : 1;
}

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr,
               "stride-shm-stream: %s\nusage: stride-shm-stream --role pub|sub --dds fast|cyclone "
               "--domain D [--count N] [--rate HZ] [--timeout-s S]\n",
               why.c_str());
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  std::string role;
  std::uint64_t count = 5000;
  double rate_hz = 1000.0, timeout_s = 30.0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--role")
      role = value();
    else if (arg == "--count")
      count = std::strtoull(value().c_str(), nullptr, 10);
    else if (arg == "--rate")
      rate_hz = std::atof(value().c_str());
    else if (arg == "--timeout-s")
      timeout_s = std::atof(value().c_str());
    else if (arg == "--dds" || arg == "--domain")
      (void)value();  // read by stride::bus
    else
      usage("unknown argument '" + arg + "'");
  }
  if (role != "pub" && role != "sub") usage("--role must be pub or sub");
  if (count == 0 || !(rate_hz > 0) || !(timeout_s > 0)) usage("bad --count, --rate or --timeout-s");
  try {
    const char* const* args = argv;
    auto p = bus::makeParticipant({.vendor = bus::vendorFromArgs(argc, args),
                                   .domain_id = bus::domainFromArgs(argc, args),
                                   .name = "shm-stream-" + role});
    return role == "pub" ? runPub(*p, count, rate_hz, timeout_s) : runSub(*p, count, timeout_s);
  } catch (const bus::BusError& e) {
    std::fprintf(stderr, "stride-shm-stream: %s\n", e.what());
    return 2;
  }
}
