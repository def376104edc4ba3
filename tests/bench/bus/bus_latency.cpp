// stride-bench-bus-latency: one-way latency of stride::bus over loopback, ping-pong between two
// processes, for every vendor pair and two message sizes (RobotState, LocomotionPlan).
//
//   stride-bench-bus-latency [--count N] [--rate HZ] [--pairs fast:fast,fast:cyclone,...]
//                            [--messages robot_state,locomotion_plan] [--domain D] [--json FILE]
//                            [--security-dir DIR [--security off,on]]
//
// With --security-dir (identities of deploy/security/setup.sh --policy bench: bench-ping and
// bench-pong), every pair is measured open and with DDS Security (PKI-DH, signed permissions, the
// bench topics encrypted with AES-GCM as the streams they stand for), one after the other.
// $STRIDE_SECURITY_DIR is ignored: the open runs are open.
//
// The ping process writes a sample, the pong process (this binary, forked and exec'd with
// --role pong) answers each one at once; ping sends the next only after the answer, paced at
// --rate (default 1000 Hz, the plant's rate). One-way latency is measured directly on the
// machine's shared CLOCK_MONOTONIC: forward = pong's receive time - ping's write stamp
// (header.wall_time_ns, set by the bus at write), backward = ping's receive time - pong's write
// stamp. An answer that does not come within 100 ms counts as lost. The topics use the table's
// QoS of the stream they stand for (state: reliable keep-last-1 with a 20 ms deadline; plan:
// reliable keep-last-1 with 100 ms).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "stride/bus/bus.hpp"
#include "stride/bus/test_domains.hpp"

namespace {

namespace bus = stride::bus;
namespace msg = stride::msg;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

template <class T>
struct Channel {
  bus::Topic<T> ping;
  bus::Topic<T> pong;
};
constexpr Channel<msg::RobotState> kState{
    bus::makeTopic<msg::RobotState>("bench/ping_robot_state", bus::qos::kStateStream),
    bus::makeTopic<msg::RobotState>("bench/pong_robot_state", bus::qos::kStateStream)};
constexpr Channel<msg::LocomotionPlan> kPlan{
    bus::makeTopic<msg::LocomotionPlan>("bench/ping_locomotion_plan", bus::qos::kPlanStream),
    bus::makeTopic<msg::LocomotionPlan>("bench/pong_locomotion_plan", bus::qos::kPlanStream)};

// Where pong puts what ping needs back: the seq it answers and the forward one-way latency it
// measured (its receive time - the ping's write stamp), since the bus restamps the header.
void markAnswer(msg::RobotState& m, std::uint64_t ping_seq, std::int64_t forward_ns) {
  m.tick = ping_seq;
  m.header.sim_time_ns = forward_ns;
}
void markAnswer(msg::LocomotionPlan& m, std::uint64_t ping_seq, std::int64_t forward_ns) {
  m.observation_seq = ping_seq;
  m.header.sim_time_ns = forward_ns;
}
std::uint64_t answeredSeq(const msg::RobotState& m) { return m.tick; }
std::uint64_t answeredSeq(const msg::LocomotionPlan& m) { return m.observation_seq; }

template <class T>
T payload() {
  T m{};
  m.header.source_id.assign("bench");
  if constexpr (std::is_same_v<T, msg::RobotState>) {
    m.base_orientation[0] = 1.0;
    for (std::size_t i = 0; i < m.joint_position.size(); ++i) m.joint_position[i] = 0.01 * i;
  } else {
    m.knot_count = 32;
    for (std::size_t i = 0; i < m.knots.size(); ++i) m.knots[i].com_position[2] = 0.6 + 0.001 * i;
  }
  return m;
}

// ---- pong ------------------------------------------------------------------------------------
// The identity of one side in --security-dir, or none (an open domain).
std::optional<bus::SecurityFiles> identity(const std::string& security_dir, const char* name) {
  if (security_dir.empty()) return std::nullopt;
  return bus::securityFilesIn(security_dir, name);
}

template <class T>
int runPong(bus::Vendor vendor, int domain, const Channel<T>& channel,
            const std::string& security_dir) {
  auto p = bus::makeParticipant({.vendor = vendor,
                                 .domain_id = domain,
                                 .name = "bench-pong",
                                 .security = identity(security_dir, "bench-pong")});
  bus::Writer<T> out(*p, channel.pong);
  std::mutex write_mutex;  // before the reader: its callback may run until it is gone
  bus::Reader<T> in(*p, channel.ping);
  in.onData([&](const T& sample) {
    const std::int64_t received = bus::detail::monotonicNowNs();
    T answer = sample;
    markAnswer(answer, sample.header.seq, received - sample.header.wall_time_ns);
    std::lock_guard lock(write_mutex);
    (void)out.write(answer);
  });
  // runs until ping's SIGTERM
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  int sig = 0;
  sigwait(&set, &sig);
  return 0;
}

// ---- ping ------------------------------------------------------------------------------------
struct Result {
  std::string message, ping_vendor, pong_vendor;
  bool secure{false};
  int sent{0}, lost{0};
  double p50_us{}, p99_us{}, max_us{}, back_p50_us{}, back_p99_us{}, rtt_half_p50_us{};
  double discovery_ms{};  // from the ping's participant start to both matches (with security:
                          // authentication, permissions and key exchange included)
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

template <class T>
bool runPing(bus::Vendor vendor, int domain, const Channel<T>& channel, int count, double rate_hz,
             const std::string& security_dir, Result& result) {
  auto p = bus::makeParticipant({.vendor = vendor,
                                 .domain_id = domain,
                                 .name = "bench-ping",
                                 .security = identity(security_dir, "bench-ping")});
  bus::Writer<T> out(*p, channel.ping);
  bus::Reader<T> in(*p, channel.pong);
  // discovery both ways
  const auto discovery_start = Clock::now();
  const auto discovery_end = discovery_start + 10s;
  while ((out.status().matched < 1 || in.status().matched < 1) && Clock::now() < discovery_end) {
    std::this_thread::sleep_for(5ms);
  }
  if (out.status().matched < 1 || in.status().matched < 1) {
    std::fprintf(stderr, "bench: pong not discovered within 10 s\n");
    return false;
  }
  result.discovery_ms =
      std::chrono::duration<double, std::milli>(Clock::now() - discovery_start).count();
  const T sample = payload<T>();
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));
  const int warmup = std::max(50, count / 20);
  std::vector<double> forward, backward, rtt_half;
  forward.reserve(count);
  T answer{};
  auto next = Clock::now();
  for (int i = 0; i < warmup + count; ++i) {
    next += period;
    const std::int64_t sent_ns = bus::detail::monotonicNowNs();
    if (!out.write(sample)) return false;
    const std::uint64_t seq = out.lastSeq();
    bool answered = false;
    const auto give_up = Clock::now() + 100ms;
    while (Clock::now() < give_up) {
      if (!in.waitFor(answer, 100ms)) break;
      if (answeredSeq(answer) == seq) {
        answered = true;
        break;
      }
    }
    const std::int64_t now = bus::detail::monotonicNowNs();
    if (i >= warmup) {
      ++result.sent;
      if (!answered) {
        ++result.lost;
      } else {
        forward.push_back(static_cast<double>(answer.header.sim_time_ns) / 1e3);
        backward.push_back(static_cast<double>(now - answer.header.wall_time_ns) / 1e3);
        rtt_half.push_back(static_cast<double>(now - sent_ns) / 2e3);
      }
    }
    std::this_thread::sleep_until(next);
  }
  result.p50_us = percentile(forward, 0.50);
  result.p99_us = percentile(forward, 0.99);
  result.max_us = forward.empty() ? 0.0 : *std::max_element(forward.begin(), forward.end());
  result.back_p50_us = percentile(backward, 0.50);
  result.back_p99_us = percentile(backward, 0.99);
  result.rtt_half_p50_us = percentile(rtt_half, 0.50);
  return true;
}

}  // namespace

namespace {

std::vector<std::string> splitCsv(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto comma = text.find(',', start);
    const auto item =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (!item.empty()) out.push_back(item);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr,
               "stride-bench-bus-latency: %s\nusage: stride-bench-bus-latency [--count N] "
               "[--rate HZ] [--pairs fast:cyclone,...] [--messages robot_state,locomotion_plan] "
               "[--domain D] [--json FILE] [--security-dir DIR [--security off,on]]\n",
               why.c_str());
  std::exit(2);
}

// Forks and execs this binary as the pong side; returns its pid.
pid_t startPong(const char* self, const std::string& vendor, int domain,
                const std::string& message, const std::string& security_dir) {
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string domain_text = std::to_string(domain);
    if (security_dir.empty()) {
      execl(self, self, "--role", "pong", "--dds", vendor.c_str(), "--domain", domain_text.c_str(),
            "--messages", message.c_str(), static_cast<char*>(nullptr));
    } else {
      execl(self, self, "--role", "pong", "--dds", vendor.c_str(), "--domain", domain_text.c_str(),
            "--messages", message.c_str(), "--security-dir", security_dir.c_str(),
            "--security", "on", static_cast<char*>(nullptr));
    }
    _exit(127);
  }
  return pid;
}

}  // namespace

int main(int argc, char** argv) {
  std::string role = "ping", pairs_text = "fast:fast,fast:cyclone,cyclone:fast,cyclone:cyclone";
  std::string messages_text = "robot_state,locomotion_plan", json_file, dds = "fast";
  std::string security_dir, security_text;
  int count = 5000, domain = 0;
  double rate_hz = 1000.0;
  bool domain_given = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--role")
      role = value();
    else if (arg == "--dds")
      dds = value();
    else if (arg == "--pairs")
      pairs_text = value();
    else if (arg == "--messages")
      messages_text = value();
    else if (arg == "--json")
      json_file = value();
    else if (arg == "--security-dir")
      security_dir = value();
    else if (arg == "--security")
      security_text = value();
    else if (arg == "--count")
      count = std::atoi(value().c_str());
    else if (arg == "--rate")
      rate_hz = std::atof(value().c_str());
    else if (arg == "--domain") {
      domain = std::atoi(value().c_str());
      domain_given = true;
    } else
      usage("unknown argument '" + arg + "'");
  }
  if (count <= 0) usage("--count must be positive");
  if (!(rate_hz > 0)) usage("--rate must be positive");
  // the open runs must be open whatever the environment says
  unsetenv("STRIDE_SECURITY_DIR");
  if (security_text.empty()) security_text = security_dir.empty() ? "off" : "off,on";
  std::vector<bool> security_modes;
  for (const auto& mode : splitCsv(security_text)) {
    if (mode != "off" && mode != "on") usage("--security '" + mode + "': expected off, on or off,on");
    security_modes.push_back(mode == "on");
  }
  if (security_modes.empty()) usage("--security: no mode given");
  if (security_dir.empty() &&
      std::find(security_modes.begin(), security_modes.end(), true) != security_modes.end()) {
    usage("--security on needs --security-dir DIR (deploy/security/setup.sh --policy bench)");
  }
  // the benchmarks' range of stride/bus/test_domains.hpp, away from every test's domain; by pid so
  // that two benchmark runs at once do not meet
  if (!domain_given) {
    constexpr auto kRange = bus::test_domains::kBench;
    // a secure domain goes up to kMaxSecureDomainId only
    const int last = security_dir.empty() ? kRange.last : bus::kMaxSecureDomainId;
    domain = kRange.first + static_cast<int>(getpid() % (last - kRange.first + 1));
  }
  try {
    if (role == "pong") {
      const bus::Vendor vendor = bus::parseVendor(dds);
      const std::string dir = security_modes.back() ? security_dir : std::string();
      return messages_text == "locomotion_plan" ? runPong(vendor, domain, kPlan, dir)
                                                : runPong(vendor, domain, kState, dir);
    }
    std::vector<Result> results;
    std::printf("%-16s %-8s %-8s %-8s %6s %5s %9s %9s %9s %11s %11s %11s %13s\n", "message", "ping",
                "pong", "security", "sent", "lost", "p50[us]", "p99[us]", "max[us]", "back p50",
                "back p99", "rtt/2 p50", "discovery[ms]");
    for (const auto& message : splitCsv(messages_text)) {
      if (message != "robot_state" && message != "locomotion_plan") {
        usage("unknown message '" + message + "'");
      }
      for (const auto& pair : splitCsv(pairs_text)) {
        const auto colon = pair.find(':');
        if (colon == std::string::npos) usage("bad pair '" + pair + "' (expected PING:PONG)");
        const std::string ping_vendor = pair.substr(0, colon), pong_vendor = pair.substr(colon + 1);
        const bus::Vendor ping = bus::parseVendor(ping_vendor);
        bus::parseVendor(pong_vendor);
        for (const bool secure : security_modes) {
          const std::string dir = secure ? security_dir : std::string();
          const pid_t pong = startPong(argv[0], pong_vendor, domain, message, dir);
          Result r{message, ping_vendor, pong_vendor, secure};
          const bool ok =
              message == "robot_state"
                  ? runPing(ping, domain, kState, count, rate_hz, dir, r)
                  : runPing(ping, domain, kPlan, count, rate_hz, dir, r);
          kill(pong, SIGTERM);
          waitpid(pong, nullptr, 0);
          if (!ok) {
            std::fprintf(stderr, "bench: %s %s -> %s (security %s) failed\n", message.c_str(),
                         ping_vendor.c_str(), pong_vendor.c_str(), secure ? "on" : "off");
            return 1;
          }
          std::printf("%-16s %-8s %-8s %-8s %6d %5d %9.1f %9.1f %9.1f %11.1f %11.1f %11.1f %13.1f\n",
                      message.c_str(), ping_vendor.c_str(), pong_vendor.c_str(),
                      secure ? "on" : "off", r.sent, r.lost, r.p50_us, r.p99_us, r.max_us,
                      r.back_p50_us, r.back_p99_us, r.rtt_half_p50_us, r.discovery_ms);
          std::fflush(stdout);
          results.push_back(r);
        }
      }
    }
    if (!json_file.empty()) {
      std::ofstream out(json_file);
      out << "[\n";
      for (std::size_t i = 0; i < results.size(); ++i) {
        const auto& r = results[i];
        out << "  {\"message\": \"" << r.message << "\", \"ping\": \"" << r.ping_vendor
            << "\", \"pong\": \"" << r.pong_vendor
            << "\", \"security\": " << (r.secure ? "true" : "false") << ", \"sent\": " << r.sent
            << ", \"lost\": " << r.lost << ", \"one_way_p50_us\": " << r.p50_us
            << ", \"one_way_p99_us\": " << r.p99_us << ", \"one_way_max_us\": " << r.max_us
            << ", \"back_p50_us\": " << r.back_p50_us << ", \"back_p99_us\": " << r.back_p99_us
            << ", \"rtt_half_p50_us\": " << r.rtt_half_p50_us
            << ", \"discovery_ms\": " << r.discovery_ms << ", \"rate_hz\": " << rate_hz << "}"
            << (i + 1 < results.size() ? "," : "") << "\n";
      }
      out << "]\n";
    }
    return 0;
  } catch (const bus::BusError& e) {
    std::fprintf(stderr, "stride-bench-bus-latency: %s\n", e.what());
    return 2;
  }
}
