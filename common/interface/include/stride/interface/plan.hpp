// A planner's output as the whole-body controller tracks it (msg::LocomotionPlan <-> Plan).
//
// The MPC and the baseline planners (WMG, H-LIP) all produce this: a single-rigid-body horizon of
// knots at horizon_start + k·knot_dt, each with the aSRBM state [p_c, ṗ_c, Θ, Θ̇, c] (the paper's
// eq. (nonlin_dyn)) and the stance wrench u = [F, m] held from that knot to the next, plus the
// footholds of the coming touchdowns. Everything is in the world frame W.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "stride/interface/time.hpp"
#include "stride/msg/messages.hpp"

namespace stride::interface {

inline constexpr int kMaxKnots = 32;       // LocomotionPlan::knots
inline constexpr int kMaxFootsteps = 2;    // LocomotionPlan::next_footsteps
inline constexpr int kDoubleSupport = -1;  // "stance foot" of a double-support knot

using Vec3 = Eigen::Vector3d;

struct PlanKnot {
  Vec3 com_position{Vec3::Zero()};   // p_c
  Vec3 com_velocity{Vec3::Zero()};   // ṗ_c
  Vec3 rpy{Vec3::Zero()};            // Θ, Z-Y-X roll-pitch-yaw of the torso
  Vec3 rpy_rate{Vec3::Zero()};       // Θ̇
  Vec3 foot_position{Vec3::Zero()};  // c, the stance foot
  Vec3 force{Vec3::Zero()};          // F, on the robot
  Vec3 moment{Vec3::Zero()};         // m, about c
  int stance_foot{0};                // 0 right, 1 left, kDoubleSupport
};

struct Footstep {
  int foot{0};                  // 0 right, 1 left
  Vec3 position{Vec3::Zero()};  // foothold in W
  double yaw{0.0};              // heading of the foot
  Vec3 normal{Vec3::UnitZ()};   // terrain normal at the foothold
  TimeNs touchdown{0};          // scheduled touchdown
  TimeNs liftoff{0};            // lift-off of this foot before the step
};

enum class SolveStatus : std::uint8_t {
  kSolved,
  kMaxIterations,
  kPrimalInfeasible,
  kDualInfeasible,
  kNumericalError,
  kInvalidInput,
  kNotRun,  // no solve behind this plan (e.g. a shifted previous plan)
};

struct SolveStats {
  SolveStatus status{SolveStatus::kNotRun};
  int iterations{0};
  double solve_time_us{0.0};
  double total_time_us{0.0};
  double objective{0.0};
  double primal_residual{0.0};
  double dual_residual{0.0};
};

struct Plan {
  // provenance
  std::uint64_t observation_seq{0};        // RobotState.header.seq it was solved from
  std::uint64_t observation_tick{0};       // RobotState.tick
  TimeNs observation_time{0};              // its sim time
  std::uint64_t next_observation_tick{0};  // lockstep: the tick of the next plan (0: none)
  // the horizon
  TimeNs horizon_start{0};  // sim time of knots[0]
  double knot_dt{0.0};      // s between knots (the MPC's T_s)
  int knot_count{0};        // valid knots, ≤ kMaxKnots
  std::array<PlanKnot, kMaxKnots> knots{};
  // the contact schedule it assumed
  int stance_foot{0};           // at horizon_start
  double phase{0.0};            // progress through the current stance, [0, 1]
  double stance_duration{0.0};  // T_st
  TimeNs stance_start{0};
  TimeNs stance_end{0};
  Footstep current_stance{};
  int footstep_count{0};
  std::array<Footstep, kMaxFootsteps> footsteps{};  // in touchdown order
  SolveStats stats{};
  bool degraded{false};  // a fallback plan

  /// Sim time at which the plan stops covering: horizon_start + knot_count · knot_dt.
  [[nodiscard]] TimeNs horizonEnd() const;
  /// The knot whose hold interval [t_k, t_{k+1}) contains t, clamped to [0, knot_count − 1];
  /// −1 for an empty plan.
  [[nodiscard]] int knotAt(TimeNs t) const;
  /// The same, contact-consistent: when the knot at t was planned for another stance than
  /// `stance_foot` (a touchdown came earlier or later than planned), the nearest knot planned for
  /// `stance_foot`; −1 when there is none (the wrench reference is then zero).
  [[nodiscard]] int knotAt(TimeNs t, int stance_foot) const;
  /// The footstep planned for `foot`, or nullptr.
  [[nodiscard]] const Footstep* footstepFor(int foot) const;
};

void readPlan(const msg::LocomotionPlan& in, Plan& out);
/// Fills every field but header.seq, header.wall_time_ns and header.source_id.
void writePlan(const Plan& in, msg::LocomotionPlan& out);

[[nodiscard]] msg::ContactMode stanceContactMode(int stance_foot);
/// 0/1 for single stances, kDoubleSupport otherwise.
[[nodiscard]] int stanceFootOf(msg::ContactMode mode);

}  // namespace stride::interface
