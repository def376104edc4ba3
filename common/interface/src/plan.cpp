#include "stride/interface/plan.hpp"

#include <algorithm>
#include <cmath>

#include "vectors.hpp"

namespace stride::interface {

namespace {

using detail::get;
using detail::put;

msg::SolveStatus toMessage(SolveStatus s) {
  switch (s) {
    case SolveStatus::kSolved:
      return msg::SolveStatus::SOLVE_SOLVED;
    case SolveStatus::kMaxIterations:
      return msg::SolveStatus::SOLVE_MAX_ITERATIONS;
    case SolveStatus::kPrimalInfeasible:
      return msg::SolveStatus::SOLVE_PRIMAL_INFEASIBLE;
    case SolveStatus::kDualInfeasible:
      return msg::SolveStatus::SOLVE_DUAL_INFEASIBLE;
    case SolveStatus::kNumericalError:
      return msg::SolveStatus::SOLVE_NUMERICAL_ERROR;
    case SolveStatus::kInvalidInput:
      return msg::SolveStatus::SOLVE_INVALID_INPUT;
    case SolveStatus::kNotRun:
      break;
  }
  return msg::SolveStatus::SOLVE_NOT_RUN;
}

SolveStatus fromMessage(msg::SolveStatus s) {
  switch (s) {
    case msg::SolveStatus::SOLVE_SOLVED:
      return SolveStatus::kSolved;
    case msg::SolveStatus::SOLVE_MAX_ITERATIONS:
      return SolveStatus::kMaxIterations;
    case msg::SolveStatus::SOLVE_PRIMAL_INFEASIBLE:
      return SolveStatus::kPrimalInfeasible;
    case msg::SolveStatus::SOLVE_DUAL_INFEASIBLE:
      return SolveStatus::kDualInfeasible;
    case msg::SolveStatus::SOLVE_NUMERICAL_ERROR:
      return SolveStatus::kNumericalError;
    case msg::SolveStatus::SOLVE_INVALID_INPUT:
      return SolveStatus::kInvalidInput;
    case msg::SolveStatus::SOLVE_NOT_RUN:
      break;
  }
  return SolveStatus::kNotRun;
}

void writeFootstep(const Footstep& in, msg::Footstep& out) {
  out.foot = static_cast<std::uint32_t>(std::clamp(in.foot, 0, 1));
  put(in.position, out.position);
  out.yaw = in.yaw;
  put(in.normal, out.surface_normal);
  out.touchdown_time_ns = in.touchdown;
  out.liftoff_time_ns = in.liftoff;
}

void readFootstep(const msg::Footstep& in, Footstep& out) {
  out.foot = in.foot == 1 ? 1 : 0;
  out.position = get(in.position);
  out.yaw = in.yaw;
  out.normal = get(in.surface_normal);
  out.touchdown = in.touchdown_time_ns;
  out.liftoff = in.liftoff_time_ns;
}

}  // namespace

msg::ContactMode stanceContactMode(int stance_foot) {
  switch (stance_foot) {
    case 0:
      return msg::ContactMode::CONTACT_RIGHT_STANCE;
    case 1:
      return msg::ContactMode::CONTACT_LEFT_STANCE;
    default:
      return msg::ContactMode::CONTACT_DOUBLE_SUPPORT;
  }
}

int stanceFootOf(msg::ContactMode mode) {
  switch (mode) {
    case msg::ContactMode::CONTACT_RIGHT_STANCE:
      return 0;
    case msg::ContactMode::CONTACT_LEFT_STANCE:
      return 1;
    default:
      return kDoubleSupport;
  }
}

TimeNs Plan::horizonEnd() const { return horizon_start + toNanoseconds(knot_count * knot_dt); }

int Plan::knotAt(TimeNs t) const {
  if (knot_count <= 0 || !(knot_dt > 0.0)) return -1;
  const double s = toSeconds(t - horizon_start) / knot_dt;
  // a tiny tolerance so that t exactly on a knot's time (up to the ns rounding) selects that knot
  const int k = static_cast<int>(std::floor(s + 1e-9));
  return std::clamp(k, 0, knot_count - 1);
}

int Plan::knotAt(TimeNs t, int stance) const {
  const int k = knotAt(t);
  if (k < 0 || knots[static_cast<std::size_t>(k)].stance_foot == stance) return k;
  // the nearest knot planned for this stance, searching both ways
  for (int d = 1; d < knot_count; ++d) {
    const int later = k + d, earlier = k - d;
    if (later < knot_count && knots[static_cast<std::size_t>(later)].stance_foot == stance)
      return later;
    if (earlier >= 0 && knots[static_cast<std::size_t>(earlier)].stance_foot == stance)
      return earlier;
  }
  return -1;
}

const Footstep* Plan::footstepFor(int foot) const {
  for (int j = 0; j < std::min(footstep_count, kMaxFootsteps); ++j) {
    if (footsteps[static_cast<std::size_t>(j)].foot == foot)
      return &footsteps[static_cast<std::size_t>(j)];
  }
  return nullptr;
}

void readPlan(const msg::LocomotionPlan& in, Plan& out) {
  out.observation_seq = in.observation_seq;
  out.observation_tick = in.observation_tick;
  out.observation_time = in.observation_sim_time_ns;
  out.next_observation_tick = in.next_observation_tick;
  out.horizon_start = in.horizon_start_ns;
  out.knot_dt = in.knot_dt;
  out.knot_count = static_cast<int>(std::min<std::uint32_t>(in.knot_count, kMaxKnots));
  for (int k = 0; k < kMaxKnots; ++k) {
    const msg::SrbKnot& a = in.knots[static_cast<std::size_t>(k)];
    PlanKnot& b = out.knots[static_cast<std::size_t>(k)];
    b.com_position = get(a.com_position);
    b.com_velocity = get(a.com_velocity);
    b.rpy = get(a.rpy);
    b.rpy_rate = get(a.rpy_rate);
    b.foot_position = get(a.foot_position);
    b.force = get(a.force);
    b.moment = get(a.moment);
    b.stance_foot = stanceFootOf(a.contact_mode);
  }
  out.stance_foot = stanceFootOf(in.contact_mode);
  out.phase = in.phase;
  out.stance_duration = in.stance_duration;
  out.stance_start = in.stance_start_ns;
  out.stance_end = in.stance_end_ns;
  readFootstep(in.current_stance, out.current_stance);
  out.footstep_count =
      static_cast<int>(std::min<std::uint32_t>(in.next_footstep_count, kMaxFootsteps));
  for (int j = 0; j < kMaxFootsteps; ++j)
    readFootstep(in.next_footsteps[static_cast<std::size_t>(j)],
                 out.footsteps[static_cast<std::size_t>(j)]);
  out.stats.status = fromMessage(in.stats.status);
  out.stats.iterations = static_cast<int>(in.stats.iterations);
  out.stats.solve_time_us = in.stats.solve_time_us;
  out.stats.total_time_us = in.stats.total_time_us;
  out.stats.objective = in.stats.objective;
  out.stats.primal_residual = in.stats.primal_residual;
  out.stats.dual_residual = in.stats.dual_residual;
  out.degraded = in.degraded;
}

void writePlan(const Plan& in, msg::LocomotionPlan& out) {
  out.header.sim_time_ns = in.observation_time;
  out.observation_seq = in.observation_seq;
  out.observation_tick = in.observation_tick;
  out.observation_sim_time_ns = in.observation_time;
  out.next_observation_tick = in.next_observation_tick;
  out.horizon_start_ns = in.horizon_start;
  out.knot_dt = in.knot_dt;
  const int n = std::clamp(in.knot_count, 0, kMaxKnots);
  out.knot_count = static_cast<std::uint32_t>(n);
  for (int k = 0; k < kMaxKnots; ++k) {
    msg::SrbKnot& b = out.knots[static_cast<std::size_t>(k)];
    if (k >= n) {
      b = msg::SrbKnot{};
      continue;
    }
    const PlanKnot& a = in.knots[static_cast<std::size_t>(k)];
    put(a.com_position, b.com_position);
    put(a.com_velocity, b.com_velocity);
    put(a.rpy, b.rpy);
    put(a.rpy_rate, b.rpy_rate);
    put(a.foot_position, b.foot_position);
    put(a.force, b.force);
    put(a.moment, b.moment);
    b.contact_mode = stanceContactMode(a.stance_foot);
  }
  out.contact_mode = stanceContactMode(in.stance_foot);
  out.phase = in.phase;
  out.stance_duration = in.stance_duration;
  out.stance_start_ns = in.stance_start;
  out.stance_end_ns = in.stance_end;
  writeFootstep(in.current_stance, out.current_stance);
  const int m = std::clamp(in.footstep_count, 0, kMaxFootsteps);
  out.next_footstep_count = static_cast<std::uint32_t>(m);
  for (int j = 0; j < kMaxFootsteps; ++j) {
    if (j < m) {
      writeFootstep(in.footsteps[static_cast<std::size_t>(j)],
                    out.next_footsteps[static_cast<std::size_t>(j)]);
    } else {
      out.next_footsteps[static_cast<std::size_t>(j)] = msg::Footstep{};
    }
  }
  out.stats.status = toMessage(in.stats.status);
  out.stats.iterations = static_cast<std::uint32_t>(std::max(0, in.stats.iterations));
  out.stats.solve_time_us = in.stats.solve_time_us;
  out.stats.total_time_us = in.stats.total_time_us;
  out.stats.objective = in.stats.objective;
  out.stats.primal_residual = in.stats.primal_residual;
  out.stats.dual_residual = in.stats.dual_residual;
  out.degraded = in.degraded;
}

}  // namespace stride::interface
