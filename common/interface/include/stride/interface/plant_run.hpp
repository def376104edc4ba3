// A restarted plant, seen from a service that reads its RobotStates (docs/reliability.md "The
// plant killed"): the new plant starts its scenario again at tick 0, so its states come with ticks
// below the last one the service held. A service that keeps its old node would ignore them (the
// MPC drops states older than the one it holds) or mix two runs (the gait's times, the plans, the
// warm start). PlantRunWatch tells such a new run from a re-sent or rogue old state: the tick went
// back *and* no RobotState came for at least `silence_s` of wall time before it (a plant restart
// takes longer: the launcher's back-off, the URDF, DDS discovery). A state with an old tick while
// states still flow is not a new run and does not move the mark. Allocation-free, no I/O.
#pragma once

#include <cstdint>

namespace stride::interface {

class PlantRunWatch {
 public:
  explicit PlantRunWatch(double silence_s = 0.5)
      : silence_ns_(static_cast<std::int64_t>(silence_s * 1e9)) {}

  /// Call with every RobotState taken (its tick, the wall time it was taken at). True when it
  /// starts a new plant run: the caller then starts over (a fresh node).
  bool newRun(std::uint64_t tick, std::int64_t now_wall_ns) {
    const std::int64_t silence = have_ ? now_wall_ns - last_wall_ns_ : 0;
    const bool fresh = have_ && tick < last_tick_ && silence >= silence_ns_;
    if (fresh) {
      previous_tick_ = last_tick_;
      silence_s_ = static_cast<double>(silence) * 1e-9;
      ++runs_;
    }
    if (!have_ || tick >= last_tick_ || fresh) last_tick_ = tick;
    last_wall_ns_ = now_wall_ns;
    have_ = true;
    return fresh;
  }
  /// The last tick of the previous run and the silence before the new one (after newRun true).
  [[nodiscard]] std::uint64_t previousTick() const { return previous_tick_; }
  [[nodiscard]] double silenceS() const { return silence_s_; }
  /// New runs seen so far.
  [[nodiscard]] std::uint64_t newRuns() const { return runs_; }

 private:
  std::int64_t silence_ns_;
  bool have_{false};
  std::uint64_t last_tick_{0}, previous_tick_{0}, runs_{0};
  std::int64_t last_wall_ns_{0};
  double silence_s_{0.0};
};

}  // namespace stride::interface
