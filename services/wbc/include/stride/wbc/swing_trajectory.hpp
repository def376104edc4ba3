// The swing foot's reference from lift-off to the planner's δc-adapted foothold (the swing task of
// eq. (PD_task_command); the paper leaves its shape open, docs/wbc.md "Swing").
//
// Horizontal position and yaw: a quintic from the current reference state (p, ṗ, p̈) to the
// foothold at rest, at the scheduled touchdown. Height: a quintic up to the apex at mid-swing and
// one down to the foothold height, arriving at rest. The apex clears the higher of the lift-off
// and landing heights (and any terrain height the caller reports under the path) by `height`.
// When the target moves (the MPC re-plans δc every solve), each quintic is re-planned from the
// reference's current position, velocity and acceleration: the reference never jumps in position,
// velocity or acceleration. The height arrives descending at touchdown_speed, so that a foot on
// time meets the ground with a small, definite speed. Pitch: held at the lift-off pitch, then
// blended to the landing pitch (the foothold's surface normal along the foot) over the last
// `pitch_blend` of the swing. After the scheduled touchdown the foot keeps descending (a late
// touchdown, the paper's Fig. 3a), its speed ramped from touchdown_speed to descent_speed over
// descent_ramp, holding x, y and the orientation.
#pragma once

#include <Eigen/Core>
#include <array>

namespace stride::wbc {

struct SwingSample {
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};      // p^d in W
  Eigen::Vector3d velocity{Eigen::Vector3d::Zero()};      // ṗ^d
  Eigen::Vector3d acceleration{Eigen::Vector3d::Zero()};  // p̈^d
  double yaw{0.0};                                        // foot heading ψ^d
  double yaw_rate{0.0};
  double yaw_acceleration{0.0};
  double pitch{0.0};  // foot pitch θ^d about its lateral axis (R_d = R_z(ψ) R_y(θ))
  double pitch_rate{0.0};
};

/// One coordinate's quintic on [t0, t1]: from (x0, v0, a0) to (x1, v1, 0).
struct Quintic {
  double t0{0.0}, t1{0.0};
  std::array<double, 6> c{};  // x(t0 + s) = Σ c_i s^i
  void plan(double t_start, double x0, double v0, double a0, double t_end, double x1, double v1);
  /// Position, velocity and acceleration at t (clamped to [t0, t1], held at rest beyond).
  void evaluate(double t, double& x, double& v, double& a) const;
};

struct SwingTarget {
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};  // foothold in W
  double yaw{0.0};
  Eigen::Vector3d normal{Eigen::Vector3d::UnitZ()};  // terrain normal there
  double time{0.0};                                  // scheduled touchdown, s of sim time
};

struct SwingShape {
  double height{0.08};      // apex clearance above max(lift-off, landing, terrain under the path)
  double pitch_blend{0.3};  // fraction of the swing over which the pitch turns to the landing pitch
  double min_replan_time{0.03};  // s before touchdown after which the target is frozen
  double touchdown_speed{0.1};   // m/s of descent at the scheduled touchdown: the foot arrives,
                                 // it does not hover
  double descent_speed{0.3};     // m/s after the scheduled touchdown (late touchdown)
  double descent_ramp{0.03};     // s to reach it from touchdown_speed
};

class SwingTrajectory {
 public:
  /// A new swing from the foot's pose at lift-off.
  void start(double t, const Eigen::Vector3d& position, double yaw, double pitch,
             const SwingTarget& target, const SwingShape& shape, double terrain_peak = -1e9);
  /// The target moved (or the terrain under the path did): re-plan from the reference at t.
  /// Targets within `shape.min_replan_time` of touchdown are ignored. Returns true when re-planned.
  bool retarget(double t, const SwingTarget& target, double terrain_peak = -1e9);
  /// The reference at sim time t.
  [[nodiscard]] SwingSample evaluate(double t) const;

  [[nodiscard]] bool active() const { return active_; }
  void stop() { active_ = false; }
  [[nodiscard]] const SwingTarget& target() const { return target_; }
  [[nodiscard]] double liftoffTime() const { return t_liftoff_; }
  [[nodiscard]] const Eigen::Vector3d& liftoffPosition() const { return p_liftoff_; }
  [[nodiscard]] double apexHeight() const { return z_apex_; }
  /// The landing pitch for a foothold normal and a foot heading: the foot along the plane.
  [[nodiscard]] static double landingPitch(const Eigen::Vector3d& normal, double yaw);

 private:
  void planFrom(double t, const SwingSample& now, double terrain_peak);

  bool active_{false};
  SwingShape shape_{};
  SwingTarget target_{};
  double t_liftoff_{0.0};
  Eigen::Vector3d p_liftoff_{Eigen::Vector3d::Zero()};
  double pitch_liftoff_{0.0};
  double pitch_landing_{0.0};
  double t_apex_{0.0};
  double z_apex_{0.0};
  std::array<Quintic, 2> xy_{};  // x, y
  Quintic yaw_{};
  Quintic z_up_{}, z_down_{};  // to the apex, then to the foothold
};

}  // namespace stride::wbc
