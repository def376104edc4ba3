// stride-bench-bus-latency: one-way latency of stride::bus between two processes on one host,
// ping-pong, for every vendor pair, two message sizes (RobotState, LocomotionPlan) and, with
// --shm, over the shared-memory profiles as well as over UDP on loopback.
//
//   stride-bench-bus-latency [--count N] [--rate HZ] [--pairs fast:fast,fast:cyclone,...]
//                            [--messages robot_state,locomotion_plan] [--shm off|on|both]
//                            [--deadline table|vendor|none] [--repeat R] [--domain D]
//                            [--json FILE] [--security-dir DIR [--security off,on]]
//
// --shm on runs both sides with deploy/profiles/{fastdds,cyclonedds}_shm.xml (Fast DDS's SHM
// transport, Cyclone's iceoryx; an iceoryx RouDi must be running for Cyclone, see
// docs/deploy.md), off with the loopback profiles, both does each row both ways. --deadline:
// table (default) uses the table's QoS, whose state-stream deadline stride::bus watches itself
// (DeadlineWatch::kLocal); vendor hands that deadline to Fast DDS / Cyclone instead (the baseline:
// how it was before); none drops it. Every row runs in a fresh ping process (Fast DDS
// keeps its XML profiles per process), is repeated --repeat times, and the load averages before
// and after it are printed with it: the machine may be shared.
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
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>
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
constexpr bus::QosProfile withoutDeadline(bus::QosProfile qos) {
  qos.deadline = std::chrono::nanoseconds(0);
  return qos;
}
// the table's deadline handed to the vendor (DeadlineWatch::kMatched): how the state stream was
// configured before its deadline became local; kept as the baseline
constexpr bus::QosProfile withVendorDeadline(bus::QosProfile qos) {
  qos.deadline_watch = bus::DeadlineWatch::kMatched;
  return qos;
}
constexpr Channel<msg::RobotState> kState{
    bus::makeTopic<msg::RobotState>("bench/ping_robot_state", bus::qos::kStateStream),
    bus::makeTopic<msg::RobotState>("bench/pong_robot_state", bus::qos::kStateStream)};
constexpr Channel<msg::LocomotionPlan> kPlan{
    bus::makeTopic<msg::LocomotionPlan>("bench/ping_locomotion_plan", bus::qos::kPlanStream),
    bus::makeTopic<msg::LocomotionPlan>("bench/pong_locomotion_plan", bus::qos::kPlanStream)};
constexpr Channel<msg::RobotState> kStateVendorDeadline{
    bus::makeTopic<msg::RobotState>("bench/ping_robot_state",
                                    withVendorDeadline(bus::qos::kStateStream)),
    bus::makeTopic<msg::RobotState>("bench/pong_robot_state",
                                    withVendorDeadline(bus::qos::kStateStream))};
constexpr Channel<msg::LocomotionPlan> kPlanVendorDeadline{
    bus::makeTopic<msg::LocomotionPlan>("bench/ping_locomotion_plan",
                                        withVendorDeadline(bus::qos::kPlanStream)),
    bus::makeTopic<msg::LocomotionPlan>("bench/pong_locomotion_plan",
                                        withVendorDeadline(bus::qos::kPlanStream))};
constexpr Channel<msg::RobotState> kStateNoDeadline{
    bus::makeTopic<msg::RobotState>("bench/ping_robot_state",
                                    withoutDeadline(bus::qos::kStateStream)),
    bus::makeTopic<msg::RobotState>("bench/pong_robot_state",
                                    withoutDeadline(bus::qos::kStateStream))};
constexpr Channel<msg::LocomotionPlan> kPlanNoDeadline{
    bus::makeTopic<msg::LocomotionPlan>("bench/ping_locomotion_plan",
                                        withoutDeadline(bus::qos::kPlanStream)),
    bus::makeTopic<msg::LocomotionPlan>("bench/pong_locomotion_plan",
                                        withoutDeadline(bus::qos::kPlanStream))};

enum class DeadlineMode { kTable, kVendor, kNone };
const Channel<msg::RobotState>& stateChannel(DeadlineMode mode) {
  return mode == DeadlineMode::kNone     ? kStateNoDeadline
         : mode == DeadlineMode::kVendor ? kStateVendorDeadline
                                         : kState;
}
const Channel<msg::LocomotionPlan>& planChannel(DeadlineMode mode) {
  return mode == DeadlineMode::kNone     ? kPlanNoDeadline
         : mode == DeadlineMode::kVendor ? kPlanVendorDeadline
                                         : kPlan;
}
const char* toString(DeadlineMode mode) {
  return mode == DeadlineMode::kNone ? "none" : mode == DeadlineMode::kVendor ? "vendor" : "table";
}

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
// What a ping process hands back to the parent (through a pipe, hence plain numbers only).
struct Result {
  int ok{0};
  int sent{0}, lost{0};
  double p50_us{}, p99_us{}, max_us{}, back_p50_us{}, back_p99_us{}, rtt_half_p50_us{};
  // per exchange, over the measured ones: UDP datagrams sent in this network namespace (both
  // sides; tells whether the data went through shared memory, when nothing else runs in the
  // namespace) and voluntary context switches of the ping process (all its threads)
  double udp_per_exchange{}, ping_switches_per_exchange{};
  double discovery_ms{};  // from the ping's participant start to both matches (with security:
                          // authentication, permissions and key exchange included)
};

// Udp OutDatagrams of this network namespace (/proc/net/snmp), or -1.
long long udpOutDatagrams() {
  std::ifstream in("/proc/net/snmp");
  std::string line, header;
  while (std::getline(in, line)) {
    if (line.rfind("Udp:", 0) != 0) continue;
    if (header.empty()) {
      header = line;
      continue;
    }
    std::istringstream names(header), values(line);
    std::string name, value;
    while (names >> name && values >> value) {
      if (name == "OutDatagrams") return std::atoll(value.c_str());
    }
  }
  return -1;
}

long long contextSwitches() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_nvcsw;  // voluntary: waits for data, locks, timers (not the preemptions of a
                          // loaded machine)
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

template <class T>
bool runPing(bus::Vendor vendor, int domain, const Channel<T>& channel, int count, double rate_hz,
             const std::string& security_dir, Result& result) {
  const auto discovery_start = Clock::now();
  auto p = bus::makeParticipant({.vendor = vendor,
                                 .domain_id = domain,
                                 .name = "bench-ping",
                                 .security = identity(security_dir, "bench-ping")});
  bus::Writer<T> out(*p, channel.ping);
  bus::Reader<T> in(*p, channel.pong);
  // discovery both ways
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
  long long udp_start = 0, switches_start = 0;
  for (int i = 0; i < warmup + count; ++i) {
    if (i == warmup) {
      udp_start = udpOutDatagrams();
      switches_start = contextSwitches();
    }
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
  result.udp_per_exchange =
      static_cast<double>(udpOutDatagrams() - udp_start) / static_cast<double>(count);
  result.ping_switches_per_exchange =
      static_cast<double>(contextSwitches() - switches_start) / static_cast<double>(count);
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
               "[--shm off|on|both] [--deadline table|vendor|none] [--repeat R] [--domain D] "
               "[--json FILE] [--security-dir DIR [--security off,on]]\n",
               why.c_str());
  std::exit(2);
}

// The profile folder: $STRIDE_PROFILE_DIR, else the source tree's deploy/profiles (as stride::bus).
std::string profileDir() {
  const char* dir = std::getenv("STRIDE_PROFILE_DIR");
  return dir != nullptr && *dir != '\0' ? dir : STRIDE_DEFAULT_PROFILE_DIR;
}

// Points this process (and the pong it forks) at the shared-memory or the loopback profiles.
void selectProfiles(bool shm) {
  const std::string dir = profileDir();
  setenv("STRIDE_FASTDDS_PROFILE",
         (dir + (shm ? "/fastdds_shm.xml" : "/fastdds_loopback.xml")).c_str(), 1);
  setenv("STRIDE_CYCLONEDDS_PROFILE",
         (dir + (shm ? "/cyclonedds_shm.xml" : "/cyclonedds_loopback.xml")).c_str(), 1);
}

// Forks and execs this binary as the pong side; returns its pid.
pid_t startPong(const char* self, const std::string& vendor, int domain, const std::string& message,
                DeadlineMode deadline, const std::string& security_dir) {
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string domain_text = std::to_string(domain);
    if (security_dir.empty()) {
      execl(self, self, "--role", "pong", "--dds", vendor.c_str(), "--domain", domain_text.c_str(),
            "--messages", message.c_str(), "--deadline", toString(deadline),
            static_cast<char*>(nullptr));
    } else {
      execl(self, self, "--role", "pong", "--dds", vendor.c_str(), "--domain", domain_text.c_str(),
            "--messages", message.c_str(), "--deadline", toString(deadline), "--security-dir",
            security_dir.c_str(), "--security", "on", static_cast<char*>(nullptr));
    }
    _exit(127);
  }
  return pid;
}

struct Row {
  std::string message, ping_vendor, pong_vendor;
  bool shm{false};
  bool secure{false};
  int repeat{0};
  double load_before{}, load_after{};
  Result r;
};

double loadAverage1() {
  double load[1] = {0.0};
  return getloadavg(load, 1) == 1 ? load[0] : -1.0;
}

// One row in a fresh ping process (forked before this process has touched DDS), which starts its
// pong; the parent gets the numbers through a pipe.
Result runRow(const char* self, const std::string& message, const std::string& ping_vendor,
              const std::string& pong_vendor, bool shm, DeadlineMode deadline, int domain,
              int count, double rate_hz, const std::string& security_dir) {
  int fds[2];
  if (pipe(fds) != 0) return {};
  const pid_t child = fork();
  if (child == 0) {
    close(fds[0]);
    Result r;
    pid_t pong = -1;
    try {
      selectProfiles(shm);
      const bus::Vendor ping = bus::parseVendor(ping_vendor);
      pong = startPong(self, pong_vendor, domain, message, deadline, security_dir);
      bool ok = false;
      if (message == "robot_state") {
        ok = runPing(ping, domain, stateChannel(deadline), count, rate_hz, security_dir, r);
      } else {
        ok = runPing(ping, domain, planChannel(deadline), count, rate_hz, security_dir, r);
      }
      r.ok = ok ? 1 : 0;
    } catch (const bus::BusError& e) {
      std::fprintf(stderr, "stride-bench-bus-latency: %s\n", e.what());
    }
    if (pong > 0) {
      kill(pong, SIGTERM);
      waitpid(pong, nullptr, 0);
    }
    const ssize_t written = write(fds[1], &r, sizeof r);
    _exit(written == static_cast<ssize_t>(sizeof r) ? 0 : 1);
  }
  close(fds[1]);
  Result r;
  const ssize_t got = read(fds[0], &r, sizeof r);
  close(fds[0]);
  waitpid(child, nullptr, 0);
  if (got != static_cast<ssize_t>(sizeof r)) r.ok = 0;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  std::string role = "ping", pairs_text = "fast:fast,fast:cyclone,cyclone:fast,cyclone:cyclone";
  std::string messages_text = "robot_state,locomotion_plan", json_file, dds = "fast";
  std::string shm_text = "off", deadline_text = "table";
  std::string security_dir, security_text;
  int count = 5000, domain = 0, repeat = 1;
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
    else if (arg == "--count")
      count = std::atoi(value().c_str());
    else if (arg == "--rate")
      rate_hz = std::atof(value().c_str());
    else if (arg == "--repeat")
      repeat = std::atoi(value().c_str());
    else if (arg == "--shm")
      shm_text = value();
    else if (arg == "--deadline")
      deadline_text = value();
    else if (arg == "--security-dir")
      security_dir = value();
    else if (arg == "--security")
      security_text = value();
    else if (arg == "--domain") {
      domain = std::atoi(value().c_str());
      domain_given = true;
    } else
      usage("unknown argument '" + arg + "'");
  }
  if (count <= 0) usage("--count must be positive");
  if (repeat <= 0) usage("--repeat must be positive");
  if (!(rate_hz > 0)) usage("--rate must be positive");
  if (shm_text != "off" && shm_text != "on" && shm_text != "both") {
    usage("--shm '" + shm_text + "': expected off, on or both");
  }
  if (deadline_text != "table" && deadline_text != "vendor" && deadline_text != "none") {
    usage("--deadline '" + deadline_text + "': expected table, vendor or none");
  }
  const DeadlineMode deadline = deadline_text == "none"     ? DeadlineMode::kNone
                                : deadline_text == "vendor" ? DeadlineMode::kVendor
                                                            : DeadlineMode::kTable;
  // the open runs must be open whatever the environment says
  unsetenv("STRIDE_SECURITY_DIR");
  if (security_text.empty()) security_text = security_dir.empty() ? "off" : "off,on";
  std::vector<bool> security_modes;
  for (const auto& mode : splitCsv(security_text)) {
    if (mode != "off" && mode != "on")
      usage("--security '" + mode + "': expected off, on or off,on");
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
      if (messages_text == "locomotion_plan")
        return runPong(vendor, domain, planChannel(deadline), dir);
      return runPong(vendor, domain, stateChannel(deadline), dir);
    }
    std::vector<bool> shm_modes;
    if (shm_text != "on") shm_modes.push_back(false);
    if (shm_text != "off") shm_modes.push_back(true);
    std::vector<Row> rows;
    std::printf("%-16s %-8s %-8s %-4s %-8s %6s %5s %9s %9s %9s %9s %9s %7s %7s %13s %11s\n",
                "message", "ping", "pong", "shm", "security", "sent", "lost", "p50[us]", "p99[us]",
                "max[us]", "back p50", "back p99", "udp/x", "csw/x", "discovery[ms]", "load");
    for (const auto& message : splitCsv(messages_text)) {
      if (message != "robot_state" && message != "locomotion_plan") {
        usage("unknown message '" + message + "'");
      }
      for (const auto& pair : splitCsv(pairs_text)) {
        const auto colon = pair.find(':');
        if (colon == std::string::npos) usage("bad pair '" + pair + "' (expected PING:PONG)");
        const std::string ping_vendor = pair.substr(0, colon), pong_vendor = pair.substr(colon + 1);
        bus::parseVendor(ping_vendor);
        bus::parseVendor(pong_vendor);
        for (const bool shm : shm_modes) {
          for (const bool secure : security_modes) {
            const std::string dir = secure ? security_dir : std::string();
            for (int k = 0; k < repeat; ++k) {
              Row row{message, ping_vendor, pong_vendor, shm, secure, k, loadAverage1(), 0.0, {}};
              row.r = runRow(argv[0], message, ping_vendor, pong_vendor, shm, deadline, domain,
                             count, rate_hz, dir);
              row.load_after = loadAverage1();
              if (row.r.ok == 0) {
                std::fprintf(stderr, "bench: %s %s -> %s (shm %s, security %s) failed\n",
                             message.c_str(), ping_vendor.c_str(), pong_vendor.c_str(),
                             shm ? "on" : "off", secure ? "on" : "off");
                return 1;
              }
              const Result& r = row.r;
              std::printf(
                  "%-16s %-8s %-8s %-4s %-8s %6d %5d %9.1f %9.1f %9.1f %9.1f %9.1f %7.2f %7.2f "
                  "%13.1f %5.1f-%-5.1f\n",
                  message.c_str(), ping_vendor.c_str(), pong_vendor.c_str(), shm ? "on" : "off",
                  secure ? "on" : "off", r.sent, r.lost, r.p50_us, r.p99_us, r.max_us,
                  r.back_p50_us, r.back_p99_us, r.udp_per_exchange, r.ping_switches_per_exchange,
                  r.discovery_ms, row.load_before, row.load_after);
              std::fflush(stdout);
              rows.push_back(row);
            }
          }
        }
      }
    }
    if (!json_file.empty()) {
      std::ofstream out(json_file);
      out << "[\n";
      for (std::size_t i = 0; i < rows.size(); ++i) {
        const auto& row = rows[i];
        const auto& r = row.r;
        out << "  {\"message\": \"" << row.message << "\", \"ping\": \"" << row.ping_vendor
            << "\", \"pong\": \"" << row.pong_vendor
            << "\", \"shm\": " << (row.shm ? "true" : "false")
            << ", \"security\": " << (row.secure ? "true" : "false")
            << ", \"discovery_ms\": " << r.discovery_ms << ", \"deadline\": \"" << deadline_text
            << "\", \"repeat\": " << row.repeat << ", \"sent\": " << r.sent
            << ", \"lost\": " << r.lost << ", \"one_way_p50_us\": " << r.p50_us
            << ", \"one_way_p99_us\": " << r.p99_us << ", \"one_way_max_us\": " << r.max_us
            << ", \"back_p50_us\": " << r.back_p50_us << ", \"back_p99_us\": " << r.back_p99_us
            << ", \"rtt_half_p50_us\": " << r.rtt_half_p50_us
            << ", \"udp_datagrams_per_exchange\": " << r.udp_per_exchange
            << ", \"ping_context_switches_per_exchange\": " << r.ping_switches_per_exchange
            << ", \"rate_hz\": " << rate_hz << ", \"load_before\": " << row.load_before
            << ", \"load_after\": " << row.load_after << "}" << (i + 1 < rows.size() ? "," : "")
            << "\n";
      }
      out << "]\n";
    }
    return 0;
  } catch (const bus::BusError& e) {
    std::fprintf(stderr, "stride-bench-bus-latency: %s\n", e.what());
    return 2;
  }
}
