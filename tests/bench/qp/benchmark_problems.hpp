// Generators of the two representative QPs that tests/data/qp_*.json hold (see docs/qp.md).
#pragma once

#include "stride/qp/types.hpp"

namespace stride::qp::bench {

/// The paper's convex MPC (Sec. III-B..G) at a walking state mid-stance on the right foot:
/// N = 14 stages of T_s = 0.04 s, the augmented SRB state (15) and the wrench (6) per stage,
/// variables [u_0, x_1, …, u_13, x_14, δc_1, δc_2] (n = 300); one touchdown in the horizon
/// (η_5 = 1); line-foot wrench cone (11 rows + m_x = 0 per stage), leg-extension big-M rows for
/// k = 1..N_le, step-size bounds, the terrain-plane equality on a 5° slope; Table I weights and
/// decay rates.
SparseQpProblem makeMpcMidstanceQp();

/// The task-space QP (Sec. III-H) of the MIT Humanoid in double support, from stride's URDF:
/// variables [q̈ (24), τ (18), u_right (6), u_left (6)], the floating-base dynamics and contact
/// equalities, m_x = 0 per foot, the line-foot wrench cones, torque and acceleration bounds;
/// torso, angular-momentum, posture and regularization tasks with Table II weights.
DenseQpProblem makeTscDoubleSupportQp();

}  // namespace stride::qp::bench
