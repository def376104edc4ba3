#include "stride/planners/lip_simulator.hpp"

#include <algorithm>
#include <fstream>
#include <stdexcept>

namespace stride::planners {

Vec2 meanVelocity(const LipRunResult& r, double t0, double t1) {
  Vec2 sum = Vec2::Zero();
  int n = 0;
  for (const LipSample& s : r.samples) {
    if (s.t < t0 || s.t > t1) continue;
    sum += s.com_velocity;
    ++n;
  }
  return n > 0 ? Vec2(sum / n) : Vec2::Zero();
}

LipRunResult runLipClosedLoop(LipPlanner& planner, const LipModel& m, const LipScenario& sc) {
  LipRunResult out;
  planner.reset();
  const double lambda = m.lambda();
  const double T_st = planner.stanceDuration();
  const int steps = static_cast<int>(std::llround(sc.duration / sc.sim_dt));
  const int plan_every =
      std::max(1, static_cast<int>(std::llround(1.0 / (sc.plan_rate_hz * sc.sim_dt))));
  out.samples.reserve(static_cast<std::size_t>(steps) + 1);

  // standing: feet step_width apart about the origin, the CoM over the stance foot (plus the
  // offset)
  std::array<Vec3, 2> feet{Vec3(0.0, -0.5 * sc.step_width, 0.0),
                           Vec3(0.0, 0.5 * sc.step_width, 0.0)};
  std::array<double, 2> feet_yaw{0.0, 0.0};
  Vec2 p = feet[static_cast<std::size_t>(sc.initial_stance)].head<2>() + sc.initial_com_offset;
  Vec2 v = sc.initial_com_velocity;
  double heading = 0.0;
  LipState state;
  state.stance_foot = sc.initial_stance;
  state.stance_start = 0.0;
  LipPlan plan;
  long tick = 0;
  for (int i = 0; i <= steps; ++i, ++tick) {
    const double t = static_cast<double>(tick) * sc.sim_dt;
    const double ramp = sc.command_ramp > 0.0 ? std::min(1.0, t / sc.command_ramp) : 1.0;
    const VelocityCommand cmd{ramp * sc.command.vx, ramp * sc.command.vy,
                              ramp * sc.command.yaw_rate};

    // touchdown on the fixed schedule, where the latest plan put the swing foot
    if (t >= state.stance_start + T_st - 1e-9) {
      const int stance = state.stance_foot, swing = otherFoot(stance);
      LipTouchdown td;
      td.t = t;
      td.foot = swing;
      td.ended_stance_foot = stance;
      const Mat2 Rh = planarRotation(heading);
      td.pre_impact_position =
          Rh.transpose() * (p - feet[static_cast<std::size_t>(stance)].head<2>());
      td.pre_impact_velocity = Rh.transpose() * v;
      if (const LipFootstep* f = plan.valid ? plan.footstepFor(swing) : nullptr) {
        feet[static_cast<std::size_t>(swing)] = f->position;
        feet_yaw[static_cast<std::size_t>(swing)] = f->yaw;
      }
      td.position = feet[static_cast<std::size_t>(swing)];
      out.touchdowns.push_back(td);
      state.stance_foot = swing;
      state.stance_start += T_st;
    }
    const std::size_t sf = static_cast<std::size_t>(state.stance_foot);

    if (i % plan_every == 0) {
      state.time = t;
      state.com = Vec3(p.x(), p.y(), feet[sf].z() + m.z0);
      state.com_velocity = Vec3(v.x(), v.y(), 0.0);
      state.stance_position = feet[sf];
      state.stance_yaw = feet_yaw[sf];
      state.heading = heading;
      if (!planner.plan(state, cmd, plan)) ++out.failed_plans;
      ++out.plans;
      out.max_total_time_s = std::max(out.max_total_time_s, plan.total_time_s);
    }

    // the CoP the ankle imposes
    const Vec2 foot = feet[sf].head<2>();
    Vec2 cop_planned = plan.valid ? Vec2(plan.copAt(t).head<2>()) : foot;
    Vec2 cop = foot;
    if (!sc.passive_ankle) {
      const double outside =
          distanceOutsideFoot(cop_planned, foot, feet_yaw[sf], m, sc.cop_half_width, &cop);
      out.max_cop_outside = std::max(out.max_cop_outside, outside);
      if (outside > 1e-3) out.clamped_time += sc.sim_dt;
    } else {
      cop_planned = foot;
    }
    Vec2 push = Vec2::Zero();
    bool pushed = false;
    for (const LipPush& d : sc.pushes) {
      if (d.activeAt(t)) {
        push += d.force;
        pushed = true;
      }
    }
    out.samples.push_back({t, p, v, cop_planned, cop, feet[sf], state.stance_foot, pushed});

    if (!p.allFinite() || !v.allFinite() || (p - foot).norm() > sc.fall_distance) {
      out.fell = true;
      out.fall_time = t;
      break;
    }
    if (i < steps) {
      // the push shifts the pendulum's equilibrium: p̈ = λ²(p − cop) + F/M = λ²(p − (cop − F/(Mλ²)))
      lipFlow(lambda, sc.sim_dt, cop - push / (m.mass * lambda * lambda), p, v);
      heading += cmd.yaw_rate * sc.sim_dt;
    }
  }
  return out;
}

void writeLipRunCsv(const LipRunResult& r, const std::filesystem::path& stem) {
  if (stem.has_parent_path()) std::filesystem::create_directories(stem.parent_path());
  std::ofstream s(stem.string() + ".csv");
  if (!s) throw std::runtime_error("cannot write " + stem.string() + ".csv");
  s << "t,px,py,vx,vy,cop_plan_x,cop_plan_y,cop_x,cop_y,foot_x,foot_y,stance,pushed\n";
  for (std::size_t i = 0; i < r.samples.size(); i += 10) {
    const LipSample& x = r.samples[i];
    s << x.t << ',' << x.com.x() << ',' << x.com.y() << ',' << x.com_velocity.x() << ','
      << x.com_velocity.y() << ',' << x.cop_planned.x() << ',' << x.cop_planned.y() << ','
      << x.cop_applied.x() << ',' << x.cop_applied.y() << ',' << x.foot.x() << ',' << x.foot.y()
      << ',' << x.stance_foot << ',' << (x.pushed ? 1 : 0) << '\n';
  }
  std::ofstream f(stem.string() + "_steps.csv");
  f << "t,foot,x,y,pre_p_sag,pre_p_lat,pre_v_sag,pre_v_lat\n";
  for (const LipTouchdown& d : r.touchdowns) {
    f << d.t << ',' << d.foot << ',' << d.position.x() << ',' << d.position.y() << ','
      << d.pre_impact_position.x() << ',' << d.pre_impact_position.y() << ','
      << d.pre_impact_velocity.x() << ',' << d.pre_impact_velocity.y() << '\n';
  }
}

}  // namespace stride::planners
