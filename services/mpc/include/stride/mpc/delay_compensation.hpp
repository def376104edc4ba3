// Delay compensation (issue #14 §3): the MPC's plan reaches the whole-body controller a link delay
// d after the observation it was solved from, and the controller evaluates it at its own sim time.
// The plan is then best solved not from x(t) but from x(t + d): the state the robot will be in when
// the plan starts to be used. predictOverDelay() integrates the single-rigid-body model
// (srbDynamics, RK4, as SrbSimulator does) from the measured x(t) over d with the wrench the
// controller applies meanwhile: at each instant, that of the newest earlier plan (whose start is,
// with compensation on, its arrival). A scheduled touchdown inside [t, t + d] switches the stance
// there, as the SRB simulator does: c jumps to the plan's foothold for the landing foot, and the
// contact schedule the MPC plans from starts at that touchdown.
//
//   PlanHistory history;                              // fixed ring of the last plans, no heap
//   history.push(plan);                               // after each solve
//   DelayPrediction p = predictOverDelay(model, x, gait, t, d, T_st, history, external);
//   // solve from p.x at p.time with p.gait
#pragma once

#include <array>
#include <cstddef>

#include "stride/mpc/mpc.hpp"

namespace stride::mpc {

/// The last plans the MPC produced (oldest overwritten), so that the wrench in force at each
/// instant of the delay window is known: 16 plans cover 0.32 s at 50 Hz.
class PlanHistory {
 public:
  static constexpr int kCapacity = 16;
  void push(const MpcPlan& plan);
  void clear() { count_ = 0; }
  [[nodiscard]] int size() const { return count_; }
  /// The valid plan with the latest start_time ≤ t; before all of them, the earliest; nullptr
  /// when there is none.
  [[nodiscard]] const MpcPlan* inForceAt(double t) const;

 private:
  std::array<MpcPlan, kCapacity> plans_{};
  int next_{0};
  int count_{0};
};

struct DelayPrediction {
  StateVector x{StateVector::Zero()};  // x(time)
  GaitPhase gait{};                    // the stance at `time`
  double time{0.0};                    // t + d
  int touchdowns{0};                   // scheduled touchdowns inside the window (stance switches)
  bool predicted{false};               // false: d = 0, or no plan to predict with (x unchanged)
};

/// Integration step bound of the prediction (the plant's and SRB simulator's 1 ms is not needed
/// for the SRB's smooth dynamics over a few tens of ms; the window is split into equal steps).
inline constexpr double kDelayPredictionMaxStep = 0.002;

/// x(t + d) from x(t) under the wrench of `history` (SRB model, RK4 with the wrench held over each
/// step), with `external` and the MPC's unmodeled accelerations (its disturbance observer) added to
/// the dynamics as the MPC's own model does. d ≤ 0 or an empty history: the identity. A touchdown
/// of the gait's schedule (stance_start + T_st) inside (t, t + d] lands the swing foot at the
/// foothold planned for it by the plan in force then (heading included); without one the stance
/// is kept. No allocation.
[[nodiscard]] DelayPrediction predictOverDelay(const MpcModel& model, const StateVector& x,
                                               const GaitPhase& gait, double t, double d,
                                               double T_st, const PlanHistory& history,
                                               const CentroidalWrench& external = {},
                                               const Vec3& unmodeled_linear_accel = Vec3::Zero(),
                                               const Vec3& unmodeled_rpy_accel = Vec3::Zero(),
                                               double max_step = kDelayPredictionMaxStep);

}  // namespace stride::mpc
