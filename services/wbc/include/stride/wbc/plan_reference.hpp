// The whole-body controller's references from a planner's Plan and the gait state (the paper's
// Sec. III-I: "The torso pose, footstep location and contact wrench produced by the MPC are
// tracked").
//
// - Contact: from the gait state machine (stance, swing and the wrench cone follow the events,
//   never the plan's knots).
// - Torso: CoM and torso orientation from the plan's knots at the current sim time (linear
//   interpolation; feed-forward p̈_c and ω̇ from knot-to-knot differences).
// - Wrench u^d: zero-order hold of the knot whose interval contains t, contact-consistent: when
//   the knot there was planned for the other foot (an early or late touchdown), the nearest knot
//   planned for the foot actually in stance (Plan::knotAt(t, stance)). A foot in the air is never
//   given a wrench.
// - Swing: a SwingTrajectory from the foot's pose at lift-off to the plan's foothold for that foot
//   at the gait's scheduled touchdown, re-planned smoothly when δc moves it; after the scheduled
//   touchdown it keeps descending until the gait declares the touchdown.
#pragma once

#include <cstdint>

#include "stride/interface/gait.hpp"
#include "stride/interface/plan.hpp"
#include "stride/wbc/swing_trajectory.hpp"
#include "stride/wbc/tsc.hpp"

namespace stride::wbc {

enum class PlanStatus : std::uint8_t {
  kOk,
  kEmpty,    // no knots
  kExpired,  // t lies after the plan's horizon
};
[[nodiscard]] const char* toString(PlanStatus status);

/// Mutable state of the tracking: the current swing.
class PlanTracker {
 public:
  /// The single-support references at sim time t (the gait must be walking). Reads the feet's
  /// placements from `ws` (after TaskSpaceController::updateState) to start a swing. `ref` is
  /// written only when kOk.
  [[nodiscard]] PlanStatus evaluate(const interface::Plan& plan, const interface::GaitState& gait,
                                    interface::TimeNs t, const TscWorkspace& ws,
                                    const SwingShape& shape, TscReference& ref);

  /// Forgets the current swing (e.g. when the controller stands).
  void reset();

  [[nodiscard]] const SwingTrajectory& swing() const { return swing_; }
  [[nodiscard]] int swingFoot() const { return swing_foot_; }
  /// The foothold the current swing aims at (for the gait's touchdown record).
  [[nodiscard]] Eigen::Vector3d swingTarget() const { return swing_.target().position; }

 private:
  int swing_foot_{-1};
  interface::TimeNs swing_stance_start_ {
    0
  };  // the stance whose swing this is
  SwingTrajectory swing_{};
};

/// The foot's pitch about its lateral axis and its yaw, from its rotation (R = R_z(ψ) R_y(θ) R_x).
void footPitchYaw(const Eigen::Matrix3d& R, double& pitch, double& yaw);

}  // namespace stride::wbc
