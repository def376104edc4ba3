// The reduced-model layer the two baseline planners share: the linear inverted pendulum (LIP) at a
// constant CoM height z0 above the stance sole, and the plan
// both planners fill (knots of the pendulum CoM, its stance foot and centre of pressure).
//
// Conventions are the project's (docs/mpc.md): world frame W, z up; foot 0 = right, 1 = left; the
// foot frame {F} has x along the foot (its yaw), the toe at x = +l_t and the heel at x = −l_h.
// The LIP: p̈_xy = λ² (p_xy − p_CoP,xy), λ = √(g / z0) (Kajita's cart-table / LIP).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string_view>

#include "stride/qp/types.hpp"

namespace stride::planners {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat2 = Eigen::Matrix2d;

inline constexpr int kRightFoot = 0;
inline constexpr int kLeftFoot = 1;
inline constexpr int otherFoot(int foot) { return 1 - foot; }

inline constexpr int kMaxKnots = 32;          // LocomotionPlan::knots
inline constexpr int kMaxPlanFootsteps = 2;   // LocomotionPlan::next_footsteps
inline constexpr double kKnotSpacing = 0.02;  // s, target knot spacing (refined to divide T_st)

/// The pendulum's constants, from the robot model (`lipModelFromRobot`).
struct LipModel {
  double mass{24.25};    // M, kg
  double gravity{9.81};  // g, m/s²
  double z0{0.648};      // nominal CoM height above the sole, m
  double l_h{0.05};      // heel length of the line foot, m
  double l_t{0.085};     // toe length, m
  [[nodiscard]] double lambda() const { return std::sqrt(gravity / z0); }
};

/// The operator's command, in the heading frame.
struct VelocityCommand {
  double vx{0.0};        // m/s
  double vy{0.0};        // m/s
  double yaw_rate{0.0};  // rad/s
};

/// What a planner plans from: the measured CoM and the current stance.
struct LipState {
  double time{0.0};                    // s, sim time of the measurement
  Vec3 com{Vec3::Zero()};              // p, W
  Vec3 com_velocity{Vec3::Zero()};     // ṗ, W
  int stance_foot{kRightFoot};         // foot on the ground
  double stance_start{0.0};            // s
  Vec3 stance_position{Vec3::Zero()};  // sole frame origin of the stance foot, W
  double stance_yaw{0.0};              // its heading, rad
  double heading{0.0};                 // torso yaw, rad (the command's heading frame)
};

/// One knot: the pendulum at time start_time + k · knot_dt.
struct LipKnot {
  Vec3 com{Vec3::Zero()};
  Vec3 com_velocity{Vec3::Zero()};
  Vec3 com_acceleration{Vec3::Zero()};
  Vec3 foot{Vec3::Zero()};  // the stance foot of this knot's interval
  Vec3 cop{Vec3::Zero()};   // centre of pressure, on the stance foot
  int stance_foot{kRightFoot};
  double yaw{0.0};       // torso yaw reference (the torso is level: roll = pitch = 0)
  double yaw_rate{0.0};  // rad/s
};

struct LipFootstep {
  int foot{kRightFoot};
  Vec3 position{Vec3::Zero()};  // sole frame origin at touchdown, W
  double yaw{0.0};
  double touchdown_time{0.0};  // s
  double liftoff_time{0.0};    // s, when this foot left the ground before the step
};

/// A planner's output. Knots lie on a grid aligned with the stance start, so every touchdown
/// falls on a knot boundary and a knot's interval never straddles two stances.
struct LipPlan {
  bool valid{false};
  double observation_time{0.0};  // s, time of the LipState it was planned from
  double start_time{0.0};        // s, time of knots[0] (≤ observation_time)
  double knot_dt{kKnotSpacing};
  int knot_count{0};
  std::array<LipKnot, kMaxKnots> knots{};
  int stance_foot{kRightFoot};
  double stance_start{0.0};
  double stance_end{0.0};
  Vec3 stance_position{Vec3::Zero()};
  double stance_yaw{0.0};
  int footstep_count{0};
  std::array<LipFootstep, kMaxPlanFootsteps> footsteps{};
  // solve statistics (H-LIP has no solve: kSolved, 0 iterations)
  qp::QpStatus qp_status{qp::QpStatus::kSolved};
  int iterations{0};
  double solve_time_s{0.0};
  double total_time_s{0.0};
  double objective{0.0};
  double primal_residual{0.0};
  double dual_residual{0.0};
  bool degraded{false};  // the previous plan, kept because this cycle's solve failed

  /// The centre of pressure at t: linear between knots of the same stance; across a touchdown
  /// the earlier knot's value is held (the CoP jumps with the contact).
  [[nodiscard]] Vec3 copAt(double t) const;
  /// The footstep planned for `foot`, or nullptr.
  [[nodiscard]] const LipFootstep* footstepFor(int foot) const {
    for (int j = 0; j < footstep_count; ++j) {
      if (footsteps[static_cast<std::size_t>(j)].foot == foot) {
        return &footsteps[static_cast<std::size_t>(j)];
      }
    }
    return nullptr;
  }
};

/// Knot spacing that divides T_st into whole knots closest to kKnotSpacing (0.38 s → 0.02 s).
[[nodiscard]] inline double knotSpacing(double T_st) {
  const double n = std::max(1.0, std::round(T_st / kKnotSpacing));
  return T_st / n;
}
/// The last knot-grid point at or before t; the grid starts at stance_start.
[[nodiscard]] inline double knotGridStart(double t, double stance_start, double dt) {
  return stance_start + std::floor((t - stance_start) / dt + 1e-9) * dt;
}

/// R(ψ) in the ground plane.
[[nodiscard]] inline Mat2 planarRotation(double yaw) {
  Mat2 R;
  R << std::cos(yaw), -std::sin(yaw), std::sin(yaw), std::cos(yaw);
  return R;
}

/// Distance of `cop` outside the support of a line foot at `foot` with heading `yaw` (heel −l_h
/// to toe +l_t along it, ±half_width across; 0 inside), and the nearest supported point.
[[nodiscard]] inline double distanceOutsideFoot(const Vec2& cop, const Vec2& foot, double yaw,
                                                const LipModel& model, double half_width,
                                                Vec2* nearest = nullptr) {
  const Mat2 R = planarRotation(yaw);
  const Vec2 r = R.transpose() * (cop - foot);
  const Vec2 c(std::clamp(r.x(), -model.l_h, model.l_t),
               std::clamp(r.y(), -half_width, half_width));
  if (nearest) *nearest = foot + R * c;
  return (r - c).norm();
}

/// The closed-form LIP flow about a fixed CoP over time dt (any sign), per horizontal axis:
/// p(dt) − c = cosh(λ dt)(p − c) + sinh(λ dt)/λ ṗ, ṗ(dt) = λ sinh(λ dt)(p − c) + cosh(λ dt) ṗ.
inline void lipFlow(double lambda, double dt, const Vec2& cop, Vec2& p, Vec2& v) {
  const double ch = std::cosh(lambda * dt), sh = std::sinh(lambda * dt);
  const Vec2 r = p - cop;
  p = cop + ch * r + (sh / lambda) * v;
  v = lambda * sh * r + ch * v;
}

/// A planner of the LIP family: plans from a LipState and a command, no bus, no allocation
/// after construction.
class LipPlanner {
 public:
  virtual ~LipPlanner() = default;
  /// "wmg" or "hlip": the LocomotionPlan's header.source_id.
  [[nodiscard]] virtual std::string_view name() const = 0;
  [[nodiscard]] virtual double stanceDuration() const = 0;
  /// Whether the node plans with the controller's estimate of the external force.
  [[nodiscard]] virtual bool usesExternalForceEstimate() const { return false; }
  /// Plans; false when no plan could be made (out is then left as it was, or marked degraded).
  [[nodiscard]] virtual bool plan(const LipState& state, const VelocityCommand& command,
                                  LipPlan& out) = 0;
  /// Forgets what the planner carries between cycles.
  virtual void reset() {}
};

}  // namespace stride::planners
