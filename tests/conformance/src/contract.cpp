#include "stride/contract/contract.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

namespace stride::contract {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

bool sameQos(const bus::QosProfile& a, const bus::QosProfile& b) {
  return a.reliability == b.reliability && a.durability == b.durability &&
         a.history_depth == b.history_depth && a.deadline == b.deadline;
}

std::string describeQos(const bus::QosProfile& q) {
  std::ostringstream out;
  out << (q.reliability == bus::Reliability::kReliable ? "reliable" : "best-effort") << ", "
      << (q.durability == bus::Durability::kTransientLocal ? "transient-local" : "volatile")
      << ", keep-last " << q.history_depth << ", deadline "
      << std::chrono::duration<double, std::milli>(q.deadline).count() << " ms";
  return out.str();
}

// A probe endpoint of one topic, type-erased.
class Probe {
 public:
  virtual ~Probe() = default;
  virtual bus::EndpointStatus status() const = 0;
  // publications: arrival times of samples so far (steady clock)
  virtual std::vector<Clock::time_point> arrivals() const { return {}; }
};

template <class T>
class ReaderProbe final : public Probe {
 public:
  ReaderProbe(bus::Participant& p, const bus::Topic<T>& topic) : reader_(p, topic) {
    reader_.onData([this](const T&) {
      std::lock_guard lock(mutex_);
      arrivals_.push_back(Clock::now());
    });
  }
  bus::EndpointStatus status() const override { return reader_.status(); }
  std::vector<Clock::time_point> arrivals() const override {
    std::lock_guard lock(mutex_);
    return arrivals_;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<Clock::time_point> arrivals_;
  bus::Reader<T> reader_;  // last: destroyed first
};

template <class T>
class WriterProbe final : public Probe {
 public:
  WriterProbe(bus::Participant& p, const bus::Topic<T>& topic) : writer_(p, topic) {}
  bus::EndpointStatus status() const override { return writer_.status(); }

 private:
  bus::Writer<T> writer_;
};

std::string directionName(Direction d) {
  return d == Direction::kPublishes ? "publishes" : "subscribes";
}

}  // namespace

std::vector<std::string> validate(const ServiceContract& contract) {
  std::vector<std::string> problems;
  std::set<std::string> seen;
  for (const auto& t : contract.topics) {
    const std::string where = contract.service + ": " + t.topic;
    const bus::TopicSpec* spec = bus::topics::find(t.topic);
    if (spec == nullptr) {
      problems.push_back(where + ": not a topic of the topic table (stride/bus/topics.hpp)");
      continue;
    }
    if (!seen.insert(t.topic + directionName(t.direction)).second) {
      problems.push_back(where + ": declared twice as " + directionName(t.direction));
    }
    if (t.qos && !sameQos(*t.qos, spec->qos)) {
      problems.push_back(where + ": declared QoS (" + describeQos(*t.qos) +
                         ") differs from the topic table (" + describeQos(spec->qos) + ")");
    }
    if (!(t.rate_hz >= 0.0) || !std::isfinite(t.rate_hz)) {
      problems.push_back(where + ": bad rate " + std::to_string(t.rate_hz));
    }
    if (t.direction == Direction::kSubscribes && t.rate_hz != 0.0) {
      problems.push_back(where + ": a rate applies to publications only");
    }
    if (!(t.rate_tolerance > 0.0 && t.rate_tolerance < 1.0)) {
      problems.push_back(where + ": rate tolerance must be in (0, 1)");
    }
  }
  return problems;
}

std::string ContractReport::summary() const {
  std::ostringstream out;
  out << "contract of " << service << ": " << (ok ? "OK" : "VIOLATED") << "\n";
  for (const auto& p : declaration_problems) out << "  [bad declaration] " << p << "\n";
  for (const auto& p : endpoint_problems) out << "  [FAIL] " << p << "\n";
  for (const auto& t : topics) {
    out << "  " << (t.ok ? "[ok]   " : "[FAIL] ") << t.topic << " " << directionName(t.direction)
        << ": " << t.detail << "\n";
  }
  return out.str();
}

ContractReport checkContract(const ServiceContract& contract, const CheckOptions& options) {
  ContractReport report;
  report.service = contract.service;
  report.declaration_problems = validate(contract);
  if (!report.declaration_problems.empty()) return report;

  auto participant = bus::makeParticipant(
      {.vendor = options.vendor, .domain_id = options.domain, .name = "contract-probe"});
  std::vector<std::unique_ptr<Probe>> probes;
  for (const auto& t : contract.topics) {
    bus::topics::visit(*bus::topics::find(t.topic), [&](auto topic) {
      using T = typename decltype(topic)::Type;
      if (t.direction == Direction::kPublishes) {
        probes.push_back(std::make_unique<ReaderProbe<T>>(*participant, topic));
      } else {
        probes.push_back(std::make_unique<WriterProbe<T>>(*participant, topic));
      }
    });
  }

  // discovery: every publication delivers data, every subscription is matched (or a QoS
  // incompatibility shows up, which fails at once)
  auto discovered = [&](std::size_t i) {
    const auto s = probes[i]->status();
    if (s.incompatible_qos > 0) return true;
    return contract.topics[i].direction == Direction::kPublishes ? s.samples > 0 : s.matched > 0;
  };
  const auto discovery_deadline = Clock::now() + options.discovery_timeout;
  for (bool all = false; !all && Clock::now() < discovery_deadline;) {
    all = true;
    for (std::size_t i = 0; i < probes.size(); ++i) all = all && discovered(i);
    if (!all) std::this_thread::sleep_for(5ms);
  }
  // rates: count arrivals over the window that starts now
  const auto window_start = Clock::now();
  std::this_thread::sleep_for(options.rate_window);
  const auto window_end = Clock::now();

  report.ok = true;
  for (std::size_t i = 0; i < probes.size(); ++i) {
    const TopicContract& t = contract.topics[i];
    TopicResult r;
    r.topic = t.topic;
    r.direction = t.direction;
    r.probe = probes[i]->status();
    const bus::TopicSpec& spec = *bus::topics::find(t.topic);
    if (r.probe.incompatible_qos > 0) {
      r.detail = "QoS incompatible with the topic table (" + describeQos(spec.qos) +
                 "): the service offers or requests something else";
    } else if (t.direction == Direction::kSubscribes) {
      r.ok = r.probe.matched > 0;
      r.detail = r.ok ? "a reader with the table's QoS is present"
                      : "no reader in the service (the probe writer matched nothing)";
    } else if (r.probe.samples == 0) {
      r.detail =
          r.probe.matched > 0 ? "matched but no data arrived" : "not published (nothing matched)";
    } else if (t.rate_hz == 0.0) {
      r.ok = true;
      r.detail = "data arrived (" + std::to_string(r.probe.samples) + " samples, event-driven)";
    } else {
      std::size_t in_window = 0;
      for (const auto& at : probes[i]->arrivals()) {
        if (at >= window_start && at < window_end) ++in_window;
      }
      const double seconds = std::chrono::duration<double>(window_end - window_start).count();
      r.measured_rate_hz = static_cast<double>(in_window) / seconds;
      const double error = std::abs(r.measured_rate_hz - t.rate_hz) / t.rate_hz;
      r.ok = error <= t.rate_tolerance;
      char text[160];
      std::snprintf(text, sizeof text, "%.1f Hz measured over %.2f s, declared %.1f Hz +-%.0f%%",
                    r.measured_rate_hz, seconds, t.rate_hz, 100.0 * t.rate_tolerance);
      r.detail = text;
    }
    report.ok = report.ok && r.ok;
    report.topics.push_back(std::move(r));
  }

  // what discovery saw of the other participants: types on declared topics, undeclared endpoints
  auto declared = [&](const std::string& topic, Direction direction) {
    for (const auto& t : contract.topics) {
      if (t.topic == topic && t.direction == direction) return true;
    }
    return false;
  };
  std::set<std::string> reported;
  for (const auto& e : participant->discoveredEndpoints()) {
    const std::string what = std::string(e.is_writer ? "writer" : "reader") + " on " + e.topic;
    const Direction direction = e.is_writer ? Direction::kPublishes : Direction::kSubscribes;
    std::string problem;
    const bus::TopicSpec* spec = bus::topics::find(e.topic);
    if (declared(e.topic, direction) && spec != nullptr && e.type != spec->type_name) {
      problem =
          what + " has type " + e.type + ", the topic table says " + std::string(spec->type_name);
    } else if (options.check_undeclared && !declared(e.topic, direction) &&
               std::find(options.ignore_topics.begin(), options.ignore_topics.end(), e.topic) ==
                   options.ignore_topics.end()) {
      problem = "undeclared " + what + " (type " + e.type + ")";
    }
    if (!problem.empty() && reported.insert(problem).second) {
      report.endpoint_problems.push_back(problem);
    }
  }
  report.ok = report.ok && report.endpoint_problems.empty();
  return report;
}

// ---- ServiceProcess ----------------------------------------------------------------------------
ServiceProcess::ServiceProcess(const std::string& binary, bus::Vendor vendor, int domain,
                               const std::vector<std::string>& args, const std::string& log_file) {
  const std::string vendor_name(bus::toString(vendor));
  const std::string domain_text = std::to_string(domain);
  std::vector<std::string> argv_storage{binary, "--dds", vendor_name, "--domain", domain_text};
  argv_storage.insert(argv_storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_storage) argv.push_back(a.data());
  argv.push_back(nullptr);

  const pid_t parent = getpid();
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("ServiceProcess: fork failed for " + binary);
  if (pid_ == 0) {
    // a test that crashes must not leave its service running (and publishing on the domain)
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);  // the parent died before prctl took effect
    setenv("STRIDE_DDS", vendor_name.c_str(), 1);
    setenv("STRIDE_DOMAIN", domain_text.c_str(), 1);
    if (!log_file.empty()) {
      const int fd = open(log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        dup2(fd, STDOUT_FILENO);
        dup2(fd, STDERR_FILENO);
        close(fd);
      }
    }
    execv(binary.c_str(), argv.data());
    std::fprintf(stderr, "ServiceProcess: cannot execute %s\n", binary.c_str());
    _exit(127);
  }
}

bool ServiceProcess::running() {
  if (reaped_ || pid_ <= 0) return false;
  int status = 0;
  const pid_t r = waitpid(pid_, &status, WNOHANG);
  if (r == pid_) {
    reaped_ = true;
    status_ = status;
    return false;
  }
  return r == 0;
}

int ServiceProcess::stop(std::chrono::milliseconds grace) {
  if (!running()) return status_;
  kill(pid_, SIGTERM);
  const auto deadline = Clock::now() + grace;
  while (running() && Clock::now() < deadline) std::this_thread::sleep_for(5ms);
  if (running()) {
    kill(pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
    reaped_ = true;
    status_ = status;
  }
  return status_;
}

ServiceProcess::~ServiceProcess() { stop(); }

}  // namespace stride::contract
