// A LipPlan as the LocomotionPlan that stride-mpc publishes, so that the whole-body controller
// tracks a baseline's plan unchanged (the fields services/mpc/src/msg_conversion.cpp fills).
//
// Each knot holds the pendulum CoM (p, ṗ), a level torso Θ = (0, 0, ψ), Θ̇ = (0, 0, ψ̇), the stance
// foot c and the wrench on the robot at c: F = M (p̈ − a_g), a_g = (0, 0, −g), and the moment of F
// applied at the centre of pressure, m = (p_CoP − c) × F (zero when the CoP is the foot point, as
// for H-LIP's passive ankle). No DDS, no allocation.
#pragma once

#include <cstdint>

#include "stride/msg/messages.hpp"
#include "stride/planners/lip.hpp"

namespace stride::planners {

/// The knot's wrench [F; m] on the robot at the knot's stance foot, W.
[[nodiscard]] Eigen::Matrix<double, 6, 1> knotWrench(const LipKnot& knot, const LipModel& model);

/// Fills everything but the header (the caller sets sim_time_ns and source_id).
void writePlanMessage(const LipPlan& plan, const LipModel& model, double T_st,
                      std::uint64_t observation_seq, msg::LocomotionPlan& out);

/// The contact mode of a stance on `foot`.
[[nodiscard]] msg::ContactMode stanceContactMode(int foot);

[[nodiscard]] std::int64_t toNanoseconds(double seconds);

}  // namespace stride::planners
