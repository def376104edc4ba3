#include "stride/mpc/plan_conversion.hpp"

#include <algorithm>
#include <cmath>

namespace stride::mpc {

namespace ifc = stride::interface;

ifc::SolveStatus toSolveStatus(qp::QpStatus status) {
  switch (status) {
    case qp::QpStatus::kSolved:
      return ifc::SolveStatus::kSolved;
    case qp::QpStatus::kMaxIterations:
      return ifc::SolveStatus::kMaxIterations;
    case qp::QpStatus::kPrimalInfeasible:
      return ifc::SolveStatus::kPrimalInfeasible;
    case qp::QpStatus::kDualInfeasible:
      return ifc::SolveStatus::kDualInfeasible;
    case qp::QpStatus::kNumericalError:
      return ifc::SolveStatus::kNumericalError;
    case qp::QpStatus::kInvalidInput:
      return ifc::SolveStatus::kInvalidInput;
  }
  return ifc::SolveStatus::kNumericalError;
}

qp::QpStatus fromSolveStatus(ifc::SolveStatus status) {
  switch (status) {
    case ifc::SolveStatus::kSolved:
      return qp::QpStatus::kSolved;
    case ifc::SolveStatus::kMaxIterations:
      return qp::QpStatus::kMaxIterations;
    case ifc::SolveStatus::kPrimalInfeasible:
      return qp::QpStatus::kPrimalInfeasible;
    case ifc::SolveStatus::kDualInfeasible:
      return qp::QpStatus::kDualInfeasible;
    case ifc::SolveStatus::kNumericalError:
      return qp::QpStatus::kNumericalError;
    case ifc::SolveStatus::kInvalidInput:
    case ifc::SolveStatus::kNotRun:
      return qp::QpStatus::kInvalidInput;
  }
  return qp::QpStatus::kInvalidInput;
}

void toPlan(const MpcPlan& plan, double T_st, ifc::Plan& out) {
  out.horizon_start = ifc::toNanoseconds(plan.start_time);
  out.observation_time = out.horizon_start;
  out.knot_dt = plan.T_s;
  const int knots = std::min(plan.N + 1, ifc::kMaxKnots);
  out.knot_count = knots;
  for (int k = 0; k < ifc::kMaxKnots; ++k) {
    ifc::PlanKnot& knot = out.knots[static_cast<std::size_t>(k)];
    if (k >= knots) {
      knot = ifc::PlanKnot{};
      continue;
    }
    const StateVector& x = plan.x[static_cast<std::size_t>(k)];
    const int ku = std::min(k, plan.N - 1);  // the last knot repeats u_{N−1}
    const ControlVector& u = plan.u[static_cast<std::size_t>(ku)];
    knot.com_position = x.segment<3>(state::kPos);
    knot.com_velocity = x.segment<3>(state::kVel);
    knot.rpy = x.segment<3>(state::kRpy);
    knot.rpy_rate = x.segment<3>(state::kRpyRate);
    knot.foot_position = x.segment<3>(state::kFoot);
    knot.force = u.segment<3>(control::kForce);
    knot.moment = u.segment<3>(control::kMoment);
    knot.stance_foot = plan.stage_foot[static_cast<std::size_t>(ku)];
  }
  out.stance_foot = plan.gait.stance_foot;
  out.stance_duration = T_st;
  out.phase = std::clamp((plan.start_time - plan.gait.stance_start) / T_st, 0.0, 1.0);
  out.stance_start = ifc::toNanoseconds(plan.gait.stance_start);
  out.stance_end = ifc::toNanoseconds(plan.stance_end);
  out.current_stance.foot = plan.gait.stance_foot;
  out.current_stance.position = plan.x[0].segment<3>(state::kFoot);
  out.current_stance.yaw = plan.gait.stance_yaw;
  out.current_stance.normal = plan.terrain.normal;
  out.current_stance.touchdown = out.stance_start;
  out.current_stance.liftoff = out.stance_end;
  out.footstep_count = std::min(plan.footstep_count, ifc::kMaxFootsteps);
  for (int j = 0; j < ifc::kMaxFootsteps; ++j) {
    ifc::Footstep& f = out.footsteps[static_cast<std::size_t>(j)];
    if (j >= out.footstep_count) {
      f = ifc::Footstep{};
      continue;
    }
    const PlannedFootstep& p = plan.footsteps[static_cast<std::size_t>(j)];
    f.foot = p.foot;
    f.position = p.position;
    f.yaw = p.yaw;
    f.normal = plan.terrain.normal;
    f.touchdown = ifc::toNanoseconds(p.touchdown_time);
    f.liftoff = ifc::toNanoseconds(p.liftoff_time);
  }
  out.stats.status = plan.status == MpcStatus::kInvalidInput ? ifc::SolveStatus::kNotRun
                                                             : toSolveStatus(plan.qp_status);
  out.stats.iterations = std::max(0, plan.iterations);
  out.stats.solve_time_us = plan.solve_time_s * 1e6;
  out.stats.total_time_us = plan.total_time_s * 1e6;
  out.stats.objective = plan.objective;
  out.stats.primal_residual = plan.primal_residual;
  out.stats.dual_residual = plan.dual_residual;
  out.degraded = plan.degraded;
}

MpcPlan fromPlan(const ifc::Plan& in) {
  MpcPlan plan;
  plan.start_time = ifc::toSeconds(in.horizon_start);
  plan.T_s = in.knot_dt;
  const int knots = std::clamp(in.knot_count, 0, kMaxHorizon + 1);
  plan.N = std::max(0, knots - 1);
  for (int k = 0; k < knots; ++k) {
    const ifc::PlanKnot& knot = in.knots[static_cast<std::size_t>(k)];
    StateVector& x = plan.x[static_cast<std::size_t>(k)];
    x.segment<3>(state::kPos) = knot.com_position;
    x.segment<3>(state::kVel) = knot.com_velocity;
    x.segment<3>(state::kRpy) = knot.rpy;
    x.segment<3>(state::kRpyRate) = knot.rpy_rate;
    x.segment<3>(state::kFoot) = knot.foot_position;
    if (k < plan.N) {
      ControlVector& u = plan.u[static_cast<std::size_t>(k)];
      u.segment<3>(control::kForce) = knot.force;
      u.segment<3>(control::kMoment) = knot.moment;
      plan.stage_foot[static_cast<std::size_t>(k)] =
          knot.stance_foot == kLeftFoot ? kLeftFoot : kRightFoot;
    }
  }
  plan.gait.stance_foot = in.current_stance.foot;
  plan.gait.stance_start = ifc::toSeconds(in.stance_start);
  plan.gait.stance_yaw = in.current_stance.yaw;
  plan.stance_end = ifc::toSeconds(in.stance_end);
  plan.terrain.normal = in.current_stance.normal;
  plan.terrain.offset = plan.terrain.normal.dot(in.current_stance.position);
  plan.footstep_count = std::clamp(in.footstep_count, 0, kMaxFootsteps);
  for (int j = 0; j < plan.footstep_count; ++j) {
    const ifc::Footstep& f = in.footsteps[static_cast<std::size_t>(j)];
    PlannedFootstep& p = plan.footsteps[static_cast<std::size_t>(j)];
    p.foot = f.foot;
    p.position = f.position;
    p.yaw = f.yaw;
    p.touchdown_time = ifc::toSeconds(f.touchdown);
    p.liftoff_time = ifc::toSeconds(f.liftoff);
    p.stage = plan.T_s > 0.0
                  ? std::max(1, static_cast<int>(std::floor(
                                    (p.touchdown_time - plan.start_time) / plan.T_s + 0.5 + 1e-9)))
                  : -1;
  }
  plan.qp_status = fromSolveStatus(in.stats.status);
  plan.iterations = in.stats.iterations;
  plan.solve_time_s = in.stats.solve_time_us * 1e-6;
  plan.total_time_s = in.stats.total_time_us * 1e-6;
  plan.objective = in.stats.objective;
  plan.primal_residual = in.stats.primal_residual;
  plan.dual_residual = in.stats.dual_residual;
  plan.degraded = in.degraded;
  if (in.stats.status == ifc::SolveStatus::kNotRun) {
    plan.status = MpcStatus::kInvalidInput;
  } else if (in.stats.status == ifc::SolveStatus::kSolved && !in.degraded) {
    plan.status = MpcStatus::kSolved;
  } else {
    plan.status = MpcStatus::kShiftedPrevious;
  }
  plan.valid = knots > 0;
  return plan;
}

}  // namespace stride::mpc
