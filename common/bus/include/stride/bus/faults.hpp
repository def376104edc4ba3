// Link faults injected in the application: a layer on one topic's Reader or Writer that delays,
// jitters, loses (Bernoulli or in bursts, Gilbert–Elliott), duplicates and reorders samples, as
// a faulty network between two hosts would. This machine has no netem; the layer stands in for
// it and, unlike netem, keeps a lockstep run deterministic.
//
//   const auto faults = stride::bus::loadLinkFaults(argc, argv);   // fault_config.hpp
//   stride::bus::FaultyReader<msg::LocomotionPlan> plan_in(participant, topics::kLocomotionPlan,
//                                                           faults.find(topics::kLocomotionPlan.spec.name,
//                                                                       FaultSide::kReader,
//                                                                       "wbc"));
//   plan_in.advance(state.header.sim_time_ns);   // lockstep: once per tick, with the tick's sim
//   time if (plan_in.takeLatest(plan)) ...            // as a Reader
//
// Time. Every fault that holds a sample (delay, jitter, reordering) releases it at a time on one
// of two clocks, chosen per topic (FaultClock):
//  - kSim (lockstep runs): a sample is *sent* at its header.sim_time_ns, the sim time its content
//    refers to (under lockstep a service computes in zero sim time, so that is when it was sent),
//    and is *released* at the first advance(now) whose now >= sent + delay. `now` is given by the
//    service, from the sim time of the tick it is processing (the RobotState it answers). The layer
//    reads no clock and starts no thread, so what a consumer sees at each tick is a function of the
//    seed, the spec and the stamped messages only, not of the machine's load: two lockstep runs
//    with the same seed see the same faults. (This needs every sample to have arrived over the
//    wire by the tick at which it is due; the lockstep handshake makes it so.) The layer does not
//    subscribe to stride/sim_clock for `now`: the service already holds the sim time of its tick,
//    and a second topic would add a race between clock and data that determinism cannot afford.
//    (A service whose only sim time is the faulty topic itself, e.g. the MPC reading delayed
//    RobotStates, passes the sim time of stride/sim_clock, which the layer does not touch.)
//  - kWall (realtime runs): a sample is sent when it enters the layer (CLOCK_MONOTONIC: on the
//    Writer at write(), on the Reader when it arrived), and a release thread of the layer delivers
//    it when the delay has passed (to the Reader's latest slot and onData, or to the Writer). Wall
//    delays add to the real transport's; sim delays are the whole link delay (the transport takes
//    no sim time under lockstep).
//
// Randomness is counter-based: the draws of a sample are a hash of (seed, topic, index), where the
// index is the sample's header.seq on a Reader (so a sample lost before the layer does not shift
// every later fault) and the layer's own write count on a Writer. Gilbert–Elliott state steps
// once per index.
//
// Where: a Reader-side layer keeps the sender's stamps (header.seq, wall_time_ns) as the network
// would; a duplicate there is the same sample twice. A Writer-side layer sits before the bus
// stamps, so a held sample is stamped when released, and a duplicate is a second sample with its
// own seq (header.sim_time_ns is kept either way: that is what freshness tests use).
//
// After construction nothing allocates: the queue is a fixed array of `queue` slots; a sample
// arriving at a full queue is dropped and counted (dropped_overflow).
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <limits>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "stride/bus/bus.hpp"

namespace stride::bus {

enum class FaultSide : std::uint8_t { kReader, kWriter };
enum class FaultClock : std::uint8_t { kSim, kWall };
std::string_view toString(FaultSide side);
std::string_view toString(FaultClock clock);

// Two-state Gilbert–Elliott loss: each sample first steps the chain (good -> bad with p_good_bad,
// bad -> good with p_bad_good), then is lost with loss_good or loss_bad in the state it is in.
// Stationary P(bad) = p_good_bad / (p_good_bad + p_bad_good); the mean stay in bad is
// 1 / p_bad_good samples. With loss_good = 0 and loss_bad = 1 (Gilbert's model) the mean loss is
// P(bad) and the mean burst of consecutive losses is 1 / p_bad_good.
struct GilbertElliott {
  bool enabled{false};
  double p_good_bad{0.0};
  double p_bad_good{1.0};
  double loss_good{0.0};
  double loss_bad{1.0};
  [[nodiscard]] double stationaryBad() const {
    return p_good_bad + p_bad_good > 0.0 ? p_good_bad / (p_good_bad + p_bad_good) : 0.0;
  }
  [[nodiscard]] double meanLoss() const {
    const double b = stationaryBad();
    return b * loss_bad + (1.0 - b) * loss_good;
  }
};

// The faults of one topic on one side. Times in nanoseconds of the spec's clock.
struct LinkFaultSpec {
  std::string topic;  // table name, e.g. "stride/locomotion_plan"
  FaultSide side{FaultSide::kReader};
  std::string service;  // only in this service (STRIDE_SERVICE); empty: every one
  FaultClock clock{FaultClock::kSim};
  std::int64_t delay_ns{0};   // fixed one-way delay
  std::int64_t jitter_ns{0};  // each copy's delay uniform in [delay - jitter, delay + jitter], >= 0
  double loss{0.0};           // Bernoulli loss probability
  GilbertElliott burst{};     // bursty loss, on top of the Bernoulli loss
  double duplicate{0.0};      // probability that a sample is delivered twice
  double reorder{0.0};        // probability that a copy is held reorder_extra_ns longer
  std::int64_t reorder_extra_ns{10'000'000};  // so that later samples overtake it
  std::uint64_t seed{1};
  std::uint32_t queue{64};  // held samples at most (each slot holds one T)
  std::string source;       // where it was configured, for messages and summaries

  // Whether any fault is configured (a spec of zeros still counts, and holds nothing).
  [[nodiscard]] bool holds() const { return delay_ns > 0 || jitter_ns > 0 || reorder > 0.0; }
  // One line: "stride/locomotion_plan at reader (sim clock): delay 20 ms, loss 10 %, ..."
  [[nodiscard]] std::string describe() const;
};

// What the layer did. Monotonic except pending.
struct FaultCounters {
  std::uint64_t offered{};           // samples that entered the layer
  std::uint64_t delivered{};         // copies released (to the reader, or written)
  std::uint64_t dropped_loss{};      // lost to the Bernoulli loss
  std::uint64_t dropped_burst{};     // lost to the Gilbert–Elliott loss
  std::uint64_t dropped_overflow{};  // lost because every queue slot was held
  std::uint64_t duplicated{};        // extra copies made
  std::uint64_t reordered{};         // copies held back by reorder_extra_ns
  std::uint64_t out_of_order{};   // copies released after a later-sent sample (jitter, reordering)
  std::uint64_t burst_entries{};  // good -> bad transitions of the Gilbert–Elliott chain
  std::uint64_t bad_state{};      // samples that met the chain in its bad state
  std::uint64_t pending{};        // copies held now
  std::uint64_t max_pending{};
  std::int64_t delay_total_ns{};  // sum of the delays given to released copies
  std::int64_t delay_max_ns{};
  // Copies that are neither released, dropped nor held: 0 when the books balance.
  [[nodiscard]] std::int64_t imbalance() const {
    return static_cast<std::int64_t>(offered + duplicated) -
           static_cast<std::int64_t>(delivered + dropped_loss + dropped_burst + dropped_overflow +
                                     pending);
  }
};

// One JSON object of the counters, e.g. {"offered":100,"delivered":90,...}; and one with the spec.
void appendJson(std::string& out, const FaultCounters& c);
void appendJson(std::string& out, const LinkFaultSpec& spec);

// The fate of one sample: dropped, or one or two copies with their delays.
struct FaultDecision {
  enum class Drop : std::uint8_t { kNone, kLoss, kBurst };
  Drop drop{Drop::kNone};
  int copies{0};
  std::int64_t delay_ns[2]{0, 0};
  bool reordered[2]{false, false};
  bool bad_state{false};
  bool burst_entry{false};
};

// The random part of the layer, without queue or messages: decides each sample's fate from the
// spec, the seed and the sample's index. Deterministic; no allocation.
class FaultModel {
 public:
  FaultModel() = default;
  explicit FaultModel(const LinkFaultSpec& spec);
  // The fate of the sample with this index. Indices are expected to increase; the chain steps
  // once per index passed (at most 64 steps for a gap), and a non-increasing index (a restarted
  // writer) steps it once.
  FaultDecision decide(std::uint64_t index);
  // A uniform draw in [0, 1) for (index, draw): the hash the decisions use.
  [[nodiscard]] double uniform(std::uint64_t index, std::uint32_t draw) const;

 private:
  LinkFaultSpec spec_{};
  std::uint64_t key_{};
  std::uint64_t last_index_{0};
  bool bad_{false};
};

// Stable 64-bit FNV-1a of a name (topic names, service names): part of the random key.
std::uint64_t faultNameHash(std::string_view name);

// The held samples of one topic: a fixed array of slots; push decides and stores, release hands
// due copies to a callback in (release time, push order) order. Not thread-safe (the wrappers
// lock).
template <class T>
class FaultQueue {
 public:
  explicit FaultQueue(const LinkFaultSpec& spec)
      : model_(spec), slots_(spec.queue == 0 ? 1 : spec.queue) {}

  // Decides the fate of msg (sent at send_ns, with the given index) and holds its copies.
  void push(const T& msg, std::uint64_t index, std::int64_t send_ns) {
    ++counters_.offered;
    const FaultDecision d = model_.decide(index);
    counters_.bad_state += d.bad_state;
    counters_.burst_entries += d.burst_entry;
    if (d.drop == FaultDecision::Drop::kLoss) {
      ++counters_.dropped_loss;
      return;
    }
    if (d.drop == FaultDecision::Drop::kBurst) {
      ++counters_.dropped_burst;
      return;
    }
    counters_.duplicated += static_cast<std::uint64_t>(d.copies - 1);
    for (int c = 0; c < d.copies; ++c) {
      Slot* free_slot = nullptr;
      for (Slot& s : slots_) {
        if (!s.used) {
          free_slot = &s;
          break;
        }
      }
      if (!free_slot) {
        ++counters_.dropped_overflow;
        continue;
      }
      counters_.reordered += d.reordered[c];
      free_slot->msg = msg;
      free_slot->release_ns = saturatingAdd(send_ns, d.delay_ns[c]);
      free_slot->delay_ns = d.delay_ns[c];
      free_slot->index = index;
      free_slot->order = ++pushes_;
      free_slot->used = true;
      ++counters_.pending;
      counters_.max_pending = std::max(counters_.max_pending, counters_.pending);
    }
  }

  // The earliest release time held, if any.
  [[nodiscard]] std::optional<std::int64_t> nextRelease() const {
    const Slot* s = nextDue(std::numeric_limits<std::int64_t>::max());
    if (!s) return std::nullopt;
    return s->release_ns;
  }

  // Takes the next copy due at now (release_ns <= now) into out; false when none is due.
  bool pop(std::int64_t now_ns, T& out) {
    Slot* s = nextDue(now_ns);
    if (!s) return false;
    out = s->msg;
    s->used = false;
    --counters_.pending;
    ++counters_.delivered;
    counters_.delay_total_ns += s->delay_ns;
    counters_.delay_max_ns = std::max(counters_.delay_max_ns, s->delay_ns);
    if (released_any_ && s->index < max_released_index_) ++counters_.out_of_order;
    if (!released_any_ || s->index > max_released_index_) max_released_index_ = s->index;
    released_any_ = true;
    return true;
  }

  [[nodiscard]] const FaultCounters& counters() const { return counters_; }

 private:
  struct Slot {
    T msg{};
    std::int64_t release_ns{};
    std::int64_t delay_ns{};
    std::uint64_t index{};
    std::uint64_t order{};
    bool used{false};
  };

  static std::int64_t saturatingAdd(std::int64_t a, std::int64_t b) {
    if (b > 0 && a > std::numeric_limits<std::int64_t>::max() - b)
      return std::numeric_limits<std::int64_t>::max();
    return a + b;
  }

  Slot* nextDue(std::int64_t now_ns) {
    return const_cast<Slot*>(static_cast<const FaultQueue*>(this)->nextDue(now_ns));
  }
  const Slot* nextDue(std::int64_t now_ns) const {
    const Slot* best = nullptr;
    for (const Slot& s : slots_) {
      if (!s.used || s.release_ns > now_ns) continue;
      if (!best || s.release_ns < best->release_ns ||
          (s.release_ns == best->release_ns && s.order < best->order))
        best = &s;
    }
    return best;
  }

  FaultModel model_;
  std::vector<Slot> slots_;
  FaultCounters counters_{};
  std::uint64_t pushes_{0};
  std::uint64_t max_released_index_{0};
  bool released_any_{false};
};

namespace detail {
// The release thread of a wall-clock layer: sleeps until the queue's next release time (or a
// push), then calls release(now). Joined in the destructor.
class FaultReleaseThread {
 public:
  FaultReleaseThread() = default;
  FaultReleaseThread(const FaultReleaseThread&) = delete;
  FaultReleaseThread& operator=(const FaultReleaseThread&) = delete;
  ~FaultReleaseThread() { stop(); }

  // next(): the next release time (CLOCK_MONOTONIC ns) or nullopt, called under mutex;
  // release(now): called without the mutex held.
  void start(std::mutex& mutex, std::function<std::optional<std::int64_t>()> next,
             std::function<void(std::int64_t)> release);
  void wake() { cv_.notify_all(); }
  void stop();

 private:
  std::mutex* mutex_{nullptr};
  std::condition_variable cv_;
  bool stop_{false};
  std::thread thread_;
};
}  // namespace detail

// A Reader<T> with a fault layer in front of its consumer. Without a spec (nullptr) it is the
// plain Reader. With one, received samples go through a FaultQueue; under the sim clock they are
// released by advance(), under the wall clock by the layer's thread. takeLatest, waitFor and
// onData then behave as the Reader's do on the released samples (keep-last-1; onData gets each
// released copy, in release order, on the releasing thread).
template <class T>
class FaultyReader {
 public:
  FaultyReader(Participant& participant, const Topic<T>& topic, const LinkFaultSpec* spec,
               const QosOverride& qos = {})
      : inner_(participant, topic, qos) {
    if (!spec) return;
    spec_ = *spec;
    queue_.emplace(spec_);
    inner_.onData([this](const T& m) { onArrival(m); });
    if (spec_.clock == FaultClock::kWall) {
      release_thread_.start(
          mutex_, [this] { return queue_->nextRelease(); },
          [this](std::int64_t now) { release(now); });
    }
  }
  FaultyReader(const FaultyReader&) = delete;
  FaultyReader& operator=(const FaultyReader&) = delete;
  ~FaultyReader() { release_thread_.stop(); }

  [[nodiscard]] bool faulty() const { return queue_.has_value(); }
  [[nodiscard]] const LinkFaultSpec* spec() const { return queue_ ? &spec_ : nullptr; }

  // Sim clock: the consumer's current sim time; releases every held copy due by then (and later
  // arrivals due by then at once). Call it once per tick before taking. Wall clock and no spec:
  // nothing to do. Do not call it from the onData callback.
  void advance(std::int64_t now_ns) {
    if (!queue_ || spec_.clock != FaultClock::kSim) return;
    {
      std::lock_guard lock(mutex_);
      if (now_ns > now_ns_) now_ns_ = now_ns;
      now_ns = now_ns_;
    }
    release(now_ns);
  }

  bool takeLatest(T& out) {
    if (!queue_) return inner_.takeLatest(out);
    std::lock_guard lock(mutex_);
    if (!fresh_) return false;
    out = latest_;
    fresh_ = false;
    return true;
  }

  template <class Rep, class Period>
  bool waitFor(T& out, std::chrono::duration<Rep, Period> timeout) {
    if (!queue_) return inner_.waitFor(out, timeout);
    std::unique_lock lock(mutex_);
    if (!cv_.wait_for(lock, timeout, [this] { return fresh_; })) return false;
    out = latest_;
    fresh_ = false;
    return true;
  }

  // Set before samples flow (released copies before it are only in the latest slot).
  void onData(std::function<void(const T&)> cb) {
    if (!queue_) {
      inner_.onData(std::move(cb));
      return;
    }
    std::lock_guard lock(release_mutex_);
    callback_ = std::move(cb);
  }

  // The bus counters: samples the wire delivered to the layer.
  EndpointStatus status() const { return inner_.status(); }
  void onEvent(EventCallback cb) { inner_.onEvent(std::move(cb)); }
  // What the layer did (all zero without a spec).
  FaultCounters faultCounters() const {
    if (!queue_) return {};
    std::lock_guard lock(mutex_);
    return queue_->counters();
  }

 private:
  void onArrival(const T& m) {
    bool due_now = false;
    std::int64_t now = kNever;
    {
      std::lock_guard lock(mutex_);
      const std::int64_t sent =
          spec_.clock == FaultClock::kSim ? m.header.sim_time_ns : detail::monotonicNowNs();
      queue_->push(m, m.header.seq, sent);
      now = now_ns_;
      due_now = spec_.clock == FaultClock::kSim && now != kNever;
    }
    if (due_now) {
      release(now);
    } else {
      release_thread_.wake();
    }
  }

  void release(std::int64_t now_ns) {
    std::lock_guard release_lock(release_mutex_);
    for (;;) {
      {
        std::lock_guard lock(mutex_);
        if (!queue_->pop(now_ns, scratch_)) return;
        latest_ = scratch_;
        fresh_ = true;
      }
      cv_.notify_all();
      if (callback_) callback_(scratch_);
    }
  }

  static constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::min();
  LinkFaultSpec spec_{};
  std::optional<FaultQueue<T>> queue_;
  mutable std::mutex mutex_;  // queue_, latest_, fresh_, now_ns_
  std::condition_variable cv_;
  std::int64_t now_ns_{kNever};
  T latest_{};
  bool fresh_{false};
  std::mutex release_mutex_;  // one releaser at a time: scratch_, callback_
  T scratch_{};
  std::function<void(const T&)> callback_;
  detail::FaultReleaseThread release_thread_;  // stopped in the destructor's body
  Reader<T> inner_;  // last: destroyed first, so no delivery reaches the members after them
};

// A Writer<T> with a fault layer before the bus. Without a spec it is the plain Writer. With one,
// write() hands the sample to a FaultQueue; copies are written to the bus when due: under the sim
// clock at once when due by the sample's own stamp, else by a later write() or advance(); under
// the wall clock by the layer's thread. write() returns false only for a non-finite sample (which
// the bus rejects and counts as always); a sample the link loses was still "sent".
template <class T>
class FaultyWriter {
 public:
  FaultyWriter(Participant& participant, const Topic<T>& topic, const LinkFaultSpec* spec,
               const QosOverride& qos = {})
      : inner_(participant, topic, qos) {
    if (!spec) return;
    spec_ = *spec;
    queue_.emplace(spec_);
    if (spec_.clock == FaultClock::kWall) {
      release_thread_.start(
          mutex_, [this] { return queue_->nextRelease(); },
          [this](std::int64_t now) { release(now); });
    }
  }
  FaultyWriter(const FaultyWriter&) = delete;
  FaultyWriter& operator=(const FaultyWriter&) = delete;
  ~FaultyWriter() { release_thread_.stop(); }

  [[nodiscard]] bool faulty() const { return queue_.has_value(); }
  [[nodiscard]] const LinkFaultSpec* spec() const { return queue_ ? &spec_ : nullptr; }

  bool write(const T& msg) {
    if (!queue_ || !msg::isFinite(msg)) return inner_.write(msg);
    std::int64_t now = 0;
    {
      std::lock_guard lock(mutex_);
      if (spec_.clock == FaultClock::kSim) {
        queue_->push(msg, ++writes_, msg.header.sim_time_ns);
        if (msg.header.sim_time_ns > now_ns_) now_ns_ = msg.header.sim_time_ns;
        now = now_ns_;
      } else {
        queue_->push(msg, ++writes_, detail::monotonicNowNs());
      }
    }
    if (spec_.clock == FaultClock::kSim) {
      release(now);
    } else {
      release_thread_.wake();
    }
    return true;
  }

  // Sim clock: the writer's current sim time; writes every held copy due by then. Call it once
  // per tick (a held plan is due between two plans). Wall clock and no spec: nothing to do.
  void advance(std::int64_t now_ns) {
    if (!queue_ || spec_.clock != FaultClock::kSim) return;
    {
      std::lock_guard lock(mutex_);
      if (now_ns > now_ns_) now_ns_ = now_ns;
      now_ns = now_ns_;
    }
    release(now_ns);
  }

  std::uint64_t lastSeq() const { return inner_.lastSeq(); }
  EndpointStatus status() const { return inner_.status(); }
  void onEvent(EventCallback cb) { inner_.onEvent(std::move(cb)); }
  const TopicSpec& topic() const { return inner_.topic(); }
  FaultCounters faultCounters() const {
    if (!queue_) return {};
    std::lock_guard lock(mutex_);
    return queue_->counters();
  }

 private:
  void release(std::int64_t now_ns) {
    std::lock_guard release_lock(release_mutex_);
    for (;;) {
      {
        std::lock_guard lock(mutex_);
        if (!queue_->pop(now_ns, scratch_)) return;
      }
      (void)inner_.write(scratch_);  // one releaser at a time: the Writer's single writing thread
    }
  }

  Writer<T> inner_;
  LinkFaultSpec spec_{};
  std::optional<FaultQueue<T>> queue_;
  mutable std::mutex mutex_;  // queue_, now_ns_, writes_
  std::int64_t now_ns_{std::numeric_limits<std::int64_t>::min()};
  std::uint64_t writes_{0};
  std::mutex release_mutex_;
  T scratch_{};
  detail::FaultReleaseThread release_thread_;
};

}  // namespace stride::bus
