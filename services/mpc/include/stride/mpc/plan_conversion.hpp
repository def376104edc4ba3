// The MPC's plan in the stack's neutral plan type (stride/interface/plan.hpp), which the
// whole-body controller tracks and stride::interface turns into a LocomotionPlan. No messages here.
#pragma once

#include <cstdint>

#include "stride/interface/plan.hpp"
#include "stride/mpc/mpc.hpp"

namespace stride::mpc {

/// The plan as knots x_k with u_k (the last knot repeats u_{N−1}), the contact schedule, the
/// current stance and the δc-adapted footholds, the solve statistics. The provenance fields
/// (observation seq/tick, next tick) are the caller's.
void toPlan(const MpcPlan& plan, double T_st, interface::Plan& out);
/// The inverse, for tests and tools; fields the neutral plan does not carry (the MpcStatus detail)
/// are reconstructed from stats.status and degraded.
[[nodiscard]] MpcPlan fromPlan(const interface::Plan& in);

[[nodiscard]] interface::SolveStatus toSolveStatus(qp::QpStatus status);
[[nodiscard]] qp::QpStatus fromSolveStatus(interface::SolveStatus status);

}  // namespace stride::mpc
