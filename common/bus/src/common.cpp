// Vendor-neutral parts of the bus: argument parsing, counters, topic checks.
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>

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
  if (qos.deadline) out.qos.deadline = *qos.deadline;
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
