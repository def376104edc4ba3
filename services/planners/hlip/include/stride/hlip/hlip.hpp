// H-LIP stepping (Xiong & Ames 2022, "3-D underactuated bipedal walking via H-LIP based gait
// synthesis and stepping stabilization"), the paper's "LIP" baseline: a passive ankle, so the
// plan asks for no ankle moment (the CoP is the stance foot point), and the only control is the
// step.
//
// Hybrid LIP with a single-support phase of T = T_SSP and T_DSP = 0: per horizontal axis of the
// heading frame, X = (p, v) is the CoM relative to the stance foot and its velocity just before
// impact, u the step (new foot − old foot). At impact p⁺ = p⁻ − u, v⁺ = v⁻; over the stance
// X(T) = e^{A_c T} X⁺, A_c = [[0, 1], [λ², 0]]. Hence the step-to-step dynamics (paper eq. 9)
//
//   X_{k+1} = A X_k + B u_k,   A = e^{A_c T},   B = −A e₁.
//
// Orbits: period-1 sagittally (u* = v_d T), period-2 laterally (steps u_this = ±w + v_d T and
// u_prev = ∓w + v_d T alternate). Stepping stabilization: u = u* + K (X⁻ − X*), with X⁻ the
// pre-impact state predicted every tick from the current state (closed-form flow to the end of
// the stance) and the deadbeat gain K = [1, coth(λT)/λ], which makes A + BK nilpotent: an error
// is gone after two steps (after one when only the position is off).
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>

#include "stride/planners/lip.hpp"

namespace stride::hlip {

using planners::Vec2;
using planners::Vec3;
using Mat2 = Eigen::Matrix2d;
using Gain = Eigen::RowVector2d;

struct HlipSettings {
  double T_SSP{0.38};       // single-support (stance) duration, s (the paper's T_st)
  double z0{0.0};           // CoM height above the sole, m; 0 = the model's nominal height
  double step_width{0.2};   // w: lateral period-2 orbit, the feet alternate ±w about the path, m
  bool deadbeat{true};      // K = [1, coth(λT)/λ]; false: K = K_manual
  Gain K_manual{1.0, 0.0};  // used when deadbeat is false
  Vec2 dc_max{0.5, 0.4};    // |step| bounds (sagittal, lateral) in the heading frame, m
  double w_min{0.08};       // the landing foot stays this far on its own side, m
  double rate_hz{50.0};     // stride-hlip's planning rate
  // not in Xiong & Ames: plan with the controller's estimate of the external force (GaitState),
  // as the MPC does with its wrench (docs/experiments.md)
  bool use_external_force_estimate{false};
};

[[nodiscard]] HlipSettings loadHlipSettings(const std::filesystem::path& path);
void validateHlipSettings(const HlipSettings& settings, const std::string& source = "settings");

/// The step-to-step map X_{k+1} = A X_k + B u_k of one axis.
struct StepToStep {
  Mat2 A{Mat2::Identity()};
  Vec2 B{Vec2::Zero()};
};
[[nodiscard]] StepToStep stepToStep(double lambda, double T);
/// The deadbeat gain K = [1, coth(λT)/λ].
[[nodiscard]] Gain deadbeatGain(double lambda, double T);
/// Pre-impact state of the period-1 orbit with step u: X* = (I − A)⁻¹ B u.
[[nodiscard]] Vec2 period1Orbit(const StepToStep& s, double u);
/// Pre-impact state at the end of a stance that began with step u_prev and ends with step u_this
/// on the period-2 orbit: X* = A (A X* + B u_this) + B u_prev, i.e. (I − A²) X* = A B u_this + B
/// u_prev.
[[nodiscard]] Vec2 period2Orbit(const StepToStep& s, double u_this, double u_prev);

class HlipPlanner final : public planners::LipPlanner {
 public:
  HlipPlanner(const HlipSettings& settings, const planners::LipModel& model);

  [[nodiscard]] std::string_view name() const override { return "hlip"; }
  [[nodiscard]] double stanceDuration() const override { return settings_.T_SSP; }
  [[nodiscard]] bool usesExternalForceEstimate() const override {
    return settings_.use_external_force_estimate;
  }
  [[nodiscard]] bool plan(const planners::LipState& state, const planners::VelocityCommand& command,
                          planners::LipPlan& out) override;

  [[nodiscard]] const HlipSettings& settings() const { return settings_; }
  [[nodiscard]] const planners::LipModel& model() const { return model_; }
  [[nodiscard]] double lambda() const { return lambda_; }
  [[nodiscard]] const Gain& gain() const { return K_; }

  /// The step (sagittal, lateral in the heading frame) that the stabilizer takes at the end of a
  /// stance on `stance_foot`, from the predicted pre-impact state X⁻ = (p⁻, v⁻) per axis.
  [[nodiscard]] Vec2 step(const Vec2& p_minus, const Vec2& v_minus, int stance_foot,
                          const planners::VelocityCommand& command) const;

 private:
  HlipSettings settings_;
  planners::LipModel model_;
  double lambda_{0.0};
  StepToStep s2s_{};
  Gain K_{Gain::Zero()};
};

}  // namespace stride::hlip
