// The walking motion generator of Herdt, Diedam, Wieber, Dimitrov, Mombaur and Diehl 2010,
// "Online walking motion generation with automatic footstep placement", the paper's "WMG"
// baseline (it "uses robot ankle": the plan's moment comes from its centre of pressure).
//
// Model: the cart-table (LIP) at the nominal CoM height h, per horizontal axis the state
// ĉ = (c, ċ, c̈) driven by a piecewise-constant CoM jerk u_i over sample i of duration δ_i:
//
//   ĉ_i = A(δ_i) ĉ_{i−1} + B(δ_i) u_i,  A(δ) = [[1, δ, δ²/2], [0, 1, δ], [0, 0, 1]],
//   B(δ) = [δ³/6, δ²/2, δ],   z_i = c_i − (h/g) c̈_i   (the ZMP / CoP).
//
// One QP over the jerks U_x, U_y (N each) and the footholds F_1..F_4 of the touchdowns in the
// horizon (x and y), the paper's eq. (cost) with velocity tracking:
//
//   min  Σ_i (δ_i/T) [ α/2 ‖ċ_i − ċ_i^ref‖² + β/2 ‖z_i − f_σ(i) − R_σ(i) d‖² + γ/2 ‖u_i‖² ]
//   s.t. R_σ(i)ᵀ (z_i − f_σ(i)) ∈ [−l_h, l_t] × [−w_z, w_z]   (the CoP on the line foot)
//        R_{j−1}ᵀ (F_j − F_{j−1}) ∈ [−dc_x, dc_x] × ±[w_min, dc_y]  (reachable steps)
//
// with f_σ(i) the foot on the ground at the end of sample i (the measured stance foot for σ = 0,
// F_σ after σ touchdowns), d = ((l_t − l_h)/2, 0) the centre of the line foot, ċ^ref the command
// rotated to the reference heading at t_i. The samples follow the fixed stance schedule (stride's
// adaptation of the reference code's uniform T = 0.1 s to single support of T_st = 0.38 s): each
// stance begins with a short transition sample T_tr, in which the CoP, continuous in this model,
// crosses from the old foot to the new one (the reference code's gait has a double support for
// that), followed by samples_per_step equal samples; touchdowns fall on sample boundaries.
// Unused footholds (beyond the horizon's last sample) are pulled to the nominal step.
// Solved with stride::qp's active set (the QP is small, strictly convex and badly scaled: the
// CoP-centering weight is 1e-6, so an interior point's tolerance would leave the footholds loose).
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <string>

#include "stride/planners/lip.hpp"
#include "stride/qp/solver.hpp"

namespace stride::wmg {

using planners::Vec2;
using planners::Vec3;

inline constexpr int kMaxSamples = 64;
inline constexpr int kFootholds = 4;  // touchdowns a horizon may hold

struct WmgSettings {
  double T_st{0.38};        // single-support duration, s
  double T_tr{0.02};        // transition sample at the start of each stance, s (0: none)
  int samples_per_step{4};  // equal samples after the transition: T = (T_st − T_tr)/4 = 0.09 s
  int N{20};                // samples in the horizon (20: four stances, 1.52 s)
  double h{0.0};            // CoM height, m; 0 = the model's nominal height
  double alpha{1.0};        // velocity tracking weight
  double beta{1.0e-6};      // CoP-centering weight
  double gamma{1.0e-5};     // jerk weight
  double cop_half_width{0.005};    // w_z: the CoP's bound across the line foot, m
  Vec2 dc_max{0.5, 0.4};           // step bounds along / across the previous foot, m (the MPC's)
  double w_min{0.08};              // the landing foot stays this far on its own side, m (the MPC's)
  double step_width{0.2};          // nominal width, only for footholds no sample constrains, m
  double min_first_sample{0.005};  // s; a first sample shorter than this is merged with the next
  int qp_max_iterations{100};
  double qp_tolerance{1.0e-9};
  double rate_hz{50.0};  // stride-wmg's planning rate
  // not in Herdt et al.: plan with the controller's estimate of the external force (GaitState), as
  // the MPC does with its wrench (docs/experiments.md)
  bool use_external_force_estimate{false};
};

[[nodiscard]] WmgSettings loadWmgSettings(const std::filesystem::path& path);
void validateWmgSettings(const WmgSettings& settings, const std::string& source = "settings");

/// The cart-table's A(δ) and B(δ) of one axis.
void cartTable(double delta, Eigen::Matrix3d& A, Eigen::Vector3d& B);

/// The sample boundaries t_1..t_N after `now` on the stance grid, and the stance of each (0 =
/// the current one). Returns how many touchdowns lie inside the horizon.
int sampleSchedule(const WmgSettings& s, double now, double stance_start,
                   std::array<double, kMaxSamples>& boundaries,
                   std::array<int, kMaxSamples>& stance_of_sample);

class WmgPlanner final : public planners::LipPlanner {
 public:
  WmgPlanner(const WmgSettings& settings, const planners::LipModel& model);

  [[nodiscard]] std::string_view name() const override { return "wmg"; }
  [[nodiscard]] double stanceDuration() const override { return settings_.T_st; }
  [[nodiscard]] bool usesExternalForceEstimate() const override {
    return settings_.use_external_force_estimate;
  }
  [[nodiscard]] bool plan(const planners::LipState& state, const planners::VelocityCommand& command,
                          planners::LipPlan& out) override;
  void reset() override { previous_.valid = false; }

  [[nodiscard]] const WmgSettings& settings() const { return settings_; }
  [[nodiscard]] const planners::LipModel& model() const { return model_; }
  /// The last QP and its answer (for tests).
  [[nodiscard]] const qp::DenseQpProblem& problem() const { return qp_; }
  [[nodiscard]] const qp::QpResult& result() const { return solver_.result(); }
  /// Solves the active set handed to the interior point so far.
  [[nodiscard]] long solverFallbacks() const { return solver_.fallbacks(); }
  /// CoP at the sample boundaries of the last solve (x, y), and its foot index / yaw.
  [[nodiscard]] Vec2 sampleCop(int i) const;
  [[nodiscard]] int sampleCount() const { return settings_.N; }
  [[nodiscard]] int sampleStance(int i) const { return stance_[static_cast<std::size_t>(i)]; }
  [[nodiscard]] Vec2 foothold(int stance) const;  // 0 = the stance foot
  [[nodiscard]] double footholdYaw(int stance) const {
    return yaw_[static_cast<std::size_t>(stance)];
  }

 private:
  // state of axis a after sample i (i = 0: now), and at any time τ
  [[nodiscard]] Eigen::Vector3d axisState(int axis, double tau) const;

  WmgSettings settings_;
  planners::LipModel model_;
  int n_{0}, m_{0};  // QP variables and inequality rows
  qp::DenseQpProblem qp_;
  qp::ActiveSetQpSolver solver_;
  // the horizon of the current solve
  std::array<double, kMaxSamples + 1> t_{};  // t_0 = now, t_1..t_N
  std::array<int, kMaxSamples> stance_{};
  std::array<double, kFootholds + 1> yaw_{};
  std::array<double, kFootholds + 1> touchdown_{};
  Eigen::Matrix<double, 3, 2> s0_{};  // ĉ_0 per axis (columns x, y)
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic> Zs_, Zu_, Vs_, Vu_;  // (N x 3), (N x N)
  Eigen::VectorXd w_;                                                        // δ_i / T (N)
  Eigen::VectorXd x_;                                                        // the QP's answer (n)
  Vec2 f0_{Vec2::Zero()};
  planners::LipPlan previous_{};
};

}  // namespace stride::wmg
