#include "stride/planners/plan_message.hpp"

#include <Eigen/Geometry>
#include <algorithm>

namespace stride::planners {

namespace ifc = stride::interface;

namespace {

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

ifc::Footstep footstep(int foot, const Vec3& position, double yaw, double touchdown,
                       double liftoff) {
  ifc::Footstep f;
  f.foot = foot;
  f.position = position;
  f.yaw = yaw;
  f.normal = Vec3::UnitZ();  // the LIP planners walk on flat ground
  f.touchdown = ifc::toNanoseconds(touchdown);
  f.liftoff = ifc::toNanoseconds(liftoff);
  return f;
}

}  // namespace

Eigen::Matrix<double, 6, 1> knotWrench(const LipKnot& knot, const LipModel& model,
                                       const Vec3& external_force) {
  Eigen::Matrix<double, 6, 1> u;
  const Vec3 F =
      model.mass * (knot.com_acceleration + Vec3(0.0, 0.0, model.gravity)) - external_force;
  u.head<3>() = F;
  u.tail<3>() = (knot.cop - knot.foot).cross(F);
  return u;
}

void toPlan(const LipPlan& plan, const LipModel& model, double T_st, const Vec3& external_force,
            ifc::Plan& out) {
  out.horizon_start = ifc::toNanoseconds(plan.start_time);
  out.knot_dt = plan.knot_dt;
  const int n = std::clamp(plan.knot_count, 0, ifc::kMaxKnots);
  out.knot_count = n;
  for (int k = 0; k < ifc::kMaxKnots; ++k) {
    ifc::PlanKnot& m = out.knots[static_cast<std::size_t>(k)];
    if (k >= n) {
      m = ifc::PlanKnot{};
      continue;
    }
    const LipKnot& knot = plan.knots[static_cast<std::size_t>(k)];
    m.com_position = knot.com;
    m.com_velocity = knot.com_velocity;
    m.rpy = Vec3(0.0, 0.0, knot.yaw);
    m.rpy_rate = Vec3(0.0, 0.0, knot.yaw_rate);
    m.foot_position = knot.foot;
    const Eigen::Matrix<double, 6, 1> u = knotWrench(knot, model, external_force);
    m.force = u.head<3>();
    m.moment = u.tail<3>();
    m.stance_foot = knot.stance_foot;
  }
  out.stance_foot = plan.stance_foot;
  out.stance_duration = T_st;
  out.phase = std::clamp((plan.observation_time - plan.stance_start) / T_st, 0.0, 1.0);
  out.stance_start = ifc::toNanoseconds(plan.stance_start);
  out.stance_end = ifc::toNanoseconds(plan.stance_end);
  out.current_stance = footstep(plan.stance_foot, plan.stance_position, plan.stance_yaw,
                                plan.stance_start, plan.stance_end);
  const int nf = std::clamp(plan.footstep_count, 0, ifc::kMaxFootsteps);
  out.footstep_count = nf;
  for (int j = 0; j < ifc::kMaxFootsteps; ++j) {
    const LipFootstep& p = plan.footsteps[static_cast<std::size_t>(j)];
    out.footsteps[static_cast<std::size_t>(j)] =
        j < nf ? footstep(p.foot, p.position, p.yaw, p.touchdown_time, p.liftoff_time)
               : ifc::Footstep{};
  }
  out.stats.status = toSolveStatus(plan.qp_status);
  out.stats.iterations = std::max(0, plan.iterations);
  out.stats.solve_time_us = plan.solve_time_s * 1e6;
  out.stats.total_time_us = plan.total_time_s * 1e6;
  out.stats.objective = plan.objective;
  out.stats.primal_residual = plan.primal_residual;
  out.stats.dual_residual = plan.dual_residual;
  out.degraded = plan.degraded;
}

}  // namespace stride::planners
