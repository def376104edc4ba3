// stride-security-probe: the participants the security tests put beside a running stack.
//
//   stride-security-probe rogue  --dds V --domain D [--duration S] [--rate HZ]
//       A hostile participant: publishes JointCommand and LocomotionPlan samples that hold NaN,
//       so that every sample a stride reader accepts is counted in its rejected_invalid counter
//       (the stack itself never sends NaN: the bus refuses it on write). It writes through the
//       vendor writer directly, past the bus's finite check. Its identity, if any, comes from the
//       environment ($STRIDE_SECURITY_DIR, $STRIDE_SECURITY_IDENTITY) as for any stride process.
//       Prints one JSON line: {"written": N, "written_joint_command": ..,
//       "written_locomotion_plan":
//       .., "matched_max": M, "denied": "..."}; a writer the
//       local security plugin refuses is reported in "denied" (exit 0: that is a result).
//   stride-security-probe canary pub|sub --topic NAME --dds V --domain D [--count N] [--rate HZ]
//                                [--timeout S]
//       RobotState, JointCommand or LocomotionPlan samples with a known field pattern (every
//       double of one array is kCanaryValue, header.source_id is "STRIDE-CANARY"), for the
//       encryption test to look for on the wire. pub waits for a reader, then writes at least N
//       samples and on until the reader has left (or --timeout after its first write); sub counts
//       the canaries it receives, leaves at N and prints {"received": N}.
//
// Exit codes: 0 done, 1 BusError (one line on stderr), 2 usage error.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <thread>

#include "stride/bus/bus.hpp"

namespace {

namespace bus = stride::bus;
namespace msg = stride::msg;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

constexpr double kCanaryValue = 1234.5678;  // little-endian bytes: ad fa 5c 6d 45 4a 93 40
constexpr const char* kCanarySource = "STRIDE-CANARY";

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr,
               "stride-security-probe: %s\nusage: stride-security-probe rogue --dds V --domain D "
               "[--duration S] [--rate HZ]\n       stride-security-probe canary pub|sub --topic "
               "NAME --dds V --domain D [--count N] [--rate HZ] [--timeout S]\n",
               why.c_str());
  std::exit(2);
}

struct Args {
  std::string mode, role, topic;
  bus::Vendor vendor{bus::Vendor::kFast};
  int domain{0};
  double duration_s{3.0}, rate_hz{200.0}, timeout_s{20.0};
  int count{200};
};

// A vendor writer without the bus's finite check (the bus's Writer<T> refuses NaN on write).
template <class T>
class RawWriter {
 public:
  RawWriter(bus::Participant& participant, const bus::Topic<T>& topic) {
    config_.topic = topic.spec;
    config_.ops = &bus::detail::typeOps<T>();
    config_.state = std::make_shared<bus::detail::EndpointState>(config_.topic.name);
    backend_ = participant.createWriter(config_);
  }
  bool write(const T& m) {
    ++seq_;
    return backend_->write(&m, seq_, bus::detail::monotonicNowNs());
  }
  std::int64_t matched() const { return config_.state->snapshot().matched; }

 private:
  bus::detail::EndpointConfig config_;
  std::unique_ptr<bus::detail::WriterBackend> backend_;
  std::uint64_t seq_{0};
};

int runRogue(const Args& a) {
  auto p = bus::makeParticipant({.vendor = a.vendor, .domain_id = a.domain, .name = "rogue"});
  std::string denied;
  std::optional<RawWriter<msg::JointCommand>> cmd;
  std::optional<RawWriter<msg::LocomotionPlan>> plan;
  try {
    cmd.emplace(*p, bus::topics::kJointCommand);
  } catch (const bus::BusError& e) {
    denied += std::string(denied.empty() ? "" : "; ") + e.what();
  }
  try {
    plan.emplace(*p, bus::topics::kLocomotionPlan);
  } catch (const bus::BusError& e) {
    denied += std::string(denied.empty() ? "" : "; ") + e.what();
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  msg::JointCommand c{};
  c.header.source_id.assign("rogue");
  c.state_seq = 1;
  c.torque.fill(nan);
  msg::LocomotionPlan l{};
  l.header.source_id.assign("rogue");
  l.knot_count = 1;
  l.knots[0].com_position = {nan, nan, nan};
  std::uint64_t written_command = 0, written_plan = 0;
  std::int64_t matched_max = 0;
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / a.rate_hz));
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(a.duration_s));
  for (auto next = Clock::now(); Clock::now() < end; next += period) {
    if (cmd && cmd->write(c)) ++written_command;
    if (plan && plan->write(l)) ++written_plan;
    matched_max = std::max({matched_max, cmd ? cmd->matched() : 0, plan ? plan->matched() : 0});
    std::this_thread::sleep_until(next);
  }
  std::string escaped;
  for (const char ch : denied)
    escaped += ch == '"' || ch == '\\' ? std::string("\\") + ch : std::string(1, ch);
  std::printf(
      "{\"written\": %llu, \"written_joint_command\": %llu, \"written_locomotion_plan\": %llu, "
      "\"matched_max\": %lld, \"denied\": \"%s\"}\n",
      static_cast<unsigned long long>(written_command + written_plan),
      static_cast<unsigned long long>(written_command),
      static_cast<unsigned long long>(written_plan), static_cast<long long>(matched_max),
      escaped.c_str());
  return 0;
}

void fillCanary(msg::RobotState& m) { m.joint_position.fill(kCanaryValue); }
void fillCanary(msg::JointCommand& m) { m.torque.fill(kCanaryValue); }
void fillCanary(msg::LocomotionPlan& m) {
  m.knot_count = 1;
  m.knots[0].com_position = {kCanaryValue, kCanaryValue, kCanaryValue};
}
bool isCanary(const msg::RobotState& m) { return m.joint_position[0] == kCanaryValue; }
bool isCanary(const msg::JointCommand& m) { return m.torque[0] == kCanaryValue; }
bool isCanary(const msg::LocomotionPlan& m) { return m.knots[0].com_position[0] == kCanaryValue; }

template <class T>
int runCanary(const Args& a, const bus::Topic<T>& topic) {
  auto p = bus::makeParticipant({.vendor = a.vendor, .domain_id = a.domain, .name = "canary"});
  const auto timeout =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(a.timeout_s));
  if (a.role == "pub") {
    bus::Writer<T> out(*p, topic);
    const auto give_up = Clock::now() + timeout;
    while (out.status().matched < 1 && Clock::now() < give_up) std::this_thread::sleep_for(5ms);
    // matching is not symmetric: this writer has matched the reader, but the reader may not yet
    // have matched this writer, and a best-effort stream (RobotState) drops what it writes before
    // that (a loaded fast -> cyclone run lost all 100 canaries); give the other side time
    std::this_thread::sleep_for(1s);
    T m{};
    m.header.source_id.assign(kCanarySource);
    fillCanary(m);
    const auto period =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / a.rate_hz));
    // Write at least N, then on until the reader leaves (it does once it has counted N): a
    // loaded run can still lose the first best-effort samples to a reader whose side of the
    // match (or, with security, whose crypto tokens) lags (a cyclone -> cyclone run counted 43
    // of 100), and the test is about what crosses the wire, not about best-effort delivery.
    int written = 0;
    long long matched_max = 0;
    const auto stop_by = Clock::now() + timeout;
    for (auto next = Clock::now(); Clock::now() < stop_by; next += period) {
      written += out.write(m) ? 1 : 0;
      const long long matched = out.status().matched;
      matched_max = std::max(matched_max, matched);
      if (written >= a.count && matched == 0) break;
      std::this_thread::sleep_until(next);
    }
    std::this_thread::sleep_for(300ms);  // let the last samples (and their repairs) go out
    std::printf("{\"written\": %d, \"matched_max\": %lld}\n", written, matched_max);
    return 0;
  }
  bus::Reader<T> in(*p, topic);
  int received = 0;
  const auto give_up = Clock::now() + timeout;
  T m{};
  while (received < a.count && Clock::now() < give_up) {
    if (in.waitFor(m, 50ms) && isCanary(m)) ++received;
  }
  std::printf("{\"received\": %d}\n", received);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  int i = 1;
  if (i < argc) a.mode = argv[i++];
  if (a.mode == "canary" && i < argc) a.role = argv[i++];
  try {
    a.vendor = bus::vendorFromArgs(argc, argv);
    a.domain = bus::domainFromArgs(argc, argv);
  } catch (const bus::BusError& e) {
    usage(e.what());
  }
  for (; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--dds" || arg == "--domain") {
      value();  // read above
    } else if (arg == "--topic") {
      a.topic = value();
    } else if (arg == "--duration") {
      a.duration_s = std::atof(value().c_str());
    } else if (arg == "--rate") {
      a.rate_hz = std::atof(value().c_str());
    } else if (arg == "--timeout") {
      a.timeout_s = std::atof(value().c_str());
    } else if (arg == "--count") {
      a.count = std::atoi(value().c_str());
    } else {
      usage("unknown argument '" + arg + "'");
    }
  }
  if (!(a.rate_hz > 0.0) || !(a.duration_s > 0.0) || a.count < 1)
    usage("bad --rate/--duration/--count");
  try {
    if (a.mode == "rogue") return runRogue(a);
    if (a.mode == "canary") {
      if (a.role != "pub" && a.role != "sub") usage("canary needs pub or sub");
      if (a.topic == bus::topics::kRobotState.spec.name)
        return runCanary(a, bus::topics::kRobotState);
      if (a.topic == bus::topics::kJointCommand.spec.name)
        return runCanary(a, bus::topics::kJointCommand);
      if (a.topic == bus::topics::kLocomotionPlan.spec.name)
        return runCanary(a, bus::topics::kLocomotionPlan);
      usage("--topic: one of stride/robot_state, stride/joint_command, stride/locomotion_plan");
    }
    usage("unknown mode '" + a.mode + "' (rogue or canary)");
  } catch (const bus::BusError& e) {
    std::fprintf(stderr, "stride-security-probe: %s\n", e.what());
    return 1;
  }
}
