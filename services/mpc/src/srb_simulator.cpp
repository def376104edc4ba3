#include "stride/mpc/srb_simulator.hpp"

#include <cmath>
#include <fstream>
#include <stdexcept>

namespace stride::mpc {

SrbSimulator::SrbSimulator(const MpcModel& model, double T_st) : model_(model), T_st_(T_st) {}

void SrbSimulator::reset(const Vec3& c, double h, int stance_foot, double yaw) {
  x_.setZero();
  x_.segment<3>(state::kFoot) = c;
  x_.segment<3>(state::kPos) = c + Vec3(0.0, 0.0, h);
  x_(state::kRpy + 2) = yaw;
  time_ = 0.0;
  ticks_ = 0;
  gait_ = {stance_foot, 0.0, yaw};
}

void SrbSimulator::step(const ControlVector& u, const CentroidalWrench& external, double dt) {
  const auto f = [&](const StateVector& x) { return srbDynamics(model_, x, u, external); };
  const StateVector k1 = f(x_);
  const StateVector k2 = f(x_ + 0.5 * dt * k1);
  const StateVector k3 = f(x_ + 0.5 * dt * k2);
  const StateVector k4 = f(x_ + dt * k3);
  x_ += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  ++ticks_;
  time_ = static_cast<double>(ticks_) * dt;
}

void SrbSimulator::touchdown(const Vec3& landing, double yaw) {
  x_.segment<3>(state::kFoot) = landing;
  gait_.stance_foot = otherFoot(gait_.stance_foot);
  gait_.stance_start += T_st_;
  gait_.stance_yaw = yaw;
}

ClosedLoopResult runClosedLoop(const MpcSettings& settings, const MpcModel& model,
                               const ClosedLoopScenario& sc) {
  if (!(sc.mpc_rate_hz > 0.0) || !(sc.sim_dt > 0.0)) {
    throw std::invalid_argument("runClosedLoop: mpc_rate_hz and sim_dt must be > 0");
  }
  ClosedLoopResult out;
  MpcWorkspace ws(settings, model);
  MpcPlan plan;
  SrbSimulator sim(model, settings.T_st);
  const double h = settings.h_c > 0.0 ? settings.h_c : model.com_height;
  // standing on the right foot, the left foot to its left (the first step lands left)
  sim.reset(Vec3(0.0, -0.5 * settings.step_width, 0.0), h, kRightFoot);

  const int steps = static_cast<int>(std::lround(sc.duration / sc.sim_dt));
  const int mpc_every =
      std::max(1, static_cast<int>(std::lround(1.0 / (sc.mpc_rate_hz * sc.sim_dt))));
  const int log_every = std::max(1, static_cast<int>(std::lround(sc.log_dt / sc.sim_dt)));
  ControlVector u_applied = ControlVector::Zero();
  u_applied(control::kForce + 2) = model.mass * model.gravity;
  double total_time_sum = 0.0;
  out.samples.reserve(static_cast<std::size_t>(steps / log_every + 2));

  for (int i = 0; i <= steps; ++i) {
    const double t = sim.time();
    const double ramp = sc.command_ramp > 0.0 ? std::min(1.0, t / sc.command_ramp) : 1.0;
    const VelocityCommand cmd{ramp * sc.command.vx, ramp * sc.command.vy,
                              ramp * sc.command.yaw_rate};

    // touchdown on the fixed schedule: the swing foot lands where the latest plan put it
    if (sim.touchdownDue()) {
      Vec3 landing = ws.reference.c_d[0];
      double yaw = ws.reference.landing_yaw[0];
      if (plan.valid && plan.footstep_count > 0) {
        landing = plan.footsteps[0].position;
        yaw = plan.footsteps[0].yaw;
      }
      out.footsteps.push_back({t, otherFoot(sim.gait().stance_foot), landing, ws.reference.c_d[0]});
      sim.touchdown(landing, yaw);
    }

    if (i % mpc_every == 0) {
      MpcInput in;
      in.time = t;
      in.x = sim.state();
      in.u_applied = u_applied;
      in.gait = sim.gait();
      in.command = cmd;
      in.terrain = TerrainPlane::flat(sim.state()(state::kFoot + 2));
      const MpcStatus st = runMpc(settings, model, in, ws, plan);
      ++out.mpc_runs;
      total_time_sum += plan.total_time_s;
      out.max_total_time_s = std::max(out.max_total_time_s, plan.total_time_s);
      if (st == MpcStatus::kSolved) {
        out.max_violation =
            std::max(out.max_violation, constraintViolation(ws, ws.solver.result().x));
      } else {
        ++out.mpc_not_solved;
        out.last_failure = std::string(qp::toString(plan.qp_status)) +
                           " at t = " + std::to_string(t) + " (" + ws.solver.result().message + ")";
      }
    }
    u_applied = plan.controlAt(t, sim.gait().stance_foot);

    CentroidalWrench ext;
    bool disturbed = false;
    for (const DisturbanceWindow& d : sc.disturbances) {
      if (d.activeAt(t)) {
        ext.force += d.wrench.force;
        ext.torque += d.wrench.torque;
        disturbed = true;
      }
    }
    if (i % log_every == 0) {
      out.samples.push_back({t, sim.state(), u_applied, sim.gait().stance_foot, cmd, disturbed});
    }

    // fall detection
    const StateVector& x = sim.state();
    const double height = x(state::kPos + 2) - x(state::kFoot + 2);
    std::string reason;
    if (!x.allFinite()) {
      reason = "non-finite state";
    } else if (height < sc.fall_height) {
      reason =
          "CoM height " + std::to_string(height) + " m below " + std::to_string(sc.fall_height);
    } else if (std::abs(x(state::kRpy)) > sc.fall_tilt ||
               std::abs(x(state::kRpy + 1)) > sc.fall_tilt) {
      reason = "torso tilt beyond " + std::to_string(sc.fall_tilt) + " rad";
    }
    if (!reason.empty()) {
      out.fell = true;
      out.fall_time = t;
      out.fall_reason = reason;
      break;
    }
    if (i < steps) sim.step(u_applied, ext, sc.sim_dt);
  }
  out.end_time = sim.time();
  out.mean_total_time_s = out.mpc_runs > 0 ? total_time_sum / out.mpc_runs : 0.0;
  return out;
}

void writeClosedLoopCsv(const ClosedLoopResult& result, const std::filesystem::path& stem) {
  if (stem.has_parent_path()) std::filesystem::create_directories(stem.parent_path());
  std::ofstream s(stem.string() + ".csv");
  if (!s) throw std::runtime_error("cannot write " + stem.string() + ".csv");
  s << "t,px,py,pz,vx,vy,vz,roll,pitch,yaw,droll,dpitch,dyaw,cx,cy,cz,Fx,Fy,Fz,mx,my,mz,"
       "stance,cmd_vx,cmd_vy,cmd_wz,disturbed\n";
  for (const ClosedLoopSample& r : result.samples) {
    s << r.t;
    for (int i = 0; i < kNx; ++i) s << ',' << r.x(i);
    for (int i = 0; i < kNu; ++i) s << ',' << r.u(i);
    s << ',' << r.stance_foot << ',' << r.command.vx << ',' << r.command.vy << ','
      << r.command.yaw_rate << ',' << (r.disturbed ? 1 : 0) << '\n';
  }
  std::ofstream f(stem.string() + "_steps.csv");
  f << "t,foot,x,y,z,ref_x,ref_y,ref_z\n";
  for (const ClosedLoopFootstep& st : result.footsteps) {
    f << st.t << ',' << st.foot << ',' << st.position.x() << ',' << st.position.y() << ','
      << st.position.z() << ',' << st.reference.x() << ',' << st.reference.y() << ','
      << st.reference.z() << '\n';
  }
  std::ofstream m(stem.string() + "_meta.txt");
  m << "fell " << (result.fell ? 1 : 0) << "\nfall_time " << result.fall_time << "\nfall_reason "
    << result.fall_reason << "\nmpc_runs " << result.mpc_runs << "\nmpc_not_solved "
    << result.mpc_not_solved << "\nlast_failure " << result.last_failure << "\nmax_violation "
    << result.max_violation << "\n";
}

}  // namespace stride::mpc
