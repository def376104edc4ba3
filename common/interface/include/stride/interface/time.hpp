// Time in stride's protocol: one unit and two clocks.
//
// Every timestamp that crosses a process boundary is an integer count of nanoseconds (the IDL's
// *_ns fields). Sim time is the plant's clock: it advances only when the plant steps, so in
// lockstep it pauses while any participant is busy. Wall time is CLOCK_MONOTONIC of the local
// host. Rates, staleness and timestamps of a service run on sim time in lockstep and on wall time
// in realtime (TimeMode); which one applies is announced by the plant's SimClock.
#pragma once

#include <chrono>
#include <cmath>
#include <cstdint>

namespace stride::interface {

/// Nanoseconds of sim time (or wall time, where named so).
using TimeNs = std::int64_t;

inline constexpr TimeNs kNsPerSecond = 1'000'000'000;

[[nodiscard]] constexpr double toSeconds(TimeNs ns) { return static_cast<double>(ns) * 1e-9; }
/// Seconds to nanoseconds, rounded to the nearest (so that 0.38 s is exactly 380 000 000 ns).
[[nodiscard]] inline TimeNs toNanoseconds(double seconds) {
  return static_cast<TimeNs>(std::llround(seconds * 1e9));
}

/// CLOCK_MONOTONIC in nanoseconds (the IDL's wall_time_ns).
[[nodiscard]] inline TimeNs wallNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/// How a run is paced (the plant's SimClock.lockstep).
enum class TimeMode : std::uint8_t {
  kUnknown,   // no SimClock seen yet
  kLockstep,  // sim time, gated by the plant's handshake; deterministic
  kRealtime,  // wall time; the plant steps at its own pace
};

/// A fixed-rate schedule on one clock: due(t) is true once per period, at the first t at or past
/// each multiple of the period after the first call. In lockstep the period is counted in sim
/// time, so a rate of 50 Hz is every 20 ms of sim time whatever the real-time factor.
class PeriodicSchedule {
 public:
  explicit PeriodicSchedule(TimeNs period_ns = 0) : period_ns_(period_ns) {}
  void setPeriod(TimeNs period_ns) { period_ns_ = period_ns; }
  [[nodiscard]] TimeNs period() const { return period_ns_; }
  /// True when t has reached the next due time; then the next one is one period later (or, after
  /// a gap of more than a period, one period after t: a backlog is not caught up).
  [[nodiscard]] bool due(TimeNs t) {
    if (!started_) {
      started_ = true;
      next_ = t + period_ns_;
      return true;
    }
    if (t < next_) return false;
    next_ += period_ns_;
    if (next_ <= t) next_ = t + period_ns_;
    return true;
  }
  /// The next due time (valid after the first due()).
  [[nodiscard]] TimeNs next() const { return next_; }
  void reset() { started_ = false; }

 private:
  TimeNs period_ns_{0};
  TimeNs next_{0};
  bool started_{false};
};

}  // namespace stride::interface
