#include "stride/mpc/msg_conversion.hpp"

#include <algorithm>
#include <cmath>

namespace stride::mpc {

namespace {

template <class Vec>
void put(const Vec& v, std::array<double, 3>& out) {
  out = {v(0), v(1), v(2)};
}
Vec3 get(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

void writeFootstep(int foot, const Vec3& position, double yaw, const Vec3& normal, double touchdown,
                   double liftoff, msg::Footstep& out) {
  out.foot = static_cast<std::uint32_t>(foot);
  put(position, out.position);
  out.yaw = yaw;
  put(normal, out.surface_normal);
  out.touchdown_time_ns = toNanoseconds(touchdown);
  out.liftoff_time_ns = toNanoseconds(liftoff);
}

}  // namespace

std::int64_t toNanoseconds(double seconds) { return std::llround(seconds * 1e9); }
double toSeconds(std::int64_t nanoseconds) { return static_cast<double>(nanoseconds) * 1e-9; }

msg::SolveStatus toSolveStatus(qp::QpStatus status) {
  switch (status) {
    case qp::QpStatus::kSolved:
      return msg::SolveStatus::SOLVE_SOLVED;
    case qp::QpStatus::kMaxIterations:
      return msg::SolveStatus::SOLVE_MAX_ITERATIONS;
    case qp::QpStatus::kPrimalInfeasible:
      return msg::SolveStatus::SOLVE_PRIMAL_INFEASIBLE;
    case qp::QpStatus::kDualInfeasible:
      return msg::SolveStatus::SOLVE_DUAL_INFEASIBLE;
    case qp::QpStatus::kNumericalError:
      return msg::SolveStatus::SOLVE_NUMERICAL_ERROR;
    case qp::QpStatus::kInvalidInput:
      return msg::SolveStatus::SOLVE_INVALID_INPUT;
  }
  return msg::SolveStatus::SOLVE_NUMERICAL_ERROR;
}

qp::QpStatus fromSolveStatus(msg::SolveStatus status) {
  switch (status) {
    case msg::SolveStatus::SOLVE_SOLVED:
      return qp::QpStatus::kSolved;
    case msg::SolveStatus::SOLVE_MAX_ITERATIONS:
      return qp::QpStatus::kMaxIterations;
    case msg::SolveStatus::SOLVE_PRIMAL_INFEASIBLE:
      return qp::QpStatus::kPrimalInfeasible;
    case msg::SolveStatus::SOLVE_DUAL_INFEASIBLE:
      return qp::QpStatus::kDualInfeasible;
    case msg::SolveStatus::SOLVE_NUMERICAL_ERROR:
      return qp::QpStatus::kNumericalError;
    case msg::SolveStatus::SOLVE_INVALID_INPUT:
    case msg::SolveStatus::SOLVE_NOT_RUN:
      return qp::QpStatus::kInvalidInput;
  }
  return qp::QpStatus::kInvalidInput;
}

msg::ContactMode stanceContactMode(int stance_foot) {
  return stance_foot == kRightFoot ? msg::ContactMode::CONTACT_RIGHT_STANCE
                                   : msg::ContactMode::CONTACT_LEFT_STANCE;
}

void writePlanMessage(const MpcPlan& plan, double T_st, std::uint64_t observation_seq,
                      msg::LocomotionPlan& out) {
  out.observation_seq = observation_seq;
  out.observation_sim_time_ns = toNanoseconds(plan.start_time);
  out.horizon_start_ns = toNanoseconds(plan.start_time);
  out.knot_dt = plan.T_s;
  const int knots = std::min(plan.N + 1, static_cast<int>(out.knots.size()));
  out.knot_count = static_cast<std::uint32_t>(knots);
  for (int k = 0; k < static_cast<int>(out.knots.size()); ++k) {
    msg::SrbKnot& knot = out.knots[static_cast<std::size_t>(k)];
    if (k >= knots) {
      knot = msg::SrbKnot{};
      continue;
    }
    const StateVector& x = plan.x[static_cast<std::size_t>(k)];
    const int ku = std::min(k, plan.N - 1);  // the last knot repeats u_{N−1}
    const ControlVector& u = plan.u[static_cast<std::size_t>(ku)];
    put(x.segment<3>(state::kPos), knot.com_position);
    put(x.segment<3>(state::kVel), knot.com_velocity);
    put(x.segment<3>(state::kRpy), knot.rpy);
    put(x.segment<3>(state::kRpyRate), knot.rpy_rate);
    put(x.segment<3>(state::kFoot), knot.foot_position);
    put(u.segment<3>(control::kForce), knot.force);
    put(u.segment<3>(control::kMoment), knot.moment);
    knot.contact_mode = stanceContactMode(plan.stage_foot[static_cast<std::size_t>(ku)]);
  }
  out.contact_mode = stanceContactMode(plan.gait.stance_foot);
  out.stance_duration = T_st;
  out.phase = std::clamp((plan.start_time - plan.gait.stance_start) / T_st, 0.0, 1.0);
  out.stance_start_ns = toNanoseconds(plan.gait.stance_start);
  out.stance_end_ns = toNanoseconds(plan.stance_end);
  writeFootstep(plan.gait.stance_foot, plan.x[0].segment<3>(state::kFoot), plan.gait.stance_yaw,
                plan.terrain.normal, plan.gait.stance_start, plan.stance_end, out.current_stance);
  out.next_footstep_count = static_cast<std::uint32_t>(plan.footstep_count);
  for (int j = 0; j < kMaxFootsteps; ++j) {
    msg::Footstep& f = out.next_footsteps[static_cast<std::size_t>(j)];
    if (j >= plan.footstep_count) {
      f = msg::Footstep{};
      continue;
    }
    const PlannedFootstep& p = plan.footsteps[static_cast<std::size_t>(j)];
    writeFootstep(p.foot, p.position, p.yaw, plan.terrain.normal, p.touchdown_time, p.liftoff_time,
                  f);
  }
  out.stats.status = plan.status == MpcStatus::kInvalidInput ? msg::SolveStatus::SOLVE_NOT_RUN
                                                             : toSolveStatus(plan.qp_status);
  out.stats.iterations = static_cast<std::uint32_t>(std::max(0, plan.iterations));
  out.stats.solve_time_us = plan.solve_time_s * 1e6;
  out.stats.total_time_us = plan.total_time_s * 1e6;
  out.stats.objective = plan.objective;
  out.stats.primal_residual = plan.primal_residual;
  out.stats.dual_residual = plan.dual_residual;
  out.degraded = plan.degraded;
}

MpcPlan readPlanMessage(const msg::LocomotionPlan& in) {
  MpcPlan plan;
  plan.start_time = toSeconds(in.horizon_start_ns);
  plan.T_s = in.knot_dt;
  const int knots = std::clamp(static_cast<int>(in.knot_count), 0, kMaxHorizon + 1);
  plan.N = std::max(0, knots - 1);
  for (int k = 0; k < knots; ++k) {
    const msg::SrbKnot& knot = in.knots[static_cast<std::size_t>(k)];
    StateVector& x = plan.x[static_cast<std::size_t>(k)];
    x.segment<3>(state::kPos) = get(knot.com_position);
    x.segment<3>(state::kVel) = get(knot.com_velocity);
    x.segment<3>(state::kRpy) = get(knot.rpy);
    x.segment<3>(state::kRpyRate) = get(knot.rpy_rate);
    x.segment<3>(state::kFoot) = get(knot.foot_position);
    if (k < plan.N) {
      ControlVector& u = plan.u[static_cast<std::size_t>(k)];
      u.segment<3>(control::kForce) = get(knot.force);
      u.segment<3>(control::kMoment) = get(knot.moment);
      plan.stage_foot[static_cast<std::size_t>(k)] =
          knot.contact_mode == msg::ContactMode::CONTACT_LEFT_STANCE ? kLeftFoot : kRightFoot;
    }
  }
  plan.gait.stance_foot = static_cast<int>(in.current_stance.foot);
  plan.gait.stance_start = toSeconds(in.stance_start_ns);
  plan.gait.stance_yaw = in.current_stance.yaw;
  plan.stance_end = toSeconds(in.stance_end_ns);
  plan.terrain.normal = get(in.current_stance.surface_normal);
  plan.terrain.offset = plan.terrain.normal.dot(get(in.current_stance.position));
  plan.footstep_count = std::clamp(static_cast<int>(in.next_footstep_count), 0, kMaxFootsteps);
  for (int j = 0; j < plan.footstep_count; ++j) {
    const msg::Footstep& f = in.next_footsteps[static_cast<std::size_t>(j)];
    PlannedFootstep& p = plan.footsteps[static_cast<std::size_t>(j)];
    p.foot = static_cast<int>(f.foot);
    p.position = get(f.position);
    p.yaw = f.yaw;
    p.touchdown_time = toSeconds(f.touchdown_time_ns);
    p.liftoff_time = toSeconds(f.liftoff_time_ns);
    p.stage = plan.T_s > 0.0 ? static_cast<int>(std::floor(
                                   (p.touchdown_time - plan.start_time) / plan.T_s + 0.5 + 1e-9))
                             : -1;
    p.stage = std::max(1, p.stage);
  }
  plan.qp_status = fromSolveStatus(in.stats.status);
  plan.iterations = static_cast<int>(in.stats.iterations);
  plan.solve_time_s = in.stats.solve_time_us * 1e-6;
  plan.total_time_s = in.stats.total_time_us * 1e-6;
  plan.objective = in.stats.objective;
  plan.primal_residual = in.stats.primal_residual;
  plan.dual_residual = in.stats.dual_residual;
  plan.degraded = in.degraded;
  if (in.stats.status == msg::SolveStatus::SOLVE_NOT_RUN) {
    plan.status = MpcStatus::kInvalidInput;
  } else if (in.stats.status == msg::SolveStatus::SOLVE_SOLVED && !in.degraded) {
    plan.status = MpcStatus::kSolved;
  } else {
    plan.status = MpcStatus::kShiftedPrevious;
  }
  plan.valid = knots > 0;
  return plan;
}

VelocityCommand readVelocityCommand(const msg::VelocityCommand& in) {
  return {in.vx, in.vy, in.yaw_rate};
}

void writeVelocityCommand(const VelocityCommand& command, msg::VelocityCommand& out) {
  out.vx = command.vx;
  out.vy = command.vy;
  out.yaw_rate = command.yaw_rate;
}

std::optional<TerrainPlane> readTerrainPlane(const msg::TerrainEstimate& in, const Vec3& near) {
  std::optional<TerrainPlane> best;
  double best_distance = 0.0;
  const auto count = std::min<std::size_t>(in.plane_count, in.planes.size());
  for (std::size_t i = 0; i < count; ++i) {
    const msg::TerrainPlane& p = in.planes[i];
    const Vec3 n = get(p.normal);
    if (!n.allFinite() || !std::isfinite(p.offset) || std::abs(n.norm() - 1.0) > 1e-3 ||
        n.z() < 0.1) {
      continue;
    }
    const double d = (get(p.center) - near).head<2>().norm();
    if (!best || d < best_distance) {
      best = TerrainPlane{n, p.offset};
      best_distance = d;
    }
  }
  return best;
}

void writeTerrainPlane(const TerrainPlane& plane, const Vec3& center, msg::TerrainPlane& out) {
  put(plane.normal, out.normal);
  out.offset = plane.offset;
  put(center, out.center);
}

}  // namespace stride::mpc
