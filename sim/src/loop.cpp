#include "stride/sim/loop.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <optional>

#include "stride/interface/time.hpp"
#include "stride/math/rotation.hpp"
#include "stride/mpc/node.hpp"
#include "stride/perception/ground_truth.hpp"
#include "stride/perception/node.hpp"
#include "stride/planners/baselines.hpp"
#include "stride/planners/node.hpp"
#include "stride/plant/node.hpp"
#include "stride/wbc/node.hpp"

namespace stride::sim {

const char* toString(Planner planner) {
  switch (planner) {
    case Planner::kNone:
      return "none";
    case Planner::kMpc:
      return "mpc";
    case Planner::kWmg:
      return "wmg";
    case Planner::kHlip:
      return "hlip";
  }
  return "none";
}

namespace {

// The planner node of the run, whichever it is: the MPC and the LIP baselines have the same
// message interface (stride/interface/planner_cycle.hpp).
struct AnyPlanner {
  std::optional<mpc::MpcNode> mpc;
  std::unique_ptr<planners::LipPlanner> lip_planner;
  std::optional<planners::LipPlannerNode> lip;
  [[nodiscard]] bool any() const { return mpc || lip; }
  template <class F>
  decltype(auto) with(F&& f) {
    return mpc ? f(*mpc) : f(*lip);
  }
};

}  // namespace

LoopResult runLoop(const LoopOptions& options, const model::RobotModel& robot) {
  plant::Scenario scenario = options.scenario;
  scenario.mode = plant::RunMode::kLockstep;
  scenario.lockstep.ack_from.clear();
  if (options.planner != Planner::kNone)
    scenario.lockstep.ack_from.emplace_back(toString(options.planner));
  plant::PlantNode plant(scenario, robot);
  wbc::WbcNode wbc(robot, options.tsc, options.gait);
  AnyPlanner planner;
  if (options.planner == Planner::kMpc) {
    planner.mpc.emplace(options.mpc, options.gait, robot);
  } else if (options.planner != Planner::kNone) {
    const std::string name = toString(options.planner);
    double rate_hz = 50.0;
    planner.lip_planner = planners::makeBaseline(name,
                                                 options.baseline_config.empty()
                                                     ? planners::defaultBaselineConfig(name)
                                                     : options.baseline_config,
                                                 robot, rate_hz);
    planner.lip.emplace(robot, *planner.lip_planner, options.gait, rate_hz);
  }
  // ---- perception (issue #12, perc2): the estimate of each scan goes to the planner at once
  std::optional<perception::PerceptionNode> perceiver;
  std::optional<perception::PlantTerrainTruth> truth;
  if (options.perception) {
    perceiver.emplace(robot, options.perception_settings);
    perceiver->setLockstep(true);
    if (options.perception_ground_truth) {
      truth.emplace(scenario.terrain);
      perceiver->setGroundTruth(&*truth);
    }
  }
  auto perceive = [&](const plant::PlantOutputs& o) {
    if (!perceiver) return;
    if (o.state) perceiver->onRobotState(o.state_msg, 0);
    if (o.scan) {
      const msg::TerrainEstimate* e = perceiver->onHeightScan(o.scan_msg, 0);
      if (e && planner.mpc) planner.mpc->onTerrain(*e);  // the baselines take no terrain
    }
  };
  // ---- end perception

  const auto t0 = std::chrono::steady_clock::now();
  const interface::TimeNs wall = 0;  // no wall clock: everything is lockstep
  std::uint64_t seq = 0, plan_seq = 0;
  plant::PlantOutputs out;
  msg::LocomotionPlan plan;
  bool plan_pending = false;
  bool clock_sent = false;
  auto deliver = [&](bool force_state) {
    plant.collectOutputs(force_state, 0.0, out);
    if (out.clock && !clock_sent) {
      wbc.onSimClock(out.clock_msg);
      if (planner.any()) planner.with([&](auto& p) { p.onSimClock(out.clock_msg); });
      clock_sent = true;
    }
    if (out.velocity) {
      wbc.onVelocityCommand(out.velocity_msg);
      if (planner.any()) planner.with([&](auto& p) { p.onVelocityCommand(out.velocity_msg); });
    }
    if (out.state) {
      out.state_msg.header.seq = ++seq;
      plant.statePublished(seq);
    }
    perceive(out);
  };
  std::FILE* trace =
      options.trace_path.empty() ? nullptr : std::fopen(options.trace_path.c_str(), "w");
  if (trace)
    std::fprintf(trace,
                 "t,mode,stance,ref_cx,ref_cy,ref_cz,cx,cy,cz,ref_vx,ref_vy,ref_vz,vx,vy,vz,"
                 "ref_roll,ref_pitch,ref_yaw,roll,pitch,yaw,sw_rx,sw_ry,sw_rz,sw_x,sw_y,sw_z,"
                 "ud_fx,ud_fy,ud_fz,ud_mx,ud_my,ud_mz,u_fx,u_fy,u_fz,u_mx,u_my,u_mz,late,"
                 "west_fx,west_fy,west_fz,west_tx,west_ty,west_tz,wtrue_fx,wtrue_fy,wtrue_fz,"
                 "wtrue_tx,wtrue_ty,wtrue_tz\n");
  deliver(true);
  while (!plant.finished()) {
    const msg::RobotState& state = out.state_msg;
    // the controller: the plan of the previous planning tick is in, the state is answered
    if (plan_pending) {
      wbc.onPlan(plan);
      plant.onPlan(plan);
      if (perceiver) perceiver->onPlan(plan, 0);
      plan_pending = false;
    }
    if (options.oracle_disturbance_wbc) {
      const plant::Wrench w = plant.run().disturbanceAt(plant.run().state().time);
      wbc.setExternalWrench(w.force, w.torque);
    }
    msg::JointCommand command = wbc.onRobotState(state, wall);
    const msg::GaitState& gait = wbc.gaitState();
    if (trace) {
      const wbc::TscReference& r = wbc.reference();
      const wbc::TscWorkspace& ws = wbc.workspace();
      const Eigen::Vector3d rpy_d = math::rotationToRpy(r.torso_rotation);
      const Eigen::Vector3d rpy = math::rotationToRpy(ws.data.body_placements[0].rotation);
      const int st = wbc.gait().singleSupport() ? wbc.gait().stance_foot : 0;
      const int sw = wbc.gait().swingFoot();
      const Eigen::Vector3d sw_p =
          sw >= 0 ? ws.X_WF[static_cast<std::size_t>(sw)].translation : Eigen::Vector3d::Zero();
      const auto& ud = ws.wrench_ref[static_cast<std::size_t>(st)];
      const auto& u = ws.solution.foot_wrench[static_cast<std::size_t>(st)];
      std::fprintf(trace, "%.4f,%d,%d", interface::toSeconds(state.header.sim_time_ns),
                   static_cast<int>(wbc.gait().mode), wbc.gait().stance_foot);
      for (const Eigen::Vector3d& v :
           {r.com_position, Eigen::Vector3d(ws.data.com), r.com_velocity,
            Eigen::Vector3d(ws.data.com_velocity), rpy_d, rpy, r.swing.position, sw_p})
        std::fprintf(trace, ",%.6g,%.6g,%.6g", v.x(), v.y(), v.z());
      for (int i = 0; i < 6; ++i) std::fprintf(trace, ",%.6g", ud(i));
      for (int i = 0; i < 6; ++i) std::fprintf(trace, ",%.6g", u(i));
      std::fprintf(trace, ",%d", wbc.gait().late_descent ? 1 : 0);
      const auto& west = wbc.wrenchObserver().estimate();
      const plant::Wrench wt = plant.run().disturbanceAt(plant.run().state().time);
      for (int i = 0; i < 6; ++i) std::fprintf(trace, ",%.6g", west(i));
      std::fprintf(trace, ",%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", wt.force.x(), wt.force.y(),
                   wt.force.z(), wt.torque.x(), wt.torque.y(), wt.torque.z());
    }
    plant.onGaitState(gait);
    // the planner, when it owes this tick
    if (planner.any()) {
      if (options.oracle_disturbance && planner.mpc) {
        const plant::Wrench w = plant.run().disturbanceAt(plant.run().state().time);
        planner.mpc->setExternalWrench(w.force, w.torque);
      }
      planner.with([&](auto& p) {
        p.onRobotState(state, wall);
        p.onGaitState(gait);
        // the wall clock only bounds a lockstep wait for an input that never comes (the MPC's
        // for a TerrainEstimate when no scan is made); it does not change a plan
        if (p.step(interface::wallNowNs())) {
          plan = p.planMessage();
          plan.header.seq = ++plan_seq;
          plan_pending = true;
          plant.onLockstepAck(p.ackMessage());
        }
      });
    }
    plant.onJointCommand(command, wall);
    if (!plant.commandReady() || !plant.acksReady()) {
      std::fprintf(stderr, "stride-sim: lockstep stalled at tick %llu waiting for '%s'\n",
                   static_cast<unsigned long long>(plant.run().state().tick),
                   plant.waitingFor().c_str());
      break;
    }
    plant.stepLockstep();
    deliver(false);
  }
  if (trace) std::fclose(trace);
  LoopResult result;
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  result.summary = plant.finish(result.wall_seconds, plant.run().fell() ? "fell" : "duration", {},
                                result.summary_path);
  result.wbc_qp_failures = wbc.workspace().qp_failures;
  result.wbc_fallbacks = wbc.health().fallbacks;
  if (planner.mpc) {
    result.mpc_solver_failures =
        static_cast<std::uint64_t>(planner.mpc->workspace().solver_failures);
    result.mpc_fallbacks = planner.mpc->health().fallbacks;
  } else if (planner.lip) {
    result.mpc_solver_failures = planner.lip->counters().failed_plans;
    result.mpc_fallbacks = planner.lip->health().fallbacks;
  }
  return result;
}

}  // namespace stride::sim
