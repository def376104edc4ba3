// Plans lost while walking (issue #14 §4, #16 §1): the plant, MPC and whole-body controller nodes
// in one process, in lockstep (no bus), on the real ODE plant and URDF. The walk at 0.4 m/s runs
// until 1.3, 2.7 or 4 s; then the planner is gone (no plans, the node destroyed) until 8 s; then a
// new planner node starts, as a restarted stride-mpc would. The controller must take its fallback
// step, stand on both feet, say so (DEGRADED, with the reason, one plan loss counted), and walk
// again at the command when plans come back.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include "closed_loop.hpp"
#include "stride/interface/time.hpp"
#include "stride/model/model.hpp"
#include "stride/mpc/node.hpp"
#include "stride/mpc/settings.hpp"
#include "stride/plant/node.hpp"
#include "stride/plant/scenario.hpp"
#include "stride/test_support/robot.hpp"
#include "stride/wbc/node.hpp"
#include "stride/wbc/settings.hpp"

namespace {

namespace fs = std::filesystem;
namespace ifc = stride::interface;
using stride::wbc::ServiceMode;

constexpr double kBack = 8.0, kEnd = 13.0;  // s of sim time

struct Sample {
  double t{0.0};
  ServiceMode mode{ServiceMode::kStarting};
  stride::msg::HealthMode health{};
  std::string reason;
  ifc::GaitMode gait{ifc::GaitMode::kStanding};
};

class WbcPlanLoss : public ::testing::TestWithParam<double> {};

// the planner dies at kKill (s of sim time): early in the walk's start, mid-walk
TEST_P(WbcPlanLoss, StepsInPlaceStandsAndWalksAgainWhenPlansReturn) {
  const double kKill = GetParam();
  const std::string src = STRIDE_SOURCE_DIR;
  const std::string base = src + "/deploy/scenarios/walk_forward.yaml";
  std::ifstream in(base);
  std::stringstream text;
  text << in.rdbuf();
  stride::plant::Scenario scenario = stride::plant::parseScenario(text.str(), base);
  scenario.duration = kEnd;
  scenario.mode = stride::plant::RunMode::kLockstep;
  scenario.lockstep.ack_from.clear();  // the planner comes and goes: the plant waits for nobody
  const fs::path folder =
      fs::temp_directory_path() / ("stride_wbc_plan_loss_" + std::to_string(int(kKill * 100)));
  fs::remove_all(folder);
  fs::create_directories(folder);
  scenario.log.folder = folder.string();

  const auto& robot = stride::test_support::robotModel();
  const auto tsc = stride::wbc::loadTscSettings(src + "/deploy/config/tsc.yaml");
  const auto gait = ifc::loadGaitSettings(src + "/deploy/config/gait.yaml");
  const auto mpc_settings = stride::mpc::loadMpcSettings(src + "/deploy/config/mpc.yaml");
  stride::plant::PlantNode plant(scenario, robot);
  stride::wbc::WbcNode wbc(robot, tsc, gait);
  std::optional<stride::mpc::MpcNode> planner;
  planner.emplace(mpc_settings, gait, robot);

  stride::plant::PlantOutputs out;
  stride::msg::SimClock clock{};
  std::uint64_t seq = 0, plan_seq = 0;
  stride::msg::LocomotionPlan plan;
  bool plan_pending = false;
  auto deliver = [&](bool force) {
    plant.collectOutputs(force, 0.0, out);
    if (out.clock) {
      clock = out.clock_msg;
      wbc.onSimClock(clock);
      if (planner) planner->onSimClock(clock);
    }
    if (out.velocity) {
      wbc.onVelocityCommand(out.velocity_msg);
      if (planner) planner->onVelocityCommand(out.velocity_msg);
    }
    if (out.state) {
      out.state_msg.header.seq = ++seq;
      plant.statePublished(seq);
    }
  };
  std::vector<Sample> samples;
  deliver(true);
  bool restarted = false;
  while (!plant.finished()) {
    const stride::msg::RobotState& state = out.state_msg;
    const double t = ifc::toSeconds(state.header.sim_time_ns);
    if (t >= kKill && t < kBack && planner) {
      planner.reset();  // killed: a plan solved but not yet delivered is lost with it
      plan_pending = false;
    }
    if (t >= kBack && !restarted) {
      restarted = true;  // a new process: no memory of the old one's plans
      planner.emplace(mpc_settings, gait, robot);
      planner->onSimClock(clock);
      planner->onVelocityCommand(out.velocity_msg);
    }
    if (plan_pending) {
      wbc.onPlan(plan);
      plant.onPlan(plan);
      plan_pending = false;
    }
    const stride::msg::JointCommand command = wbc.onRobotState(state, 0);
    plant.onGaitState(wbc.gaitState());
    if (planner) {
      planner->onRobotState(state, 0);
      planner->onGaitState(wbc.gaitState());
      if (planner->step(0)) {
        plan = planner->planMessage();
        plan.header.seq = ++plan_seq;
        plan_pending = true;
      }
    }
    if (state.tick % 50 == 0) {
      const auto h = wbc.health();
      samples.push_back({t, wbc.mode(), h.mode, std::string(h.reason.view()), wbc.gait().mode});
    }
    plant.onJointCommand(command, 0);
    ASSERT_TRUE(plant.commandReady()) << "at t = " << t;
    plant.stepLockstep();
    deliver(false);
  }
  std::string summary_path;
  const auto summary =
      plant.finish(1.0, plant.run().fell() ? "fell" : "duration", {}, summary_path);
  ASSERT_FALSE(summary.fell) << "fell at " << summary.fall_time;
  // the torso through the loss, the standing and the new start (measured at kill times 1.3 / 2.7
  // / 4.0 s: |pitch| 0.101 / 0.080 / 0.032 rad, |roll| 0.057 / 0.078 / 0.056 rad, torso height
  // within 21 / 38 / 12 mm after 1 s); bounds about twice the largest
  EXPECT_LE(summary.max_abs_pitch_after_1s, 0.2);
  EXPECT_LE(summary.max_abs_roll_after_1s, 0.16);
  EXPECT_LE(summary.max_torso_height_deviation_after_1s, 0.08);
  EXPECT_EQ(summary.invalid_commands, 0u);

  // one loss, counted, logged; not lost at the end; no QP failure on the way
  EXPECT_EQ(wbc.planLosses(), 1u);
  EXPECT_FALSE(wbc.plansLost());
  // measured: 4.0 s without plans from 4.15 s (plan_stale_s after the last) to the first plan of
  // the new planner
  EXPECT_NEAR(wbc.plansLostSeconds(), kBack - kKill - tsc.safety.plan_stale_s, 0.05);
  // a QP failure is answered by the documented fallback (seen: 1 or 2 at some kill times)
  EXPECT_LE(wbc.workspace().qp_failures, 5u);

  for (const Sample& s : samples) {
    SCOPED_TRACE("t = " + std::to_string(s.t) + " s, mode " + stride::wbc::toString(s.mode) +
                 ", reason '" + s.reason + "'");
    if (s.t > 1.5 && s.t < kKill) {
      EXPECT_EQ(s.mode, ServiceMode::kTracking);
    }
    if (s.t > kKill + tsc.safety.plan_stale_s + 0.01 && s.t < kBack) {
      // lost: DEGRADED with the reason, from plan_stale_s after the last plan
      EXPECT_EQ(s.mode, ServiceMode::kNoPlan);
      EXPECT_EQ(s.health, stride::msg::HealthMode::HEALTH_DEGRADED);
      EXPECT_NE(s.reason.find("plans lost"), std::string::npos);
    }
    // standing after the step in progress and the fallback stepper's steps (measured: from
    // 5.38 s; bound: one step more)
    const double standing_by =
        kKill + tsc.safety.plan_stale_s + (tsc.fallback_stepper.steps + 2) * gait.T_st + 0.1;
    if (s.t > standing_by && s.t < kBack) {
      EXPECT_EQ(s.gait, ifc::GaitMode::kStanding);
      EXPECT_NE(s.reason.find("standing until they return"), std::string::npos);
    }
    if (s.t > kBack + 1.5) {
      EXPECT_EQ(s.mode, ServiceMode::kTracking);  // walking again
      EXPECT_EQ(s.health, stride::msg::HealthMode::HEALTH_OK);
    }
  }
  // standing: both feet loaded and the CoM at rest in the last 2 s without plans
  const auto log = stride::wbc::testing::readCsv(plant.run().csvPath());
  const int it = log.column("time"), ir = log.column("right_fn"), il = log.column("left_fn"),
            iv = log.column("com_vx");
  double v_stand = 0.0, v_walk = 0.0;
  int n_stand = 0, n_walk = 0;
  for (const auto& row : log.rows) {
    const double t = row[static_cast<std::size_t>(it)];
    if (t > kBack - 2.0 && t < kBack) {
      EXPECT_GT(row[static_cast<std::size_t>(ir)], 30.0) << "right foot unloaded at " << t;
      EXPECT_GT(row[static_cast<std::size_t>(il)], 30.0) << "left foot unloaded at " << t;
      v_stand += row[static_cast<std::size_t>(iv)];
      ++n_stand;
    }
    if (t > kEnd - 2.0) {
      v_walk += row[static_cast<std::size_t>(iv)];
      ++n_walk;
    }
  }
  ASSERT_GT(n_stand, 0);
  ASSERT_GT(n_walk, 0);
  EXPECT_LT(std::abs(v_stand / n_stand), 0.02) << "at rest while standing";
  // walking again at the commanded 0.4 m/s, within 15 %, in the last 2 s
  EXPECT_NEAR(v_walk / n_walk, 0.4, 0.06);
  // the run stays in $TMPDIR/stride_wbc_plan_loss_<kill> for stride-plot (removed by the next)
}

// measured (docs/reliability.md): no fall for kill times 1.0 to 6.3 s in steps of 0.17 s
INSTANTIATE_TEST_SUITE_P(KillTimes, WbcPlanLoss, ::testing::Values(1.3, 2.7, 4.0));

}  // namespace
