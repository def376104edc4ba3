// Pure conversions between the MPC library's types and the bus messages (stride::msg), in the
// style of OCS2's createXMsg/readXMsg pairs. No DDS, no allocation.
#pragma once

#include <cstdint>
#include <optional>

#include "stride/mpc/mpc.hpp"
#include "stride/msg/messages.hpp"

namespace stride::mpc {

/// Seconds of sim time to integer nanoseconds and back.
[[nodiscard]] std::int64_t toNanoseconds(double seconds);
[[nodiscard]] double toSeconds(std::int64_t nanoseconds);

/// The plan as a LocomotionPlan: knots x_k with u_k (the last knot repeats u_{N−1}), the contact
/// schedule, the current stance and the δc-adapted footholds, the solve statistics. The header is
/// left for the bus writer; observation_seq and observation_sim_time_ns come from the RobotState
/// the plan was solved from. stats.status is the QP status of this cycle's solve (SOLVE_NOT_RUN
/// when no solve ran, e.g. on invalid input); `degraded` marks a fallback plan.
void writePlanMessage(const MpcPlan& plan, double T_st, std::uint64_t observation_seq,
                      msg::LocomotionPlan& out);

/// The inverse of writePlanMessage, for the plan's users (the whole-body controller) and tests.
/// Fields the message does not carry (e.g. the MpcStatus detail) are reconstructed from
/// stats.status and degraded.
[[nodiscard]] MpcPlan readPlanMessage(const msg::LocomotionPlan& in);

[[nodiscard]] VelocityCommand readVelocityCommand(const msg::VelocityCommand& in);
void writeVelocityCommand(const VelocityCommand& command, msg::VelocityCommand& out);

/// The plane of a TerrainEstimate whose region centre is nearest to `near` (in x, y), or nullopt
/// when the estimate has no usable plane (zero or non-unit normal, z component ≤ 0).
[[nodiscard]] std::optional<TerrainPlane> readTerrainPlane(const msg::TerrainEstimate& in,
                                                           const Vec3& near);
void writeTerrainPlane(const TerrainPlane& plane, const Vec3& center, msg::TerrainPlane& out);

[[nodiscard]] msg::SolveStatus toSolveStatus(qp::QpStatus status);
[[nodiscard]] qp::QpStatus fromSolveStatus(msg::SolveStatus status);
[[nodiscard]] msg::ContactMode stanceContactMode(int stance_foot);

}  // namespace stride::mpc
