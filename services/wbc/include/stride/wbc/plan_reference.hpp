// Turns the planner's time-indexed LocomotionPlan into a TscReference at the current sim time.
//
// The knots are linearly interpolated at t (p_c, ṗ_c, Θ, Θ̇, the planned wrench); the feed-forward
// accelerations are the knot-to-knot differences of ṗ_c and Θ̇. The contact state is that of the
// knot interval containing t. In single support the swing foot follows a SwingTrajectory from where
// it was when its swing began to the plan's next foothold for that foot, arriving at its touchdown
// time.
#pragma once

#include <cstdint>

#include "stride/msg/messages.hpp"
#include "stride/wbc/swing_trajectory.hpp"
#include "stride/wbc/tsc.hpp"

namespace stride::wbc {

enum class PlanStatus : std::uint8_t {
  kOk,
  kEmpty,    // knot_count == 0 or knot_dt ≤ 0
  kExpired,  // t lies after the plan's horizon
  kFlight,   // a flight phase: not something the TSC tracks
};
[[nodiscard]] const char* toString(PlanStatus status);

/// Sim time (ns) at which the plan stops covering: horizon_start + knot_count · knot_dt.
[[nodiscard]] std::int64_t planHorizonEnd(const msg::LocomotionPlan& plan);

/// Mutable state of the plan evaluation: where the current swing started.
class PlanTracker {
 public:
  /// Evaluates `plan` at sim time t_ns. Reads the current foot placements from `ws` (after
  /// TaskSpaceController::updateState) to start a swing. `ref` is written only when kOk.
  [[nodiscard]] PlanStatus evaluate(const msg::LocomotionPlan& plan, std::int64_t t_ns,
                                    const TscWorkspace& ws, double swing_height, TscReference& ref);

  /// Forgets the current swing (e.g. when the controller falls back to standing).
  void reset() { swing_foot_ = -1; }

  [[nodiscard]] const SwingTrajectory& swing() const { return swing_; }

 private:
  int swing_foot_{-1};
  SwingTrajectory swing_{};
};

/// Maps the message's contact mode; false for CONTACT_FLIGHT.
[[nodiscard]] bool toContactState(msg::ContactMode mode, ContactState& out);

}  // namespace stride::wbc
