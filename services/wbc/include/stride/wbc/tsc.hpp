// The task-space controller (TSC), the paper's Section III-H, eq. (TSC):
//
//   min over q̈, τ, u   Σ_tasks Q ‖A_t q̈ + Ȧ_t q̇ − ṙ_t‖² + Q_CM ‖A_G,k q̈ + Ȧ_G,k q̇ + K_D_CM k_G‖²
//                       + Q_q̈ ‖q̈‖² + R_u ‖u^d − u‖² + R_τ ‖τ‖²        (‖z‖²_M = ½ zᵀ M z)
//   s.t.  H q̈ + C = S_aᵀ τ + Σ_feet J_Fᵀ u_F                        (eq. (full_dynamics))
//         J_F q̈ + J̇_F q̇ = 0                    for each stance foot
//         A_cwc ^F u_F ≤ b_cwc,  m_x = 0         for each stance foot (eq. (CWC1))
//         |τ| ≤ τ_max,  |q̈| ≤ q̈_max
//
// Tasks (eq. (PD_task_command), ṙ_t = p̈^d + K_P (p^d − p) + K_D (ṗ^d − ṗ)): the torso pose (its
// linear rows track the whole-body CoM p_c, which is what the SRB plan's p_c is; its angular rows
// the torso orientation), the swing-foot pose (position, pitch and yaw) and the joint posture, with
// the shoulder pitch following the opposite hip pitch.
//
// u_F is the wrench [F; m] on the robot at the origin of the sole frame {F}, in world axes; the
// cone is applied to ^F u = diag(R_WFᵀ, R_WFᵀ) u. The variable vector is x = [q̈ (nv); τ (n_j); u_F
// per stance foot (6 each)], 54 entries in double support and 48 in single support. Both problem
// sizes are allocated in TscWorkspace's constructor, so a tick does not touch the heap.
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "stride/math/line_foot_cone.hpp"
#include "stride/model/model.hpp"
#include "stride/qp/qp.hpp"
#include "stride/wbc/settings.hpp"
#include "stride/wbc/swing_trajectory.hpp"

namespace stride::wbc {

using Vector6d = Eigen::Matrix<double, 6, 1>;

enum class ContactState : std::uint8_t {
  kDoubleSupport,  // both feet in stance
  kRightStance,    // right foot in stance, left foot swinging
  kLeftStance,     // left foot in stance, right foot swinging
};

[[nodiscard]] constexpr bool inStance(ContactState c, int foot) {
  return c == ContactState::kDoubleSupport || (foot == 0 && c == ContactState::kRightStance) ||
         (foot == 1 && c == ContactState::kLeftStance);
}
[[nodiscard]] constexpr int numStanceFeet(ContactState c) {
  return c == ContactState::kDoubleSupport ? 2 : 1;
}
/// The swinging foot in single support, −1 in double support.
[[nodiscard]] constexpr int swingFoot(ContactState c) {
  return c == ContactState::kRightStance ? 1 : (c == ContactState::kLeftStance ? 0 : -1);
}

/// What the controller is asked to track this tick (all in W).
struct TscReference {
  ContactState contact{ContactState::kDoubleSupport};
  // torso task: CoM and torso orientation
  Eigen::Vector3d com_position{Eigen::Vector3d::Zero()};        // p_c^d
  Eigen::Vector3d com_velocity{Eigen::Vector3d::Zero()};        // ṗ_c^d
  Eigen::Vector3d com_acceleration{Eigen::Vector3d::Zero()};    // p̈_c^d
  Eigen::Matrix3d torso_rotation{Eigen::Matrix3d::Identity()};  // R_WB^d
  Eigen::Vector3d torso_omega{Eigen::Vector3d::Zero()};         // ω^d in W
  Eigen::Vector3d torso_omega_dot{Eigen::Vector3d::Zero()};     // ω̇^d in W
  // feedforward of the centroidal angular momentum task, k̇_G = k̇_G^d − K_D_CM k_G (about the
  // CoM, W); zero unless plan_feedforward is contact_wrench
  Eigen::Vector3d angular_momentum_rate{Eigen::Vector3d::Zero()};
  // planned wrench u^d of each foot (used for stance feet only), [F; m] at the sole origin in W
  std::array<Vector6d, 2> foot_wrench{Vector6d::Zero(), Vector6d::Zero()};
  // Without a planner (standing balance) there is no u^d consistent with the task feedback: a
  // static weight split would make R_u fight every CoM correction. When set, u^d is the
  // minimum-norm distribution over the stance feet of the centroidal wrench the tasks command:
  // force m (ṙ_CoM − g), moment about the CoM −K_D_CM k_G.
  bool wrench_follows_com_task{false};
  // swing-foot task (single support only)
  SwingSample swing{};
  // an external wrench acting on the robot, about the whole-body CoM, world axes (an estimate of a
  // persistent push; zero when none is known): it enters the dynamics rows
  Eigen::Vector3d external_force{Eigen::Vector3d::Zero()};
  Eigen::Vector3d external_torque{Eigen::Vector3d::Zero()};
};

/// Why a tick ended as it did. Only kSolved carries a QP solution; every other value comes with the
/// safe command (gravity compensation plus joint damping) in TscSolution.
enum class TscStatus : std::uint8_t {
  kSolved,
  kQpFailed,      // the QP was infeasible or did not converge
  kInvalidState,  // NaN/inf or a non-unit quaternion in q, v
};
[[nodiscard]] const char* toString(TscStatus status);

struct TscSolution {
  TscStatus status{TscStatus::kInvalidState};
  Eigen::VectorXd qdd;  // (nv)
  Eigen::VectorXd tau;  // (n_j) joint torques to command
  std::array<Vector6d, 2> foot_wrench{Vector6d::Zero(), Vector6d::Zero()};  // u_F, zero in swing
  double joint_damping{0.0};  // > 0: the plant must add −joint_damping · q̇ (the safe command)
  qp::QpStatus qp_status{qp::QpStatus::kInvalidInput};
  qp::QpAlgorithm qp_algorithm{qp::QpAlgorithm::kActiveSet};  // which method answered
  int qp_iterations{0};  // interior point: iterations; active set: constraint additions and drops
  int qp_active_constraints{0};
  double qp_objective{0.0};
  double qp_solve_time_s{0.0};
};

/// The mutable part: model workspace, task matrices, both QPs and their solvers, counters.
struct TscWorkspace {
  TscWorkspace(const model::RobotModel& model, const TscSettings& settings);

  model::RobotData data;
  Eigen::VectorXd q;  // (nq) the last state given to updateState
  Eigen::VectorXd v;  // (nv)
  bool state_valid{false};
  // per-foot kinematics (sole frames), refreshed by updateState
  std::array<model::Matrix6Xd, 2> J_foot;  // (6 x nv) world-aligned
  std::array<Vector6d, 2> Jdot_v_foot{};   // J̇ v, world-aligned
  std::array<model::Placement, 2> X_WF{};  // sole placements
  model::Matrix6Xd J_base;                 // (6 x nv) torso, world-aligned
  Vector6d Jdot_v_base{Vector6d::Zero()};
  // double-support contact rows in the left-singular basis of J_c (see buildProblem)
  Eigen::Matrix<double, 12, Eigen::Dynamic> J_contact;  // (12 x nv)
  Eigen::Matrix<double, 12, 1> contact_rhs{};
  Eigen::Matrix<double, 12, 12> contact_gram{};
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 12, 12>> contact_eig{12};
  int contact_rank{0};  // independent contact rows kept in the last double-support QP
  // task rows: scratch for one task at a time
  Eigen::MatrixXd task_A;                            // (max task dim x nv)
  Eigen::VectorXd task_b;                            // (max task dim)
  Eigen::Matrix<double, kNumJoints, 1> q_posture{};  // posture reference (arm swing applied)
  std::array<Vector6d, 2> wrench_ref{Vector6d::Zero(), Vector6d::Zero()};  // u^d used this tick
  // QPs indexed by number of stance feet − 1
  std::array<qp::DenseQpProblem, 2> problem;
  // the solver chosen by TscSettings::qp_solver (only that one is built)
  std::array<std::optional<qp::ActiveSetQpSolver>, 2> active_set_solver;
  std::array<std::optional<qp::DenseQpSolver>, 2> interior_point_solver;
  TscSolution solution;
  // counters
  std::uint64_t ticks{0};
  std::uint64_t qp_failures{0};
  std::uint64_t qp_fallbacks{0};  // ticks the active set handed to the interior point
  std::uint64_t invalid_states{0};
  int qp_dumps{0};
  std::string last_dump_path;
};

/// The immutable part: model, settings and the cone rows derived from them.
class TaskSpaceController {
 public:
  /// Keeps a reference to `model` (must outlive the controller) and a copy of the settings.
  TaskSpaceController(const model::RobotModel& model, TscSettings settings);

  /// Kinematics and dynamics terms at (q, v): H, C, Jacobians, J̇v, CoM, A_G. Returns false (and
  /// marks the workspace invalid) for non-finite entries or a quaternion far from unit norm.
  [[nodiscard]] bool updateState(const Eigen::Ref<const Eigen::VectorXd>& q,
                                 const Eigen::Ref<const Eigen::VectorXd>& v,
                                 TscWorkspace& ws) const;

  /// Builds and solves the QP for `ref` at the state of the last updateState. On failure the
  /// solution holds the safe command, the failure is counted and the QP is dumped (bounded by
  /// settings().safety.max_qp_dumps).
  TscStatus solve(const TscReference& ref, TscWorkspace& ws) const;

  /// Fills ws.solution with the safe command: joint rows of the gravity term plus joint damping.
  void safeCommand(TscWorkspace& ws, TscStatus why) const;

  /// The standing balance reference at the last updateState: CoM over the centre of the support
  /// polygon (heel and toe points of both feet) at `com_height` above the mean sole height, torso
  /// level with the feet's mean heading, the weight split evenly between the feet.
  [[nodiscard]] TscReference standingReference(const TscWorkspace& ws, double com_height) const;

  /// Posture reference: settings().q_nominal with the arm-swing heuristic applied to q_a.
  void postureReference(const Eigen::Ref<const Eigen::VectorXd>& q_joints,
                        Eigen::Ref<Eigen::Matrix<double, kNumJoints, 1>> q_des) const;

  [[nodiscard]] const TscSettings& settings() const { return settings_; }
  [[nodiscard]] const model::RobotModel& model() const { return model_; }
  [[nodiscard]] const math::LineFootCone& cone() const { return cone_; }
  /// Size of the decision vector for a contact state.
  [[nodiscard]] int numVariables(ContactState c) const;

  // layout of x
  [[nodiscard]] int qddOffset() const { return 0; }
  [[nodiscard]] int tauOffset() const { return nv_; }
  [[nodiscard]] int wrenchOffset(int stance_index) const { return nv_ + nj_ + 6 * stance_index; }

 private:
  void buildProblem(const TscReference& ref, TscWorkspace& ws, qp::DenseQpProblem& p) const;
  void addTask(qp::DenseQpProblem& p, const Eigen::Ref<const Eigen::MatrixXd>& A,
               const Eigen::Ref<const Eigen::VectorXd>& rhs, double weight) const;
  void dumpProblem(const qp::DenseQpProblem& p, const qp::QpResult& result, TscWorkspace& ws) const;

  const model::RobotModel& model_;
  TscSettings settings_;
  math::LineFootCone cone_;
  int nv_{0};
  int nj_{0};
  // joint indices used by the arm-swing heuristic
  std::array<int, 2> hip_pitch_{};       // right, left
  std::array<int, 2> shoulder_pitch_{};  // right, left
};

}  // namespace stride::wbc
