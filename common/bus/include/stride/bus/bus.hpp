// stride::bus: one vendor-neutral publish/subscribe API over Fast DDS, Cyclone DDS and an
// in-process transport.
//
//   auto participant = stride::bus::makeParticipant(
//       {.vendor = stride::bus::vendorFromArgs(argc, argv), .domain_id = 0, .name = "plant"});
//   stride::bus::Writer<stride::msg::RobotState> out(*participant,
//   stride::bus::topics::kRobotState); out.write(state);                  // stamps header.seq and
//   header.wall_time_ns stride::bus::Reader<stride::msg::JointCommand> in(*participant,
//   stride::bus::topics::kJointCommand); stride::msg::JointCommand cmd; if (in.takeLatest(cmd)) {
//   ... }    // the newest sample not taken yet
//
// Set-up errors (unknown vendor, bad domain id, bad profile file, topic-type mismatch) throw
// BusError with a one-line message naming the culprit. In the hot path nothing throws: a message
// with NaN or inf is rejected at the boundary (on write and on read) and counted in status().
// No controller code includes a DDS header: the vendors live behind detail::*Backend.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "stride/bus/security.hpp"
#include "stride/bus/topics.hpp"
#include "stride/msg/messages.hpp"

namespace stride::bus {

// Every set-up error of the bus; what() is one line naming the culprit.
class BusError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Vendor : std::uint8_t { kFast, kCyclone, kInproc };

// "fast", "cyclone", "inproc".
std::string_view toString(Vendor vendor);
// Parses "fast" | "cyclone" | "inproc" (also "fastdds", "cyclonedds"); throws BusError otherwise.
Vendor parseVendor(std::string_view text);
// --dds X or --dds=X from argv, else $STRIDE_DDS, else fast. Throws BusError for an unknown name.
Vendor vendorFromArgs(int argc, const char* const* argv);
inline Vendor vendorFromArgs(int argc, char** argv) {
  return vendorFromArgs(argc, const_cast<const char* const*>(argv));
}
// --domain N or --domain=N from argv, else $STRIDE_DOMAIN, else fallback. Throws BusError when the
// value is not an integer in [0, kMaxDomainId].
int domainFromArgs(int argc, const char* const* argv, int fallback = 0);
inline int domainFromArgs(int argc, char** argv, int fallback = 0) {
  return domainFromArgs(argc, const_cast<const char* const*>(argv), fallback);
}

// Fast DDS maps domains to UDP ports 7400 + 250 d; above 232 the ports overflow.
inline constexpr int kMaxDomainId = 232;

struct ParticipantOptions {
  Vendor vendor{Vendor::kFast};
  int domain_id{0};
  std::string name{"stride"};
  // Vendor profile: a Fast DDS XML file (participant profile "stride_participant") or a Cyclone
  // DDS XML file. Empty: $STRIDE_FASTDDS_PROFILE / $STRIDE_CYCLONEDDS_PROFILE, else
  // $CYCLONEDDS_URI (Cyclone only), else deploy/profiles/*_loopback.xml (no packet leaves the
  // host).
  std::string profile_file{};
  // DDS Security (stride/bus/security.hpp): the identity's files. Empty: $STRIDE_SECURITY_DIR with
  // the identity $STRIDE_SECURITY_IDENTITY, else $STRIDE_SERVICE; an open domain when that
  // variable is unset. Fast DDS and Cyclone DDS only (the in-process bus has no wire).
  std::optional<SecurityFiles> security{};
};

// Per-endpoint overrides of the topic table's QoS. Only tests use them (e.g. an incompatible
// deadline); services take the table as it is.
struct QosOverride {
  // an overridden deadline is a DDS (matched) one unless deadline_watch says otherwise
  std::optional<std::chrono::nanoseconds> deadline{};
  std::optional<DeadlineWatch> deadline_watch{};
  std::optional<Reliability> reliability{};
  std::optional<Durability> durability{};
  std::optional<std::int32_t> history_depth{};
};

// Counters of one Writer or Reader. All monotonic except matched.
struct EndpointStatus {
  std::uint64_t samples{};           // written (Writer) or accepted (Reader)
  std::uint64_t rejected_invalid{};  // messages with NaN/inf dropped at the bus boundary
  std::uint64_t write_failures{};    // vendor write calls that failed (Writer)
  std::uint64_t
      deadline_missed{};  // offered (Writer) or requested (Reader) deadline periods missed
  std::uint64_t incompatible_qos{};  // remote endpoints that could not match because of QoS
  std::int64_t matched{};            // remote endpoints matched now
  std::uint64_t matched_total{};     // match events so far
  std::uint64_t unmatched_total{};   // unmatch events so far
};

enum class EventKind : std::uint8_t {
  kMatched,
  kUnmatched,
  kDeadlineMissed,
  kIncompatibleQos,
  kRejectedInvalid
};
std::string_view toString(EventKind kind);

struct BusEvent {
  EventKind kind{};
  std::string_view topic;  // topic name
  EndpointStatus status;   // the counters right after the event
};
using EventCallback = std::function<void(const BusEvent&)>;

namespace detail {

// Type-erased operations on a stride::msg type, for the in-process backend.
struct TypeOps {
  msg::TypeId id{};
  std::string_view name;
  std::size_t size{};
  void* (*create)(){};
  void (*destroy)(void*){};
  void (*copy)(void* dst, const void* src){};
  void (*stamp)(void* msg, std::uint64_t seq, std::int64_t wall_time_ns){};
};

template <class T>
const TypeOps& typeOps() {
  static const TypeOps ops{
      msg::TypeInfo<T>::kId,
      msg::TypeInfo<T>::kName,
      sizeof(T),
      []() -> void* { return new T{}; },
      [](void* p) { delete static_cast<T*>(p); },
      [](void* dst, const void* src) { *static_cast<T*>(dst) = *static_cast<const T*>(src); },
      [](void* m, std::uint64_t seq, std::int64_t wall) {
        static_cast<T*>(m)->header.seq = seq;
        static_cast<T*>(m)->header.wall_time_ns = wall;
      }};
  return ops;
}

// Counters and the event callback of one endpoint; the backends report into it.
class EndpointState {
 public:
  explicit EndpointState(std::string_view topic) : topic_(topic) {}

  EndpointStatus snapshot() const;
  void setCallback(EventCallback cb);

  void countSample() { samples_.fetch_add(1, std::memory_order_relaxed); }
  void countWriteFailure() { write_failures_.fetch_add(1, std::memory_order_relaxed); }
  // hot path: no allocation unless an event callback is set
  void rejectInvalid(std::string_view why_first_time);
  void matchChanged(int delta);
  void deadlineMissed(std::uint64_t count);
  void incompatibleQos(std::uint64_t count, std::string_view policy);

 private:
  void emit(EventKind kind);

  std::string_view topic_;
  std::atomic<std::uint64_t> samples_{0}, rejected_invalid_{0}, write_failures_{0},
      deadline_missed_{0}, incompatible_qos_{0}, matched_total_{0}, unmatched_total_{0};
  std::atomic<std::int64_t> matched_{0};
  mutable std::mutex callback_mutex_;
  EventCallback callback_;
  std::atomic<bool> has_callback_{false};
};

struct EndpointConfig {
  TopicSpec topic;  // with the overrides applied
  const TypeOps* ops{};
  std::shared_ptr<EndpointState> state;
};

// A deadline that stride::bus watches itself (DeadlineWatch::kLocal). renew() is the whole cost
// in the hot path (one relaxed atomic exchange); a process-wide monitor thread, running while any
// watch exists and waking every quarter of the shortest period (at least 1 ms), counts the
// periods that passed without a renewal into the endpoint's deadline_missed (and a late renewal
// counts those the monitor has not). The clock starts at
// the first renewal (the first write or the first accepted sample), as the vendors' do.
class LocalDeadline {
 public:
  LocalDeadline(std::shared_ptr<EndpointState> state, std::chrono::nanoseconds period);
  ~LocalDeadline();
  LocalDeadline(const LocalDeadline&) = delete;
  LocalDeadline& operator=(const LocalDeadline&) = delete;

  // A renewal after the due time counts the periods the monitor has not counted yet, so a miss
  // is never lost to a monitor thread that did not run between the due time and the renewal.
  void renew(std::int64_t now_ns) {
    const std::int64_t due = next_due_ns_.exchange(now_ns + period_ns_, std::memory_order_relaxed);
    if (due != 0 && now_ns >= due) {
      state_->deadlineMissed(static_cast<std::uint64_t>((now_ns - due) / period_ns_) + 1);
    }
  }
  // Periods missed by now_ns (0 when none), advancing the clock past them; monitor thread only.
  std::uint64_t collect(std::int64_t now_ns);
  std::int64_t periodNs() const { return period_ns_; }
  const std::shared_ptr<EndpointState>& sharedState() const { return state_; }

 private:
  std::shared_ptr<EndpointState> state_;
  std::int64_t period_ns_;
  std::atomic<std::int64_t> next_due_ns_{0};  // 0: not started
};

// The configuration a backend gets: a locally watched deadline is not handed to the vendor.
// Returns nullptr, or the watch the endpoint must renew.
std::unique_ptr<LocalDeadline> splitLocalDeadline(EndpointConfig& config,
                                                  EndpointConfig& vendor_config);

class WriterBackend {
 public:
  virtual ~WriterBackend() = default;
  // Converts and sends plain (a stride::msg type of the endpoint), with the header stamps set.
  virtual bool write(const void* plain, std::uint64_t seq, std::int64_t wall_time_ns) = 0;
};

// What a backend hands received, converted samples to (a Reader<T>).
class ReaderSink {
 public:
  virtual ~ReaderSink() = default;
  virtual void deliver(const void* plain) = 0;
};

class ReaderBackend {
 public:
  virtual ~ReaderBackend() = default;
};

std::int64_t monotonicNowNs();
TopicSpec applyOverride(const TopicSpec& spec, const QosOverride& qos);
// Throws BusError when the C++ type of an endpoint does not match the topic's type.
void checkTopicType(const TopicSpec& spec, msg::TypeId cpp_type, std::string_view cpp_type_name);
// The table entry of a topic name; throws BusError for an unknown name.
const TopicSpec& lookupTopic(std::string_view name);
// Logs one line to stderr: "stride::bus: <topic>: <what>".
void logOnce(std::string_view topic, std::string_view what);

}  // namespace detail

// An endpoint of another participant, as discovery reports it (for stride-topic list).
struct DiscoveredEndpoint {
  std::string topic;
  std::string type;
  bool is_writer{false};
};

// A connection to one DDS domain (or the in-process bus) through one vendor.
class Participant {
 public:
  virtual ~Participant() = default;
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  Vendor vendor() const { return vendor_; }
  int domainId() const { return domain_id_; }
  const std::string& name() const { return name_; }
  // The DDS Security identity this participant authenticated with ("plant"); empty on an open
  // domain.
  const std::string& securityIdentity() const { return security_identity_; }

  // The readers and writers of other participants on this domain that discovery has reported so
  // far, whatever their topic or type (also ones outside the table). Not for the hot path.
  virtual std::vector<DiscoveredEndpoint> discoveredEndpoints() = 0;

  // Used by Writer<T> and Reader<T>; these throw BusError when the vendor refuses the endpoint.
  virtual std::unique_ptr<detail::WriterBackend> createWriter(
      const detail::EndpointConfig& config) = 0;
  virtual std::unique_ptr<detail::ReaderBackend> createReader(const detail::EndpointConfig& config,
                                                              detail::ReaderSink& sink) = 0;

 protected:
  Participant(Vendor vendor, int domain_id, std::string name)
      : vendor_(vendor), domain_id_(domain_id), name_(std::move(name)) {}
  void setSecurityIdentity(std::string identity) { security_identity_ = std::move(identity); }

 private:
  Vendor vendor_;
  int domain_id_;
  std::string name_;
  std::string security_identity_;
};

// Opens a participant; throws BusError for a domain id outside [0, kMaxDomainId], an unreadable or
// invalid profile file, missing or invalid security files (checkSecurityFiles), or a vendor that
// fails to start.
std::unique_ptr<Participant> makeParticipant(const ParticipantOptions& options);

// Publishes T on one topic. Destroying the Writer deletes the DDS writer (remote readers unmatch).
template <class T>
class Writer {
 public:
  Writer(Participant& participant, const Topic<T>& topic, const QosOverride& qos = {})
      : Writer(participant, topic.spec, qos, 0) {}
  // Looks the topic up in the table by name; throws BusError when it is unknown or carries
  // another type than T.
  Writer(Participant& participant, std::string_view topic_name, const QosOverride& qos = {})
      : Writer(participant, detail::lookupTopic(topic_name), qos, 0) {}

  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Sends msg with header.seq (1, 2, ...) and header.wall_time_ns set by the bus; the caller sets
  // header.sim_time_ns and header.source_id. Returns false, and counts, when msg holds NaN/inf
  // (nothing is sent) or the vendor fails. Thread-compatible: one thread writes at a time.
  bool write(const T& msg) {
    if (!msg::isFinite(msg)) {
      state_->rejectInvalid(state_->snapshot().rejected_invalid == 0 ? msg::nonFiniteField(msg)
                                                                     : std::string());
      return false;
    }
    const std::int64_t now = detail::monotonicNowNs();
    const bool ok = backend_->write(&msg, seq_ + 1, now);
    if (ok) {
      ++seq_;
      state_->countSample();
      if (local_deadline_) local_deadline_->renew(now);
    } else {
      state_->countWriteFailure();
    }
    return ok;
  }

  std::uint64_t lastSeq() const { return seq_; }
  EndpointStatus status() const { return state_->snapshot(); }
  // Called on a middleware thread for matched/unmatched, deadline-missed, incompatible-QoS and
  // rejected-message events.
  void onEvent(EventCallback cb) { state_->setCallback(std::move(cb)); }
  const TopicSpec& topic() const { return config_.topic; }

 private:
  Writer(Participant& participant, const TopicSpec& spec, const QosOverride& qos, int) {
    detail::checkTopicType(spec, msg::TypeInfo<T>::kId, msg::TypeInfo<T>::kName);
    config_.topic = detail::applyOverride(spec, qos);
    config_.ops = &detail::typeOps<T>();
    config_.state = std::make_shared<detail::EndpointState>(config_.topic.name);
    state_ = config_.state;
    detail::EndpointConfig vendor_config;
    local_deadline_ = detail::splitLocalDeadline(config_, vendor_config);
    backend_ = participant.createWriter(vendor_config);
  }

  detail::EndpointConfig config_;
  std::shared_ptr<detail::EndpointState> state_;
  std::uint64_t seq_{0};
  std::unique_ptr<detail::LocalDeadline> local_deadline_;
  std::unique_ptr<detail::WriterBackend> backend_;
};

// Subscribes to T on one topic. Every received sample passes the finite check, becomes the latest
// sample (keep-last-1 for takeLatest/waitFor) and is handed to the onData callback.
template <class T>
class Reader final : private detail::ReaderSink {
 public:
  Reader(Participant& participant, const Topic<T>& topic, const QosOverride& qos = {})
      : Reader(participant, topic.spec, qos, 0) {}
  Reader(Participant& participant, std::string_view topic_name, const QosOverride& qos = {})
      : Reader(participant, detail::lookupTopic(topic_name), qos, 0) {}

  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  ~Reader() override { backend_.reset(); }  // stop deliveries before the members go

  // Copies the newest sample not taken yet into out; false (out untouched) when there is none.
  bool takeLatest(T& out) {
    std::lock_guard lock(mutex_);
    if (!fresh_) return false;
    out = latest_;
    fresh_ = false;
    return true;
  }

  // Like takeLatest, but waits up to timeout for a sample to arrive.
  template <class Rep, class Period>
  bool waitFor(T& out, std::chrono::duration<Rep, Period> timeout) {
    std::unique_lock lock(mutex_);
    if (!cv_.wait_for(lock, timeout, [this] { return fresh_; })) return false;
    out = latest_;
    fresh_ = false;
    return true;
  }

  // Called on the middleware thread (for inproc: the writer's thread) for every accepted sample.
  // Samples accepted before the first onData call (e.g. a transient-local history that arrives
  // while the Reader is being constructed) are kept, the newest history_depth of them, and
  // replayed to the callback in this call, in the caller's thread, so none is missed.
  // The callback may run until the Reader is destroyed: whatever it uses must outlive the Reader
  // (declare it before the Reader), or detach first with onData(nullptr), which returns only
  // after a callback in progress has finished.
  void onData(std::function<void(const T&)> cb) {
    std::lock_guard lock(callback_mutex_);
    callback_ = std::move(cb);
    if (callback_set_) return;
    callback_set_ = true;
    const std::size_t n = backlog_.size();
    for (std::size_t k = 0; callback_ && k < backlog_count_; ++k) {
      callback_(backlog_[(backlog_next_ + n - backlog_count_ + k) % n]);
    }
    backlog_count_ = 0;
    backlog_ = {};  // not needed any more
  }

  EndpointStatus status() const { return state_->snapshot(); }
  void onEvent(EventCallback cb) { state_->setCallback(std::move(cb)); }
  const TopicSpec& topic() const { return config_.topic; }

 private:
  Reader(Participant& participant, const TopicSpec& spec, const QosOverride& qos, int) {
    detail::checkTopicType(spec, msg::TypeInfo<T>::kId, msg::TypeInfo<T>::kName);
    config_.topic = detail::applyOverride(spec, qos);
    config_.ops = &detail::typeOps<T>();
    config_.state = std::make_shared<detail::EndpointState>(config_.topic.name);
    state_ = config_.state;
    backlog_.resize(static_cast<std::size_t>(config_.topic.qos.history_depth));
    detail::EndpointConfig vendor_config;
    local_deadline_ = detail::splitLocalDeadline(config_, vendor_config);
    backend_ = participant.createReader(vendor_config, *this);
  }

  void deliver(const void* plain) override {
    const T& sample = *static_cast<const T*>(plain);
    if (!msg::isFinite(sample)) {
      state_->rejectInvalid(state_->snapshot().rejected_invalid == 0 ? msg::nonFiniteField(sample)
                                                                     : std::string());
      return;
    }
    {
      std::lock_guard lock(mutex_);
      latest_ = sample;
      fresh_ = true;
    }
    state_->countSample();
    if (local_deadline_) local_deadline_->renew(detail::monotonicNowNs());
    cv_.notify_all();
    std::lock_guard lock(callback_mutex_);
    if (callback_) {
      callback_(sample);
    } else if (!callback_set_) {  // keep it for onData (ring of the newest history_depth)
      backlog_[backlog_next_] = sample;
      backlog_next_ = (backlog_next_ + 1) % backlog_.size();
      backlog_count_ = std::min(backlog_count_ + 1, backlog_.size());
    }
  }

  detail::EndpointConfig config_;
  std::shared_ptr<detail::EndpointState> state_;
  std::mutex mutex_;
  std::condition_variable cv_;
  T latest_{};
  bool fresh_{false};
  std::recursive_mutex callback_mutex_;  // recursive: an inproc callback may write to its topic
  std::function<void(const T&)> callback_;
  bool callback_set_{false};
  std::vector<T> backlog_;  // samples accepted before onData was set
  std::size_t backlog_next_{0}, backlog_count_{0};
  std::unique_ptr<detail::LocalDeadline> local_deadline_;  // outlives the backend's deliveries
  std::unique_ptr<detail::ReaderBackend> backend_;         // last: destroyed first
};

}  // namespace stride::bus
