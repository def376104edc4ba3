#include "stride/planners/plan_message.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace stride::planners {

namespace {

void put(const Vec3& v, std::array<double, 3>& out) { out = {v.x(), v.y(), v.z()}; }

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

void writeFootstep(int foot, const Vec3& position, double yaw, double touchdown, double liftoff,
                   msg::Footstep& out) {
  out.foot = static_cast<std::uint32_t>(foot);
  put(position, out.position);
  out.yaw = yaw;
  out.surface_normal = {0.0, 0.0, 1.0};  // the LIP planners walk on flat ground
  out.touchdown_time_ns = toNanoseconds(touchdown);
  out.liftoff_time_ns = toNanoseconds(liftoff);
}

}  // namespace

std::int64_t toNanoseconds(double seconds) { return std::llround(seconds * 1e9); }

msg::ContactMode stanceContactMode(int foot) {
  return foot == kRightFoot ? msg::ContactMode::CONTACT_RIGHT_STANCE
                            : msg::ContactMode::CONTACT_LEFT_STANCE;
}

Eigen::Matrix<double, 6, 1> knotWrench(const LipKnot& knot, const LipModel& model) {
  Eigen::Matrix<double, 6, 1> u;
  const Vec3 F = model.mass * (knot.com_acceleration + Vec3(0.0, 0.0, model.gravity));
  u.head<3>() = F;
  u.tail<3>() = (knot.cop - knot.foot).cross(F);
  return u;
}

void writePlanMessage(const LipPlan& plan, const LipModel& model, double T_st,
                      std::uint64_t observation_seq, msg::LocomotionPlan& out) {
  out.observation_seq = observation_seq;
  out.observation_sim_time_ns = toNanoseconds(plan.observation_time);
  out.horizon_start_ns = toNanoseconds(plan.start_time);
  out.knot_dt = plan.knot_dt;
  const int n = std::clamp(plan.knot_count, 0, static_cast<int>(out.knots.size()));
  out.knot_count = static_cast<std::uint32_t>(n);
  for (int k = 0; k < static_cast<int>(out.knots.size()); ++k) {
    msg::SrbKnot& m = out.knots[static_cast<std::size_t>(k)];
    if (k >= n) {
      m = msg::SrbKnot{};
      continue;
    }
    const LipKnot& knot = plan.knots[static_cast<std::size_t>(k)];
    put(knot.com, m.com_position);
    put(knot.com_velocity, m.com_velocity);
    m.rpy = {0.0, 0.0, knot.yaw};
    m.rpy_rate = {0.0, 0.0, knot.yaw_rate};
    put(knot.foot, m.foot_position);
    const Eigen::Matrix<double, 6, 1> u = knotWrench(knot, model);
    put(u.head<3>(), m.force);
    put(u.tail<3>(), m.moment);
    m.contact_mode = stanceContactMode(knot.stance_foot);
  }
  out.contact_mode = stanceContactMode(plan.stance_foot);
  out.stance_duration = T_st;
  out.phase = std::clamp((plan.observation_time - plan.stance_start) / T_st, 0.0, 1.0);
  out.stance_start_ns = toNanoseconds(plan.stance_start);
  out.stance_end_ns = toNanoseconds(plan.stance_end);
  writeFootstep(plan.stance_foot, plan.stance_position, plan.stance_yaw, plan.stance_start,
                plan.stance_end, out.current_stance);
  const int nf = std::clamp(plan.footstep_count, 0, static_cast<int>(out.next_footsteps.size()));
  out.next_footstep_count = static_cast<std::uint32_t>(nf);
  for (int j = 0; j < static_cast<int>(out.next_footsteps.size()); ++j) {
    msg::Footstep& f = out.next_footsteps[static_cast<std::size_t>(j)];
    if (j >= nf) {
      f = msg::Footstep{};
      continue;
    }
    const LipFootstep& p = plan.footsteps[static_cast<std::size_t>(j)];
    writeFootstep(p.foot, p.position, p.yaw, p.touchdown_time, p.liftoff_time, f);
  }
  out.stats.status = toSolveStatus(plan.qp_status);
  out.stats.iterations = static_cast<std::uint32_t>(std::max(0, plan.iterations));
  out.stats.solve_time_us = plan.solve_time_s * 1e6;
  out.stats.total_time_us = plan.total_time_s * 1e6;
  out.stats.objective = plan.objective;
  out.stats.primal_residual = plan.primal_residual;
  out.stats.dual_residual = plan.dual_residual;
  out.degraded = plan.degraded;
}

}  // namespace stride::planners
