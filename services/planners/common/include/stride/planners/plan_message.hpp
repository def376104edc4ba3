// A LipPlan as the neutral plan every planner publishes (stride/interface/plan.hpp; the protocol's
// one conversion then makes the LocomotionPlan), so that the whole-body controller tracks a
// baseline's plan unchanged.
//
// Each knot holds the pendulum CoM (p, ṗ), a level torso Θ = (0, 0, ψ), Θ̇ = (0, 0, ψ̇), the stance
// foot c and the wrench on the robot at c: F = M (p̈ − a_g), a_g = (0, 0, −g), and the moment of F
// applied at the centre of pressure, m = (p_CoP − c) × F (zero when the CoP is the foot point, as
// for H-LIP's passive ankle). No DDS, no allocation.
#pragma once

#include <cstdint>

#include "stride/interface/plan.hpp"
#include "stride/planners/lip.hpp"

namespace stride::planners {

/// The knot's contact wrench [F; m] on the robot at the knot's stance foot, W: F = M (p̈ − a_g)
/// less the external force the plan was made with, m = (p_CoP − c) × F.
[[nodiscard]] Eigen::Matrix<double, 6, 1> knotWrench(const LipKnot& knot, const LipModel& model,
                                                     const Vec3& external_force = Vec3::Zero());

/// Fills everything but the provenance (observation_seq, _tick, _time, next_observation_tick),
/// which the node sets from the state it planned from.
void toPlan(const LipPlan& plan, const LipModel& model, double T_st, const Vec3& external_force,
            interface::Plan& out);

}  // namespace stride::planners
