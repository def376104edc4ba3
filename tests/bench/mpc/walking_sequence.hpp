// A closed-loop walking run of the MPC on its nonlinear SRB simulator (services/mpc's
// SrbSimulator: RK4 at 1 kHz, touchdowns on the fixed schedule, the MPC at 50 Hz with the plan's
// knot wrench held in between), recorded tick by tick: each MPC input and the QP that runMpc built
// from it. Regenerated deterministically at the start of a benchmark (a few seconds) instead of
// being stored; the same loop as runClosedLoop, kept here because that function does not hand out
// its QPs.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "stride/mpc/mpc.hpp"
#include "stride/mpc/srb_simulator.hpp"

namespace stride::mpc::bench {

struct WalkingTick {
  MpcInput input;
  bool after_touchdown{false};  // a touchdown happened since the previous MPC tick
  qp::SparseQpProblem qp;       // the QP runMpc assembled (and solved) on this tick
  int iterations{0};            // interior-point iterations of the recording run
};

struct WalkingSequence {
  std::vector<WalkingTick> ticks;
  int not_solved{0};
};

/// Walks `duration` seconds at the command (ramped from zero over the first second), with the MPC
/// at `rate_hz` and the settings given, and records every MPC tick.
inline WalkingSequence recordWalkingSequence(const MpcSettings& settings, const MpcModel& model,
                                             double duration, double rate_hz,
                                             const VelocityCommand& command) {
  WalkingSequence out;
  MpcWorkspace ws(settings, model);
  MpcPlan plan;
  SrbSimulator sim(model, settings.T_st);
  const double h = settings.h_c > 0.0 ? settings.h_c : model.com_height;
  sim.reset(Vec3(0.0, -0.5 * settings.step_width, 0.0), h, kRightFoot);
  constexpr double kSimDt = 1e-3;
  const int steps = static_cast<int>(std::lround(duration / kSimDt));
  const int mpc_every = std::max(1, static_cast<int>(std::lround(1.0 / (rate_hz * kSimDt))));
  ControlVector u_applied = ControlVector::Zero();
  u_applied(control::kForce + 2) = model.mass * model.gravity;
  bool touched_down = false;
  out.ticks.reserve(static_cast<std::size_t>(steps / mpc_every + 1));
  for (int i = 0; i <= steps; ++i) {
    const double t = sim.time();
    const double ramp = std::min(1.0, t);
    if (sim.touchdownDue()) {
      Vec3 landing = ws.reference.c_d[0];
      double yaw = ws.reference.landing_yaw[0];
      if (plan.valid && plan.footstep_count > 0) {
        landing = plan.footsteps[0].position;
        yaw = plan.footsteps[0].yaw;
      }
      sim.touchdown(landing, yaw);
      touched_down = true;
    }
    if (i % mpc_every == 0) {
      WalkingTick tick;
      tick.input.time = t;
      tick.input.x = sim.state();
      tick.input.u_applied = u_applied;
      tick.input.gait = sim.gait();
      tick.input.command = {ramp * command.vx, ramp * command.vy, ramp * command.yaw_rate};
      tick.input.terrain = TerrainPlane::flat(sim.state()(state::kFoot + 2));
      tick.after_touchdown = touched_down;
      touched_down = false;
      if (runMpc(settings, model, tick.input, ws, plan) != MpcStatus::kSolved) ++out.not_solved;
      tick.qp = ws.qp;
      tick.iterations = plan.iterations;
      out.ticks.push_back(std::move(tick));
    }
    u_applied = plan.controlAt(t, sim.gait().stance_foot);
    if (i < steps) sim.step(u_applied, CentroidalWrench{}, kSimDt);
  }
  return out;
}

/// The sequence the benchmarks use: 12 s at 0.4 m/s, MPC at 50 Hz (601 ticks, 31 touchdowns).
inline const WalkingSequence& walkingSequence(const MpcModel& model) {
  static const WalkingSequence sequence =
      recordWalkingSequence(MpcSettings{}, model, 12.0, 50.0, VelocityCommand{0.4, 0.0, 0.0});
  return sequence;
}

}  // namespace stride::mpc::bench
