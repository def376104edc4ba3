// The LIP's constants and state from stride's robot model (common/model), as stride-mpc takes
// them: M = the total mass, z0 = the nominal standing CoM height above the sole, l_h and l_t from
// the model's heel and toe frames; the CoM and its velocity from the composite CoM and J_com v.
#pragma once

#include <Eigen/Core>

#include "stride/model/model.hpp"
#include "stride/msg/messages.hpp"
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

/// The LipState of a RobotState: CoM and its velocity, the stance foot's sole position and yaw
/// (unwrapped near the torso yaw), the torso yaw (unwrapped near `yaw_hint`), and the gait.
[[nodiscard]] LipState observeLipState(LipObserver& observer, const msg::RobotState& state,
                                       const GaitClock& gait, double yaw_hint);

}  // namespace stride::planners
