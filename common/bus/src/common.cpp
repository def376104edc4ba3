// Vendor-neutral parts of the bus: argument parsing, counters, topic checks.
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <thread>

#include "stride/bus/bus.hpp"

namespace stride::bus {

std::string_view toString(Vendor vendor) {
  switch (vendor) {
    case Vendor::kFast:
      return "fast";
    case Vendor::kCyclone:
      return "cyclone";
    case Vendor::kInproc:
      return "inproc";
  }
  return "?";
}

Vendor parseVendor(std::string_view text) {
  if (text == "fast" || text == "fastdds") return Vendor::kFast;
  if (text == "cyclone" || text == "cyclonedds") return Vendor::kCyclone;
  if (text == "inproc") return Vendor::kInproc;
  throw BusError("stride::bus: unknown DDS vendor '" + std::string(text) +
                 "' (expected fast, cyclone or inproc)");
}

namespace {
// The value of --name X or --name=X, or nullopt; throws when the option has no value.
std::optional<std::string_view> optionValue(int argc, const char* const* argv,
                                            std::string_view option) {
  for (int i = 1; i < argc; ++i) {
    std::string_view arg = argv[i];
    if (arg == option) {
      if (i + 1 >= argc)
        throw BusError("stride::bus: option " + std::string(option) + " needs a value");
      return std::string_view(argv[i + 1]);
    }
    if (arg.size() > option.size() && arg.substr(0, option.size()) == option &&
        arg[option.size()] == '=') {
      return arg.substr(option.size() + 1);
    }
  }
  return std::nullopt;
}

int parseDomain(std::string_view text, std::string_view origin) {
  std::string s(text);
  char* end = nullptr;
  errno = 0;
  long value = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || errno != 0 || value < 0 || value > kMaxDomainId) {
    throw BusError("stride::bus: domain id '" + s + "' from " + std::string(origin) +
                   " is not an integer in [0, " + std::to_string(kMaxDomainId) + "]");
  }
  return static_cast<int>(value);
}
}  // namespace

Vendor vendorFromArgs(int argc, const char* const* argv) {
  if (auto value = optionValue(argc, argv, "--dds")) return parseVendor(*value);
  if (const char* env = std::getenv("STRIDE_DDS"); env != nullptr && *env != '\0') {
    try {
      return parseVendor(env);
    } catch (const BusError&) {
      throw BusError(std::string("stride::bus: unknown DDS vendor '") + env +
                     "' in $STRIDE_DDS (expected fast, cyclone or inproc)");
    }
  }
  return Vendor::kFast;
}

int domainFromArgs(int argc, const char* const* argv, int fallback) {
  if (auto value = optionValue(argc, argv, "--domain")) return parseDomain(*value, "--domain");
  if (const char* env = std::getenv("STRIDE_DOMAIN"); env != nullptr && *env != '\0') {
    return parseDomain(env, "$STRIDE_DOMAIN");
  }
  return fallback;
}

std::string_view toString(EventKind kind) {
  switch (kind) {
    case EventKind::kMatched:
      return "matched";
    case EventKind::kUnmatched:
      return "unmatched";
    case EventKind::kDeadlineMissed:
      return "deadline_missed";
    case EventKind::kIncompatibleQos:
      return "incompatible_qos";
    case EventKind::kRejectedInvalid:
      return "rejected_invalid";
  }
  return "?";
}

namespace detail {

EndpointStatus EndpointState::snapshot() const {
  EndpointStatus s;
  s.samples = samples_.load(std::memory_order_relaxed);
  s.rejected_invalid = rejected_invalid_.load(std::memory_order_relaxed);
  s.write_failures = write_failures_.load(std::memory_order_relaxed);
  s.deadline_missed = deadline_missed_.load(std::memory_order_relaxed);
  s.incompatible_qos = incompatible_qos_.load(std::memory_order_relaxed);
  s.matched = matched_.load(std::memory_order_relaxed);
  s.matched_total = matched_total_.load(std::memory_order_relaxed);
  s.unmatched_total = unmatched_total_.load(std::memory_order_relaxed);
  return s;
}

void EndpointState::setCallback(EventCallback cb) {
  std::lock_guard lock(callback_mutex_);
  callback_ = std::move(cb);
  has_callback_.store(static_cast<bool>(callback_));
}

void EndpointState::emit(EventKind kind) {
  if (!has_callback_.load()) return;
  BusEvent event{kind, topic_, snapshot()};
  std::lock_guard lock(callback_mutex_);
  if (callback_) callback_(event);
}

void EndpointState::rejectInvalid(std::string_view why_first_time) {
  if (rejected_invalid_.fetch_add(1) == 0) {
    // why_first_time: the path of the non-finite field, or "undecodable ..." for a sample that the
    // vendor could not decode (fastdds_safe_type.hpp)
    const std::string why(why_first_time);
    logOnce(topic_, (why.rfind("undecodable", 0) == 0
                         ? "rejected an " + why
                         : "rejected a message with a non-finite value in field '" + why + "'") +
                        " (further rejections are only counted)");
  }
  emit(EventKind::kRejectedInvalid);
}

void EndpointState::matchChanged(int delta) {
  matched_.fetch_add(delta);
  if (delta > 0) {
    matched_total_.fetch_add(static_cast<std::uint64_t>(delta));
    emit(EventKind::kMatched);
  } else if (delta < 0) {
    unmatched_total_.fetch_add(static_cast<std::uint64_t>(-delta));
    emit(EventKind::kUnmatched);
  }
}

void EndpointState::deadlineMissed(std::uint64_t count) {
  if (count == 0) return;
  deadline_missed_.fetch_add(count);
  emit(EventKind::kDeadlineMissed);
}

void EndpointState::incompatibleQos(std::uint64_t count, std::string_view policy) {
  if (count == 0) return;
  if (incompatible_qos_.fetch_add(count) == 0) {
    logOnce(topic_, "incompatible QoS with a remote endpoint (policy " + std::string(policy) + ")");
  }
  emit(EventKind::kIncompatibleQos);
}

std::int64_t monotonicNowNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

TopicSpec applyOverride(const TopicSpec& spec, const QosOverride& qos) {
  TopicSpec out = spec;
  if (qos.deadline) {
    out.qos.deadline = *qos.deadline;
    out.qos.deadline_watch = DeadlineWatch::kMatched;
  }
  if (qos.deadline_watch) out.qos.deadline_watch = *qos.deadline_watch;
  if (qos.reliability) out.qos.reliability = *qos.reliability;
  if (qos.durability) out.qos.durability = *qos.durability;
  if (qos.history_depth) out.qos.history_depth = *qos.history_depth;
  if (out.qos.history_depth < 1) {
    throw BusError("stride::bus: topic '" + std::string(spec.name) + "': history depth " +
                   std::to_string(out.qos.history_depth) + " is not >= 1");
  }
  if (out.qos.deadline.count() < 0) {
    throw BusError("stride::bus: topic '" + std::string(spec.name) + "': negative deadline");
  }
  return out;
}

// ---- locally watched deadlines ---------------------------------------------------------------
namespace {

// One thread for every LocalDeadline of the process; it runs while at least one exists.
class LocalDeadlineMonitor {
 public:
  static LocalDeadlineMonitor& instance() {
    static LocalDeadlineMonitor monitor;
    return monitor;
  }

  void add(LocalDeadline* watch) {
    std::unique_lock lock(mutex_);
    watches_.push_back(watch);
    if (!thread_.joinable()) {
      if (stopping_) {  // a previous thread is still on its way out
        cv_.wait(lock, [this] { return !stopping_; });
      }
      thread_ = std::thread([this] { run(); });
    }
    cv_.notify_all();
  }

  void remove(LocalDeadline* watch) {
    std::thread finished;
    {
      std::unique_lock lock(mutex_);
      const bool on_monitor = std::this_thread::get_id() == thread_.get_id();
      // no miss of this endpoint is reported after its removal (unless an event callback on the
      // monitor thread itself deletes the endpoint: then the thread keeps running)
      if (!on_monitor) cv_.wait(lock, [this] { return !scanning_; });
      watches_.erase(std::remove(watches_.begin(), watches_.end(), watch), watches_.end());
      if (watches_.empty() && thread_.joinable() && !on_monitor) {
        stopping_ = true;
        cv_.notify_all();
        finished = std::move(thread_);
      }
    }
    if (finished.joinable()) {
      finished.join();
      std::lock_guard lock(mutex_);
      stopping_ = false;
      cv_.notify_all();
    }
  }

 private:
  void run() {
    std::unique_lock lock(mutex_);
    std::vector<std::pair<std::shared_ptr<EndpointState>, std::uint64_t>> missed;
    while (!stopping_) {
      std::int64_t tick_ns = 50'000'000;
      for (LocalDeadline* w : watches_) tick_ns = std::min(tick_ns, w->periodNs() / 4);
      tick_ns = std::max<std::int64_t>(tick_ns, 1'000'000);
      cv_.wait_for(lock, std::chrono::nanoseconds(tick_ns), [this] { return stopping_; });
      if (stopping_) break;
      // count under the lock (remove() waits for it), report without it: an event callback may
      // create or delete endpoints
      const std::int64_t now = monotonicNowNs();
      missed.clear();
      for (LocalDeadline* w : watches_) {
        if (const std::uint64_t n = w->collect(now); n > 0)
          missed.emplace_back(w->sharedState(), n);
      }
      if (missed.empty()) continue;
      scanning_ = true;
      lock.unlock();
      for (auto& [state, n] : missed) state->deadlineMissed(n);
      lock.lock();
      scanning_ = false;
      cv_.notify_all();
    }
  }

  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<LocalDeadline*> watches_;
  std::thread thread_;
  bool stopping_{false};
  bool scanning_{false};
};

}  // namespace

LocalDeadline::LocalDeadline(std::shared_ptr<EndpointState> state, std::chrono::nanoseconds period)
    : state_(std::move(state)), period_ns_(period.count()) {
  LocalDeadlineMonitor::instance().add(this);
}

LocalDeadline::~LocalDeadline() { LocalDeadlineMonitor::instance().remove(this); }

std::uint64_t LocalDeadline::collect(std::int64_t now_ns) {
  std::int64_t due = next_due_ns_.load(std::memory_order_relaxed);
  if (due == 0 || now_ns < due) return 0;
  const auto periods = static_cast<std::uint64_t>((now_ns - due) / period_ns_) + 1;
  // a renewal in between wins: then nothing was missed
  if (!next_due_ns_.compare_exchange_strong(
          due, due + static_cast<std::int64_t>(periods) * period_ns_, std::memory_order_relaxed)) {
    return 0;
  }
  return periods;
}

std::unique_ptr<LocalDeadline> splitLocalDeadline(EndpointConfig& config,
                                                  EndpointConfig& vendor_config) {
  vendor_config = config;
  if (config.topic.qos.deadline.count() <= 0 ||
      config.topic.qos.deadline_watch != DeadlineWatch::kLocal) {
    return nullptr;
  }
  vendor_config.topic.qos.deadline = std::chrono::nanoseconds(0);
  return std::make_unique<LocalDeadline>(config.state, config.topic.qos.deadline);
}

void checkTopicType(const TopicSpec& spec, msg::TypeId cpp_type, std::string_view cpp_type_name) {
  if (spec.type_id != cpp_type || spec.type_name != cpp_type_name) {
    throw BusError("stride::bus: topic-type mismatch: topic '" + std::string(spec.name) +
                   "' carries " + std::string(spec.type_name) + ", not " +
                   std::string(cpp_type_name));
  }
}

const TopicSpec& lookupTopic(std::string_view name) {
  const TopicSpec* spec = topics::find(name);
  if (spec == nullptr) {
    throw BusError("stride::bus: unknown topic '" + std::string(name) +
                   "' (not in stride/bus/topics.hpp)");
  }
  return *spec;
}

void logOnce(std::string_view topic, std::string_view what) {
  std::fprintf(stderr, "stride::bus: %.*s: %.*s\n", static_cast<int>(topic.size()), topic.data(),
               static_cast<int>(what.size()), what.data());
}

}  // namespace detail
}  // namespace stride::bus
