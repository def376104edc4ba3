// Settings of the task-space controller (the paper's Section III-H and Table II).
//
// TscSettings is immutable once loaded: the controller keeps a const copy and every mutable
// quantity lives in TscWorkspace. Names follow the paper's symbols (K_P_t is K_P^t, Q_sw is Q_sw,
// ...).
#pragma once

#include <Eigen/Core>
#include <array>
#include <stdexcept>
#include <string>

#include "stride/app/config.hpp"
#include "stride/wbc/wrench_observer.hpp"

namespace stride::wbc {

inline constexpr int kNumJoints = 18;
inline constexpr int kTorsoTaskDim = 6;  // [CoM position (3); torso orientation (3)]
inline constexpr int kSwingTaskDim = 5;  // [foot position (3); foot pitch, foot yaw]

/// A settings file problem: the message names the file, the key and the offending value (the
/// house format of stride/app/config.hpp).
using SettingsError = app::ConfigError;

/// Line-foot contact geometry and friction (the paper's eq. (CWC1)).
struct ContactSettings {
  double mu{0.6};         // friction coefficient μ
  double l_h{0.05};       // origin of {F} to heel (m); the controller takes it from the model
  double l_t{0.085};      // origin of {F} to toe (m); the controller takes it from the model
  double F_z_max{500.0};  // maximum normal force F_z^max (N)
  // A line foot carries no roll moment (m_x = 0), so it can also roll about its heel-toe line:
  // true leaves that row out of J_c q̈ + J̇_c q̇ = 0 (5 contact rows per foot); false constrains
  // all 6 (the foot is held flat by accelerations alone, with no feedback on its roll).
  bool roll_free{true};
};

/// Swing-foot trajectory shape (not in the paper's tables; docs/wbc.md "Swing").
struct SwingSettings {
  double height{0.08};           // apex clearance above the higher of lift-off and landing (m)
  double pitch_blend{0.7};       // last fraction of the swing over which the foot pitches to the
                                 // foothold's surface
  double min_replan_time{0.03};  // s before touchdown after which a moved foothold is ignored
  double touchdown_speed{0.1};   // m/s of descent with which the foot reaches the foothold
};

/// Start-up: the double-support weight shift before the first lift-off.
struct WeightShiftSettings {
  double fraction{0.9};  // of the way from the support centre to the first stance foot
};

/// What the service does when its inputs go away.
struct SafetySettings {
  double state_stale_s{0.05};       // RobotState older than this (wall clock) → joint damping
  double damping_kd{2.0};           // joint damping of the safe command (Nm s/rad)
  // plans older than this (sim time since the plan's observation) are lost: the gait finishes
  // the step on the last plan's horizon and stands until a fresh plan comes (docs/reliability.md)
  double plan_stale_s{0.15};
  std::string qp_dump_dir{"/tmp"};  // failed QPs are written here (empty: no dump)
  int max_qp_dumps{5};              // keep the disk bounded under repeated failures
};

/// The controller's own stepper when plans are lost while walking (docs/reliability.md "Plans
/// lost"): capture-point steps in place, then standing.
struct FallbackStepperSettings {
  int steps{2};                // steps after the loss before standing (at a touchdown)
  double step_width{0.16};     // m between the feet's centre lines (the walk's is about 0.16)
  double max_step_length{0.3}; // m, |foothold − stance| along the stance foot's heading
  double max_step_width{0.35}; // m, lateral, at most (at least half step_width)
};

struct TscSettings {
  // PD task gains, eq. (PD_task_command). Torso rows: [CoM x, y, z; torso roll, pitch, yaw].
  Eigen::Matrix<double, kTorsoTaskDim, 1> K_P_t{};
  Eigen::Matrix<double, kTorsoTaskDim, 1> K_D_t{};
  // Swing rows: [foot x, y, z; foot pitch, foot yaw].
  Eigen::Matrix<double, kSwingTaskDim, 1> K_P_sw{};
  Eigen::Matrix<double, kSwingTaskDim, 1> K_D_sw{};
  double K_P_q{1.0};  // joint posture
  double K_D_q{0.2};
  double K_D_CM{3.0};  // centroidal angular momentum damping, k̇_G = −K_D k_G
  // Objective weights of eq. (TSC).
  double Q_t{1.0};
  double Q_sw{0.7};
  double Q_q{0.02};
  double Q_qdd{0.005};
  double Q_CM{0.3};
  double R_tau{1e-8};
  double R_u{0.01};
  double qdd_max{200.0};  // |q̈| bound (rad/s², m/s² for the base)

  ContactSettings contact{};
  SwingSettings swing{};
  WeightShiftSettings weight_shift{};
  WrenchObserverSettings wrench_observer{};
  SafetySettings safety{};
  FallbackStepperSettings fallback_stepper{};

  // Feedforward of the torso and centroidal tasks while tracking a plan (docs/wbc.md "Plan
  // feedforward"). kPlannedStates: p̈ᵈ and ω̇ᵈ differenced from the plan's knots, k̇_Gᵈ = 0 (the
  // paper's reading). Those knots are the planner's prediction under u^d and any external wrench
  // it was told of (the observer's estimate), which the QP's dynamics do not hold, so the tasks ask
  // the contacts for the push's share as well. kContactWrench: the feedforward is what the planned
  // contact wrench u^d does in the QP's own model, p̈ᵈ = F^d/m + g, k̇_Gᵈ = (c − p_G) × F^d + m^d,
  // ω̇ᵈ = I_G⁻¹ k̇_Gᵈ; without an external wrench the two agree (to the SRBM's linearization).
  enum class PlanFeedforward : std::uint8_t { kPlannedStates, kContactWrench };
  PlanFeedforward plan_feedforward{PlanFeedforward::kPlannedStates};

  // Joint posture reference (URDF order) and the arm-swing heuristic: shoulder pitch =
  // nominal + arm_swing_gain · (opposite hip pitch − its nominal).
  // Unless the settings file gives q_nominal, the controller takes the model's nominal posture.
  Eigen::Matrix<double, kNumJoints, 1> q_nominal{};
  bool q_nominal_from_model{true};
  double arm_swing_gain{1.0};
  // Standing reference: CoM height above the mean foot height; ≤ 0 latches the current height.
  double standing_com_height{0.0};

  // QP solver and its limits. The dense active set (Goldfarb–Idnani on the equality-reduced QP) is
  // the default: measured 2–3× faster than the interior point on this QP (docs/qp.md), exact once
  // its active set is right, and it hands any problem it cannot answer to the interior point.
  enum class QpSolver : std::uint8_t { kActiveSet, kInteriorPoint };
  QpSolver qp_solver{QpSolver::kActiveSet};
  int qp_max_iterations{200};
  double qp_tolerance{1e-8};

  /// Table II of the paper, the contact geometry of the heel-toe MIT Humanoid and a bent-knee
  /// stance.
  static TscSettings paperDefaults();
};

/// Loads a TscSettings from a YAML file. Keys absent from the file keep paperDefaults().
/// Throws SettingsError naming the file, the key and the value on a malformed or out-of-range
/// entry.
[[nodiscard]] TscSettings loadTscSettings(const std::string& path);

/// Same, from YAML text; `origin` names the source in error messages.
[[nodiscard]] TscSettings parseTscSettings(const std::string& yaml_text, const std::string& origin);

}  // namespace stride::wbc
