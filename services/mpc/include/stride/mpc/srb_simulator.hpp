// A nonlinear single-rigid-body simulator of eq. (nonlin_dyn) (not linearized), integrated with
// RK4, and the closed loop "MPC at a fixed rate, zero-order hold, touchdowns on the fixed schedule"
// that proves the planner before it meets the full-body plant.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "stride/mpc/mpc.hpp"

namespace stride::mpc {

/// A wrench at the CoM over a time window (the paper's persistent push).
struct DisturbanceWindow {
  double start{0.0};     // s
  double duration{0.0};  // s
  CentroidalWrench wrench{};
  [[nodiscard]] bool activeAt(double t) const { return t >= start && t < start + duration; }
};

/// The aSRBM integrated by RK4; at each scheduled touchdown the stance foot c jumps to the
/// commanded landing point.
class SrbSimulator {
 public:
  SrbSimulator(const MpcModel& model, double T_st);

  /// Places the robot standing on `stance_foot` at c (CoM h above it), stance starting at t = 0.
  void reset(const Vec3& c, double h, int stance_foot, double yaw = 0.0);

  /// One RK4 step of dt with the wrench u held (zero-order hold) and an external wrench.
  void step(const ControlVector& u, const CentroidalWrench& external, double dt);

  /// True when the scheduled end of the stance has been reached.
  [[nodiscard]] bool touchdownDue() const { return time_ >= gait_.stance_start + T_st_ - 1e-7; }

  /// Lands the swing foot at `landing` with heading `yaw`: c jumps, the stance switches.
  void touchdown(const Vec3& landing, double yaw);

  [[nodiscard]] const StateVector& state() const { return x_; }
  [[nodiscard]] double time() const { return time_; }
  [[nodiscard]] const GaitPhase& gait() const { return gait_; }

 private:
  const MpcModel& model_;
  double T_st_{0.38};
  StateVector x_{StateVector::Zero()};
  double time_{0.0};
  long long ticks_{0};  // time_ = ticks_ · dt, so that schedules do not drift with rounding
  double dt_{0.0};
  GaitPhase gait_{};
};

/// One closed-loop experiment.
struct ClosedLoopScenario {
  std::string name{"run"};
  double duration{5.0};      // s
  double mpc_rate_hz{50.0};  // 25–100 Hz
  double sim_dt{1e-3};       // 1 kHz
  VelocityCommand command{};
  double command_ramp{1.0};  // s to ramp the command from zero
  std::vector<DisturbanceWindow> disturbances{};
  double fall_height{0.3};  // CoM height above the stance foot below which the robot has fallen
  double fall_tilt{1.2};    // |roll| or |pitch| beyond which it has fallen, rad
  double log_dt{0.01};      // s between log rows
};

struct ClosedLoopSample {
  double t{0.0};
  StateVector x{StateVector::Zero()};
  ControlVector u{ControlVector::Zero()};
  int stance_foot{0};
  VelocityCommand command{};
  bool disturbed{false};
};

struct ClosedLoopFootstep {
  double t{0.0};
  int foot{0};
  Vec3 position{Vec3::Zero()};
  Vec3 reference{Vec3::Zero()};  // c^d of the last plan
};

struct ClosedLoopResult {
  bool fell{false};
  double fall_time{0.0};
  std::string fall_reason{};
  double end_time{0.0};
  int mpc_runs{0};
  int mpc_not_solved{0};       // iterations that returned a fallback plan
  std::string last_failure{};  // QP status and time of the last of them
  double max_violation{0.0};   // largest constraint violation of a returned solution
  double max_total_time_s{0.0};
  double mean_total_time_s{0.0};
  std::vector<ClosedLoopSample> samples{};
  std::vector<ClosedLoopFootstep> footsteps{};
};

/// Runs the scenario: the simulator at sim_dt, the MPC every 1/mpc_rate_hz on the simulator's
/// state with u_t = the wrench applied now, and the plan's knot wrench held between knots.
/// Stops at the duration or when the robot falls.
[[nodiscard]] ClosedLoopResult runClosedLoop(const MpcSettings& settings, const MpcModel& model,
                                             const ClosedLoopScenario& scenario);

/// Writes samples (<stem>.csv) and footsteps (<stem>_steps.csv) for tools/plot_srb.py.
void writeClosedLoopCsv(const ClosedLoopResult& result, const std::filesystem::path& stem);

}  // namespace stride::mpc
