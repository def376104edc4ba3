// The orientation-aware convex MPC with footstep adaptation (the paper's Sec. III, eq. convex_MPC).
//
//   MpcSettings settings = loadMpcSettings("deploy/config/mpc.yaml");
//   MpcModel model = makeMpcModel(robot);
//   MpcWorkspace ws(settings, model);          // sizes and analyzes the QP once
//   MpcPlan plan;
//   MpcStatus status = runMpc(settings, model, input, ws, plan);   // no allocation per call
//
// QP variables, in the paper's order: z = [u_0, x_1, u_1, x_2, …, u_{N−1}, x_N, δc_1, δc_2].
#pragma once

#include <Eigen/SparseCore>
#include <array>
#include <cstdint>
#include <filesystem>
#include <string_view>
#include <vector>

#include "stride/math/line_foot_cone.hpp"
#include "stride/mpc/reference.hpp"
#include "stride/mpc/settings.hpp"
#include "stride/mpc/srb_model.hpp"
#include "stride/qp/solver.hpp"
#include "stride/qp/types.hpp"

namespace stride::mpc {

/// What runMpc produced.
enum class MpcStatus : std::uint8_t {
  kSolved,           // a fresh plan from a solved QP
  kShiftedPrevious,  // the QP failed: the previous plan shifted in time, marked degraded
  kHoldControl,      // the QP failed with no previous plan: hold u_t, marked degraded
  kInvalidInput,     // non-finite input: hold the previous plan (or u_t), marked degraded
};
[[nodiscard]] std::string_view toString(MpcStatus status);

/// A footstep of the plan: the landing of the swing foot at a scheduled touchdown, δc-adapted.
struct PlannedFootstep {
  int foot{kRightFoot};
  Vec3 position{Vec3::Zero()};  // c + δc_1 (+ δc_2) in W
  double yaw{0.0};              // heading of the landing foot
  double touchdown_time{0.0};   // s
  double liftoff_time{0.0};     // s, when this foot left the ground before the step
  int stage{-1};                // k with η_k = 1
};

/// The time-indexed plan: knots x_k at start_time + k T_s and u_k held on [t_k, t_{k+1}).
struct MpcPlan {
  double start_time{0.0};  // t_0, sim time of the observation it was solved from
  double T_s{0.04};
  int N{0};
  std::array<StateVector, kMaxHorizon + 1> x{};  // x_0 … x_N
  std::array<ControlVector, kMaxHorizon> u{};    // u_0 … u_{N−1}
  std::array<int, kMaxHorizon> stage_foot{};     // foot carrying u_k
  GaitPhase gait{};                              // the stance at t_0
  TerrainPlane terrain{};                        // the plane the footholds were placed on
  double stance_end{0.0};                        // scheduled end of that stance
  int footstep_count{0};                         // touchdowns in the horizon
  std::array<PlannedFootstep, kMaxFootsteps> footsteps{};
  // how it was obtained
  MpcStatus status{MpcStatus::kHoldControl};
  qp::QpStatus qp_status{qp::QpStatus::kInvalidInput};
  int iterations{0};
  double solve_time_s{0.0};  // QP solve
  double total_time_s{0.0};  // reference + linearization + build + solve + extraction
  double objective{0.0};
  double primal_residual{0.0};
  double dual_residual{0.0};
  bool degraded{true};
  bool valid{false};  // false until a plan (fresh or fallback) was written

  /// The knot whose hold interval contains t (clamped to the horizon).
  [[nodiscard]] int stageAt(double t) const;
  /// Zero-order hold of the planned wrench: u_k for t in [t_k, t_{k+1}).
  [[nodiscard]] ControlVector controlAt(double t) const {
    return u[static_cast<std::size_t>(stageAt(t))];
  }
  /// The same, consistent with the actual contact: the plan places each touchdown on the nearest
  /// stage boundary, so within ±T_s/2 of a touchdown the held knot may belong to the other foot;
  /// then the nearest knot planned for `stance_foot` is used instead.
  [[nodiscard]] ControlVector controlAt(double t, int stance_foot) const {
    return u[static_cast<std::size_t>(stageAt(t, stance_foot))];
  }
  [[nodiscard]] int stageAt(double t, int stance_foot) const;
};

/// Index map of the QP variables and rows.
struct QpLayout {
  int N{0};
  int N_le{0};
  [[nodiscard]] static constexpr int stageSize() { return kNu + kNx; }
  [[nodiscard]] int u(int k) const { return k * stageSize(); }              // k = 0..N−1
  [[nodiscard]] int x(int k) const { return (k - 1) * stageSize() + kNu; }  // k = 1..N
  [[nodiscard]] int dc(int j) const { return N * stageSize() + 3 * j; }     // j = 0, 1
  [[nodiscard]] int numVariables() const { return N * stageSize() + 3 * kMaxFootsteps; }
  [[nodiscard]] int numEqualities() const { return N * kNx + N + 2; }  // dynamics, m_x, plane
  [[nodiscard]] int numInequalities() const {
    return N * math::kLineFootConeRows + kMaxFootsteps * 4 + 2 * N_le;  // CWC, step + crossing, leg
  }
};

/// A primal-dual starting point of the interior point in the QP's variables and rows (the
/// caller's units): x, then the multipliers of the equalities and of the inequalities.
struct WarmPoint {
  Eigen::VectorXd x, y_eq, z_ineq;
};

/// Fills a sparse matrix of fixed pattern: the pattern pass records (row, col) in call order; each
/// value pass writes the same sequence of entries straight into the value array.
class SparseFiller {
 public:
  void beginPattern() {
    pattern_pass_ = true;
    triplets_.clear();
  }
  void finishPattern(Eigen::SparseMatrix<double>& matrix, int rows, int cols);
  void beginValues(Eigen::SparseMatrix<double>& matrix);
  void add(int row, int col, double value) {
    if (pattern_pass_) {
      triplets_.emplace_back(row, col, value);
    } else {
      values_[slots_[cursor_++]] += value;
    }
  }
  [[nodiscard]] bool complete() const { return cursor_ == slots_.size(); }

 private:
  bool pattern_pass_{true};
  std::vector<Eigen::Triplet<double>> triplets_;
  std::vector<int> slots_;
  double* values_{nullptr};
  std::size_t cursor_{0};
};

/// The MPC's mutable state: scratch, the QP and its solver, the previous plan.
class MpcWorkspace {
 public:
  MpcWorkspace(const MpcSettings& settings, const MpcModel& model);

  QpLayout layout{};
  LinearDynamics linear{};
  MpcReference reference{};
  math::LineFootCone cone{};
  qp::SparseQpProblem qp{};
  qp::SparseQpSolver solver{};
  SparseFiller fill_P{}, fill_A{}, fill_G{};
  MpcPlan previous{};  // the last plan returned
  struct WarmStart {
    bool valid{false};         // the last QP was solved: its answer can start the next one
    double time{0.0};          // input time of that solve
    double stance_start{0.0};  // its stance's start: a change means a touchdown in between
    bool touchdown{false};     // that solve was the first after a touchdown
    WarmPoint point{};         // the answer moved onto the next QP (warm_start.hpp)
  } warm{};
  std::array<bool, kMaxFootsteps> step_used{};  // δc_j in the horizon this iteration
  // disturbance observer (MpcSettings::disturbance_gain): unmodeled accelerations of ṗ_c and Θ̇
  Vec3 unmodeled_linear_accel{Vec3::Zero()};
  Vec3 unmodeled_rpy_accel{Vec3::Zero()};
  // counters
  long long iterations_run{0};
  long long solver_failures{0};
  int failure_dumps{0};
  std::filesystem::path last_dump{};
};

/// One MPC iteration: references, linearization at (x(t), u_t), QP assembly, solve, plan.
/// On solver failure returns the previous plan shifted in time (degraded) and dumps the QP.
[[nodiscard]] MpcStatus runMpc(const MpcSettings& settings, const MpcModel& model,
                               const MpcInput& input, MpcWorkspace& workspace, MpcPlan& plan);

/// Assembles the QP of `input` into workspace.qp (references and linearization included); used
/// by runMpc and by tests that inspect the problem.
void assembleMpcQp(const MpcSettings& settings, const MpcModel& model, const MpcInput& input,
                   MpcWorkspace& workspace);

/// The largest violation of the plan's constraints (dynamics of the linear model, CWC, m_x = 0,
/// step size, leg extension, crossing guard, terrain plane) of the QP solution in
/// workspace.solver, measured on workspace.qp: max(‖Az − b‖∞, dist(Gz, [l, u])).
[[nodiscard]] double constraintViolation(const MpcWorkspace& workspace, const Eigen::VectorXd& z);

}  // namespace stride::mpc
