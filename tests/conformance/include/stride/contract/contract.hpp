// stride::contract: per-service interface contracts and the harness that checks a running service
// against its contract. See docs/conformance.md for the format and an example.
//
// A service declares, in C++, the topics it publishes and subscribes, each with the rate it keeps
// (0: event-driven) and, optionally, the QoS it expects (default: the topic table's):
//
//   const stride::contract::ServiceContract kPlantContract{
//       "plant",
//       {{"stride/robot_state", stride::contract::Direction::kPublishes, 1000.0},
//        {"stride/joint_command", stride::contract::Direction::kSubscribes}}};
//
// checkContract() then watches the running service from the outside with probe endpoints that
// use exactly the table's QoS, on the service's vendor and domain:
//   - a published topic must deliver data (not just match) to the probe reader, with no
//     incompatible-QoS event, at the declared rate within the tolerance;
//   - a subscribed topic must have a reader in the service that the probe writer matches, again
//     with no incompatible-QoS event;
//   - discovery must show no endpoint of another type on a declared topic, and (optionally) no
//     endpoint the declaration does not list.
// Because the probes request the table's QoS, a service that offers less (best effort where the
// table says reliable, volatile where it says transient-local, a longer deadline) fails.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "stride/bus/bus.hpp"

namespace stride::contract {

enum class Direction : std::uint8_t { kPublishes, kSubscribes };

struct TopicContract {
  std::string topic;  // a name of the topic table, e.g. "stride/robot_state"
  Direction direction{Direction::kPublishes};
  double rate_hz{0.0};                   // publishes: the rate kept; 0 = event-driven (no check)
  double rate_tolerance{0.2};            // accepted |measured - rate_hz| / rate_hz
  std::optional<bus::QosProfile> qos{};  // expected QoS; must equal the table's (checked)
};

struct ServiceContract {
  std::string service;
  std::vector<TopicContract> topics;
};

// Problems of the declaration itself: unknown topics, a QoS that differs from the table, a topic
// declared twice, a rate on a subscription. Empty when the declaration is sound.
std::vector<std::string> validate(const ServiceContract& contract);

struct CheckOptions {
  bus::Vendor vendor{bus::Vendor::kFast};
  int domain{0};
  // time to wait for every topic to be discovered and (for publications) to deliver data
  std::chrono::milliseconds discovery_timeout{5000};
  // time over which rates are measured, after discovery
  std::chrono::milliseconds rate_window{1000};
  // Also fail for endpoints the declaration does not have: a writer on a topic the service does
  // not declare as published, or a reader on one it does not declare as subscribed. Every other
  // participant on the domain counts, so a test that feeds inputs lists its feeders' topics in
  // ignore_topics.
  bool check_undeclared{false};
  std::vector<std::string> ignore_topics{};
};

struct TopicResult {
  std::string topic;
  Direction direction{};
  bool ok{false};
  double measured_rate_hz{0.0};  // publications with a declared rate
  bus::EndpointStatus probe;     // counters of the probe endpoint
  std::string detail;            // what was checked, or what is wrong
};

struct ContractReport {
  std::string service;
  bool ok{false};
  std::vector<std::string> declaration_problems;
  std::vector<TopicResult> topics;
  // endpoints of other participants with a wrong type on a declared topic, and (with
  // check_undeclared) endpoints the declaration does not have
  std::vector<std::string> endpoint_problems;
  // Multi-line, one line per topic: "[ok]   stride/robot_state publishes: 998.2 Hz (1000 +-20%)".
  std::string summary() const;
};

// Checks a service that is running now (started by the caller: a ServiceProcess, or its loop in a
// thread on the in-process backend) against its contract. Blocks for at most
// discovery_timeout + rate_window.
ContractReport checkContract(const ServiceContract& contract, const CheckOptions& options);

// A service binary run for a test, stopped with SIGTERM (then SIGKILL) by its pid when the object
// goes; it also gets SIGTERM when the test process dies (PR_SET_PDEATHSIG), so a crashed test
// leaves nothing running. Started as `binary --dds <vendor> --domain <id> args...`, with STRIDE_DDS
// and STRIDE_DOMAIN set, stdout and stderr into log_file (or inherited when empty).
class ServiceProcess {
 public:
  ServiceProcess(const std::string& binary, bus::Vendor vendor, int domain,
                 const std::vector<std::string>& args = {}, const std::string& log_file = {});
  ~ServiceProcess();
  ServiceProcess(const ServiceProcess&) = delete;
  ServiceProcess& operator=(const ServiceProcess&) = delete;

  pid_t pid() const { return pid_; }
  // True while the process runs; once it has exited, exit_status() tells how.
  bool running();
  int exitStatus() const { return status_; }
  // SIGTERM, wait up to grace, then SIGKILL; returns the wait status.
  int stop(std::chrono::milliseconds grace = std::chrono::milliseconds(3000));

 private:
  pid_t pid_{-1};
  int status_{-1};
  bool reaped_{false};
};

}  // namespace stride::contract
