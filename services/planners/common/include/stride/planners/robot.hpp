// The LIP's constants and state from stride's robot model (common/model), as stride-mpc takes
// them: M = the total mass, z0 = the nominal standing CoM height above the sole, l_h and l_t from
// the model's heel and toe frames; the CoM and its velocity from the composite CoM and J_com v.
#pragma once

#include <Eigen/Core>

#include "stride/interface/state.hpp"
#include "stride/model/model.hpp"
#include "stride/planners/lip.hpp"

namespace stride::planners {

[[nodiscard]] LipModel lipModelFromRobot(const model::RobotModel& robot);

/// Scratch for observeLipState, sized once for the model (no allocation per call).
struct LipObserver {
  explicit LipObserver(const model::RobotModel& robot);
  const model::RobotModel& robot;
  model::RobotData data;
  Eigen::VectorXd q, v;  // (nq), (nv)
};

/// The LipState of a measured state: CoM and its velocity, the sole position and yaw of
/// `stance_foot` (unwrapped near the torso yaw), the torso yaw (unwrapped near `yaw_hint`); the
/// stance start is the caller's.
[[nodiscard]] LipState observeLipState(LipObserver& observer, const interface::MeasuredState& state,
                                       int stance_foot, double yaw_hint);

}  // namespace stride::planners
