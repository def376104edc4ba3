// MpcSettings: every constant of the MPC, with the paper's Table I as defaults.
//
// Loaded from deploy/config/mpc.yaml; keys are the paper's symbols (T_s, N, N_le, T_st, Q_p, ...).
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

#include "stride/app/config.hpp"
#include "stride/mpc/types.hpp"

namespace stride::mpc {

/// A bad config file or value; what() names the file, the key and the value (the house format of
/// stride/app/config.hpp).
using MpcConfigError = app::ConfigError;

/// Which stepping controller provides the foothold reference c^d of eq. (cost_function).
enum class FootholdReference {
  kCapturePoint,  // LIP capture point with the periodic-gait offset (default)
  kHlip,          // H-LIP step-to-step dynamics with the deadbeat gain (Xiong & Ames 2022)
};

/// Where the plane of eq. (terrain_plane) comes from.
enum class TerrainSource {
  kStancePlane,  // the plane of the stance foot at its touchdown (the paper's "tangent plane of the
                 // current contact", refreshed at each touchdown), from kinematics
  kEstimate,     // perception's TerrainEstimate; the stance plane when it is missing or stale
};

/// How the linearized dynamics are discretized over T_s.
enum class Discretization {
  kForwardEuler,   // the paper's A = 1 + T_s ∂f/∂x, B = T_s ∂f/∂u
  kZeroOrderHold,  // exact for a held control: A = e^{T_s ∂f/∂x}, ...
};

/// How the interior point solves its Newton systems (both give the same answers to the QP
/// tolerance; docs/qp.md, "Riccati path").
enum class QpSolverKind {
  kRiccati,    // Riccati recursion over the horizon's stages, δc carried as constant states
  kSparseLdl,  // sparse LDLᵀ of the whole KKT matrix (AMD order): the earlier path, the baseline
};

struct MpcSettings {
  // horizon and gait (Table I)
  double T_s{0.04};  // prediction time step, s
  int N{14};         // horizon length
  int N_le{3};       // stages with the leg-extension constraint (eq. leg_extension)
  Discretization discretization{Discretization::kForwardEuler};
  double T_st{0.38};  // stance duration of the single-support gait, s; the service takes it from
                      // the gait's settings (deploy/config/gait.yaml), the one home of T_st

  // state weights, with one decay rate γ per group (Table I, decay rates in parentheses)
  Vec3 Q_p{8e2, 2e3, 3e4};
  double gamma_p{1.0};
  Vec3 Q_v{5e2, 5e3, 5e2};  // ṗ_c
  double gamma_v{0.9};
  Vec3 Q_Theta{750.0, 75.0, 1250.0};
  double gamma_Theta{0.8};
  Vec3 Q_Theta_dot{8e2, 2e3, 3e4};
  double gamma_Theta_dot{0.8};
  // control weights
  Vec3 R_F{0.01, 0.01, 0.1};
  double gamma_F{0.7};
  Vec3 R_m{0.1, 0.1, 0.1};
  double gamma_m{0.5};
  // foothold weights R_c of ||c^d - c - δc||, in the landing foot's yaw frame (no decay)
  Vec3 R_c{1e5, 1e6, 0.0};

  // kinematic constraints (eq. step_size, eq. leg_extension)
  Vec2 dc_max{0.5, 0.4};  // |δc^{x/y}| in the stance foot's yaw frame, m
  double dc_max_z{0.3};   // |δc^z|, m (the terrain plane fixes it in practice)
  Vec2 r_max{0.4, 0.3};   // |r^{x/y}| at a touchdown stage, landing foot's yaw frame, m
  double M_b{10.0};       // big-M of eq. (leg_extension), m
  double w_min{0.08};     // leg-crossing guard: lateral clearance of the landing foot, m

  // line-foot contact (eq. CWC1); l_t and l_h come from the model
  double mu{0.5};
  double F_z_max{500.0};  // N, the same as the whole-body controller's (docs/mpc.md)

  // references
  double h_c{0.0};         // CoM height above the terrain, m; 0 = the model's nominal height
  double step_width{0.2};  // nominal lateral distance between the feet, m
  FootholdReference foothold_reference{FootholdReference::kCapturePoint};
  TerrainSource terrain_source{TerrainSource::kStancePlane};

  // model-error feedback (not in the paper; 0 = off): each iteration, the gap between the measured
  // ṗ_c, Θ̇ and the previous plan's prediction is read as an unmodeled acceleration, integrated
  // with this gain and added to d over the horizon (a disturbance observer; see docs/mpc.md)
  double disturbance_gain{0.3};
  // the whole-body controller's estimate of an external wrench about the CoM (its centroidal
  // momentum observer, in GaitState) enters d as a known force and torque (not in the paper)
  bool use_external_wrench_estimate{true};

  // solver
  QpSolverKind qp_solver{QpSolverKind::kRiccati};
  int qp_max_iterations{50};
  double qp_tolerance{1e-6};
  // the interior point starts from the previous answer moved onto the new stages, cold on the
  // tick after a touchdown (runMpc, warm_start.hpp); off: it changes the wave walk (docs/mpc.md)
  bool warm_start{false};
  std::string failure_dump_dir{};  // where failed QPs are written ("" = the temp directory)
  int max_failure_dumps{5};

  // service
  double rate_hz{50.0};           // plan publishing rate
  double input_timeout_s{0.1};    // realtime: a RobotState older than this (wall time) is stale
  double terrain_timeout_s{0.5};  // a TerrainEstimate older than this (sim time) is not used
  // delay compensation (issue #14 §3; not in the paper; 0 = off): the one-way delay, s, of the
  // plan link to the whole-body controller. Each solve starts from the state predicted that far
  // ahead of the observation (stride/mpc/delay_compensation.hpp), and the plan's horizon starts
  // there: the controller, which evaluates a plan at its own sim time, then receives a plan that
  // begins when it arrives.
  double delay_compensation_s{0.0};
};

/// Reads a YAML file; keys absent from the file keep their defaults. Unknown keys and bad values
/// throw MpcConfigError naming the file, key and value. T_st is not read here (gait.yaml).
[[nodiscard]] MpcSettings loadMpcSettings(const std::filesystem::path& path);

/// Throws MpcConfigError when a value is out of range (source names the file or "settings").
void validateMpcSettings(const MpcSettings& settings, const std::string& source = "settings");

}  // namespace stride::mpc
