// The reduced-model closed loop the planners are proven on before the full robot: a 3-D linear
// inverted pendulum at height z0 above its stance foot, p̈_xy = λ² (p_xy − p_CoP) + F_ext / M,
// integrated exactly (closed form, the CoP and the push held over each 1 ms step).
//
// The CoP is what the ankle can impose: the plan's CoP at t clamped onto the stance foot's
// support (the line from heel to toe, ± cop_half_width across), or the foot point itself for a
// passive ankle. Touchdowns follow the fixed schedule; the swing foot lands at the latest plan's
// footstep for it. The planner runs every 1/plan_rate_hz on the simulator's state.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "stride/planners/lip.hpp"

namespace stride::planners {

struct LipPush {
  double start{0.0};         // s
  double duration{0.0};      // s
  Vec2 force{Vec2::Zero()};  // N, W, at the CoM
  [[nodiscard]] bool activeAt(double t) const { return t >= start && t < start + duration; }
};

struct LipScenario {
  std::string name{"run"};
  double duration{10.0};  // s
  double plan_rate_hz{50.0};
  double sim_dt{1e-3};
  VelocityCommand command{};
  double command_ramp{1.0};  // s to ramp the command from zero
  std::vector<LipPush> pushes{};
  bool passive_ankle{false};     // true: the CoP is the foot point (H-LIP); false: the plan's CoP
  double cop_half_width{0.005};  // m, the support across the line foot
  double step_width{0.2};        // m, initial distance between the feet (standing)
  Vec2 initial_com_offset{Vec2::Zero()};  // m, from the stance foot (the CoM starts over it)
  Vec2 initial_com_velocity{Vec2::Zero()};
  int initial_stance{kRightFoot};
  double fall_distance{0.5};  // m, horizontal CoM–foot distance at which the pendulum has fallen
};

struct LipSample {
  double t{0.0};
  Vec2 com{Vec2::Zero()}, com_velocity{Vec2::Zero()};
  Vec2 cop_planned{Vec2::Zero()}, cop_applied{Vec2::Zero()};
  Vec3 foot{Vec3::Zero()};
  int stance_foot{0};
  bool pushed{false};
};

struct LipTouchdown {
  double t{0.0};
  int foot{0};  // the foot that lands
  Vec3 position{Vec3::Zero()};
  // the pre-impact state of the stance that ended, in the heading frame, relative to its foot
  Vec2 pre_impact_position{Vec2::Zero()};  // (sagittal, lateral)
  Vec2 pre_impact_velocity{Vec2::Zero()};
  int ended_stance_foot{0};
};

struct LipRunResult {
  bool fell{false};
  double fall_time{0.0};
  int plans{0};
  int failed_plans{0};
  double max_total_time_s{0.0};
  double clamped_time{0.0};          // s during which the planned CoP lay outside the foot (> 1 mm)
  double max_cop_outside{0.0};       // m, the largest distance of the planned CoP outside the foot
  std::vector<LipSample> samples{};  // one per sim step
  std::vector<LipTouchdown> touchdowns{};
};

/// Runs the planner on the pendulum. The robot starts standing with the feet step_width apart,
/// the CoM over the stance foot (plus the offset), stance on initial_stance from t = 0.
[[nodiscard]] LipRunResult runLipClosedLoop(LipPlanner& planner, const LipModel& model,
                                            const LipScenario& scenario);

/// Mean velocity (x, y) over samples with t in [t0, t1].
[[nodiscard]] Vec2 meanVelocity(const LipRunResult& result, double t0, double t1);

/// Writes <stem>.csv (samples, every 10th) and <stem>_steps.csv.
void writeLipRunCsv(const LipRunResult& result, const std::filesystem::path& stem);

}  // namespace stride::planners
