// The MPC node (stride/mpc/node.hpp) with messages in and out, no bus: in lockstep it plans at the
// due ticks of sim time from the RobotState and the GaitState of that tick, announces the next
// plan and acks; in realtime it judges staleness by the wall clock; it waits for a GaitState and
// says so; the plan's contact schedule starts at the gait's real touchdown.
#include <gtest/gtest.h>

#include "stride/interface/gait.hpp"
#include "stride/interface/plan.hpp"
#include "stride/interface/state.hpp"
#include "stride/interface/terrain.hpp"
#include "stride/model/model.hpp"
#include "stride/mpc/node.hpp"
#include "stride/test_support/robot.hpp"

namespace stride::mpc {
namespace {

namespace ifc = stride::interface;
using test_support::robotModel;

msg::RobotState state(std::uint64_t tick) {
  ifc::MeasuredState s;
  s.seq = tick + 1;
  s.tick = tick;
  s.t = static_cast<ifc::TimeNs>(tick) * 1'000'000;
  s.q = robotModel().nominalConfiguration();
  s.contact = {true, true};
  msg::RobotState m;
  ifc::writeRobotState(s, m);
  m.header.seq = s.seq;
  return m;
}

msg::GaitState walking(std::uint64_t tick, ifc::TimeNs stance_start) {
  ifc::GaitState g;
  g.tick = tick;
  g.state_seq = tick + 1;
  g.t = static_cast<ifc::TimeNs>(tick) * 1'000'000;
  g.mode = ifc::GaitMode::kWalking;
  g.stance_foot = 0;
  g.stance_start = stance_start;
  g.planned_touchdown = stance_start + ifc::toNanoseconds(0.38);
  msg::GaitState m;
  ifc::writeGaitState(g, m);
  return m;
}

msg::SimClock clock(bool lockstep) {
  msg::SimClock c;
  c.lockstep = lockstep;
  c.step_s = 0.001;
  return c;
}

TEST(MpcNode, InLockstepPlansAtEachPeriodOfSimTimeAndAnnouncesTheNext) {
  MpcNode node(MpcSettings{}, ifc::GaitSettings{}, robotModel());
  node.onSimClock(clock(true));
  EXPECT_FALSE(node.step(0));
  EXPECT_EQ(node.health().mode, msg::HealthMode::HEALTH_DEGRADED);
  node.onRobotState(state(0), 0);
  EXPECT_FALSE(node.readyToSolve()) << "the GaitState of the tick is not in";
  EXPECT_FALSE(node.step(0));
  EXPECT_NE(node.health().reason.view().find("GaitState"), std::string_view::npos);
  node.onGaitState(walking(0, -100'000'000));
  ASSERT_TRUE(node.readyToSolve());
  ASSERT_TRUE(node.step(0));
  const msg::LocomotionPlan& p = node.planMessage();
  EXPECT_EQ(p.observation_tick, 0u);
  EXPECT_EQ(p.next_observation_tick, 20u);  // 50 Hz of 1 kHz sim time
  EXPECT_EQ(p.stats.status, msg::SolveStatus::SOLVE_SOLVED);
  EXPECT_EQ(node.ackMessage().tick, 0u);
  EXPECT_EQ(node.ackMessage().next_tick, 20u);
  EXPECT_EQ(node.ackMessage().service.view(), "mpc");
  // the touchdown the plan expects is the gait's: stance_start + T_st
  EXPECT_EQ(p.stance_start_ns, -100'000'000);
  ASSERT_GE(p.next_footstep_count, 1u);
  EXPECT_EQ(p.next_footsteps[0].touchdown_time_ns, -100'000'000 + 380'000'000);
  EXPECT_EQ(node.health().mode, msg::HealthMode::HEALTH_OK);
  // no solve before the next due tick, whatever the wall clock says
  for (std::uint64_t t = 1; t < 20; ++t) {
    node.onRobotState(state(t), 0);
    node.onGaitState(walking(t, -100'000'000));
    EXPECT_FALSE(node.step(static_cast<std::int64_t>(t) * 1'000'000'000)) << t;
  }
  node.onRobotState(state(20), 0);
  node.onGaitState(walking(20, -100'000'000));
  ASSERT_TRUE(node.step(0));
  EXPECT_EQ(node.planMessage().observation_tick, 20u);
  EXPECT_EQ(node.solves(), 2u);
}

TEST(MpcNode, DelayCompensationStartsThePlanAtItsArrivalAndPlansTheTouchdownInsideTheWindow) {
  EXPECT_EQ(MpcSettings{}.delay_compensation_s, 0.0) << "off by default";
  MpcSettings on;
  on.delay_compensation_s = 0.06;
  MpcNode off_node(MpcSettings{}, ifc::GaitSettings{}, robotModel());
  MpcNode on_node(on, ifc::GaitSettings{}, robotModel());
  // the left foot's touchdown is scheduled at 50 ms: outside the observation at 0 and 20 ms, inside
  // the window [20, 80] ms that the compensated solve at 20 ms predicts over
  const ifc::TimeNs stance_start = 50'000'000 - 380'000'000;
  for (MpcNode* node : {&off_node, &on_node}) {
    node->onSimClock(clock(true));
    for (std::uint64_t t = 0; t <= 20; ++t) {
      node->onRobotState(state(t), 0);
      node->onGaitState(walking(t, stance_start));
      (void)node->step(0);
    }
    ASSERT_EQ(node->solves(), 2u);
    EXPECT_EQ(node->planMessage().observation_tick, 20u);
    EXPECT_EQ(node->planMessage().observation_sim_time_ns, 20'000'000);
  }
  // off: the plan starts at its observation, on the gait's stance
  EXPECT_EQ(off_node.planMessage().horizon_start_ns, 20'000'000);
  EXPECT_EQ(off_node.planMessage().stance_start_ns, stance_start);
  EXPECT_EQ(off_node.predictedTouchdowns(), 0u);
  // on: the plan starts 60 ms later, when it arrives; its provenance is still the observation (the
  // controller judges freshness by it); the stance it plans from began at the predicted touchdown
  EXPECT_EQ(on_node.planMessage().horizon_start_ns, 80'000'000);
  EXPECT_EQ(on_node.predictedTouchdowns(), 1u);
  EXPECT_EQ(on_node.plannedGait().stance_foot, 1);
  EXPECT_EQ(on_node.planMessage().stance_start_ns, 50'000'000);
  EXPECT_EQ(on_node.planMessage().current_stance.foot, 1u);
  EXPECT_EQ(on_node.planMessage().stats.status, msg::SolveStatus::SOLVE_SOLVED);
  EXPECT_EQ(on_node.health().mode, msg::HealthMode::HEALTH_OK);
}

TEST(MpcNode, InLockstepAResentStateOfASolvedTickAsksForTheSameAnswerAgain) {
  // the plant re-sends the state it waits on every 100 ms; an ack sent before the plant's reader
  // matched the MPC's writer is lost, so a re-sent state of a solved tick is answered again
  MpcNode node(MpcSettings{}, ifc::GaitSettings{}, robotModel());
  node.onSimClock(clock(true));
  node.onRobotState(state(0), 0);
  node.onGaitState(walking(0, -100'000'000));
  ASSERT_TRUE(node.step(0));
  EXPECT_FALSE(node.takeRepeatOwed());
  msg::RobotState again = state(0);
  again.header.seq = 99;
  node.onRobotState(again, 0);
  EXPECT_FALSE(node.step(0)) << "no second solve of the same tick";
  EXPECT_TRUE(node.takeRepeatOwed());
  EXPECT_FALSE(node.takeRepeatOwed()) << "once per re-sent state";
  EXPECT_EQ(node.ackMessage().tick, 0u);
  EXPECT_EQ(node.solves(), 1u);
  node.onRobotState(state(1), 0);
  EXPECT_FALSE(node.takeRepeatOwed()) << "a new tick is not a repeat";
}

TEST(MpcNode, InRealtimeAStateOlderThanTheTimeoutOfWallTimeIsStale) {
  MpcSettings settings;
  settings.input_timeout_s = 0.1;
  MpcNode node(settings, ifc::GaitSettings{}, robotModel());
  node.onSimClock(clock(false));
  node.onRobotState(state(0), 1'000'000'000);
  node.onGaitState(walking(0, 0));
  EXPECT_TRUE(node.step(1'010'000'000));
  EXPECT_EQ(node.planMessage().next_observation_tick, 0u) << "no promise in realtime";
  EXPECT_FALSE(node.step(1'020'000'000)) << "no new state: nothing to plan";
  EXPECT_FALSE(node.step(1'200'000'000));
  EXPECT_EQ(node.health().mode, msg::HealthMode::HEALTH_DEGRADED);
  EXPECT_NE(node.health().reason.view().find("stale"), std::string_view::npos);
  node.onRobotState(state(5), 1'210'000'000);
  EXPECT_TRUE(node.step(1'215'000'000));
  EXPECT_EQ(node.health().mode, msg::HealthMode::HEALTH_OK);
}

TEST(MpcNode, AMissingTerrainEstimateFallsBackToTheStancePlaneAndSaysSo) {
  MpcSettings settings;
  settings.terrain_source = TerrainSource::kEstimate;
  MpcNode node(settings, ifc::GaitSettings{}, robotModel());
  node.onSimClock(clock(true));
  node.onRobotState(state(0), 0);
  node.onGaitState(walking(0, 0));
  // in lockstep the first estimate is awaited for kTerrainWaitS of wall time, then given up
  EXPECT_FALSE(node.step(0));
  ASSERT_TRUE(node.step(1'100'000'000));
  EXPECT_EQ(node.terrainWaitsGivenUp(), 1u);
  EXPECT_EQ(node.planMessage().stats.status, msg::SolveStatus::SOLVE_SOLVED);
  EXPECT_EQ(node.health().mode, msg::HealthMode::HEALTH_DEGRADED);
  EXPECT_NE(node.health().reason.view().find("terrain"), std::string_view::npos);
  EXPECT_EQ(node.terrainFallbacks(), 1u);
}

// terrain_source estimate: the next foothold lies on perception's landing plane of the swing foot
// (eq. (terrain_plane)) and carries its normal to the controller; a stale estimate falls back
msg::TerrainEstimate landingSlope(ifc::TimeNs t, const Eigen::Vector3d& n, const Vec3& on) {
  ifc::TerrainEstimate e;
  e.t = t;
  e.plane_count = 2;
  ifc::TerrainPlane& stance = e.planes[0];
  stance.foot = 0;
  stance.role = msg::TerrainRegionRole::TERRAIN_REGION_STANCE;
  stance.normal = Vec3::UnitZ();
  stance.offset = 0.0;
  stance.support_count = 40;
  stance.fit_rms = 0.001;
  ifc::TerrainPlane& land = e.planes[1];
  land = stance;
  land.foot = 1;
  land.role = msg::TerrainRegionRole::TERRAIN_REGION_LANDING;
  land.normal = n.normalized();
  land.offset = land.normal.dot(on);
  land.center = on;
  msg::TerrainEstimate m;
  ifc::writeTerrainEstimate(e, m);
  return m;
}

TEST(MpcNode, TheFootholdLiesOnPerceptionsLandingPlane) {
  MpcSettings settings;
  settings.terrain_source = TerrainSource::kEstimate;
  MpcNode node(settings, ifc::GaitSettings{}, robotModel());
  node.onSimClock(clock(true));
  const Vec3 n = Vec3(-std::sin(0.3), 0.0, std::cos(0.3));  // 17° up along x
  const Vec3 on(0.1, 0.1, 0.03);
  node.onTerrain(landingSlope(0, n, on));  // the scan of tick 0, used from the next plan on
  node.onRobotState(state(20), 0);
  node.onGaitState(walking(20, 0));
  ASSERT_TRUE(node.step(0));
  EXPECT_EQ(node.planMessage().stats.status, msg::SolveStatus::SOLVE_SOLVED);
  EXPECT_EQ(node.health().mode, msg::HealthMode::HEALTH_OK) << node.health().reason.view();
  EXPECT_EQ(node.terrainSource(), perception::StepPlaneSource::kLanding);
  ifc::Plan plan;
  ifc::readPlan(node.planMessage(), plan);
  const ifc::Footstep* step = plan.footstepFor(1);
  ASSERT_NE(step, nullptr);
  EXPECT_NEAR(n.dot(step->position), n.dot(on), 1e-4) << step->position.transpose();
  EXPECT_LT((step->normal - n).norm(), 1e-9);
  EXPECT_EQ(node.terrainFallbacks(), 0u);
  // 0.6 s later the same estimate is stale (terrain_timeout_s 0.5): the stance plane, DEGRADED
  node.onRobotState(state(620), 0);
  node.onGaitState(walking(620, 0));
  ASSERT_TRUE(node.step(0));
  EXPECT_EQ(node.terrainSource(), perception::StepPlaneSource::kKinematics);
  EXPECT_EQ(node.terrainFallbacks(), 1u);
  EXPECT_EQ(node.health().mode, msg::HealthMode::HEALTH_DEGRADED);
  ifc::readPlan(node.planMessage(), plan);
  ASSERT_NE(plan.footstepFor(1), nullptr);
  EXPECT_NEAR(plan.footstepFor(1)->normal.z(), 1.0, 1e-9);
}

// Lockstep on perception's terrain (docs/gait.md "Perception in the handshake"): a plan at tick t
// waits, bounded by kTerrainWaitS of wall time, for the estimate of every scan announced at or
// before t (the first one included), and uses the newest.
msg::TerrainEstimate scanned(std::uint64_t tick, const Eigen::Vector3d& n, const Vec3& at) {
  msg::TerrainEstimate m = landingSlope(static_cast<ifc::TimeNs>(tick) * 1'000'000, n, at);
  m.scan_tick = tick;
  m.next_scan_tick = tick + 40;
  return m;
}

TEST(MpcNode, InLockstepWaitsForTheEstimateOfEachScanUpToItsTickAndPlansFromIt) {
  MpcSettings settings;
  settings.terrain_source = TerrainSource::kEstimate;
  // the foothold the landing regions are centred on: a first plan on flat ground
  Vec3 foothold;
  {
    MpcNode flat(MpcSettings{}, ifc::GaitSettings{}, robotModel());
    flat.onSimClock(clock(true));
    flat.onRobotState(state(0), 0);
    flat.onGaitState(walking(0, 0));
    ASSERT_TRUE(flat.step(0));
    ifc::Plan p;
    ifc::readPlan(flat.planMessage(), p);
    ASSERT_NE(p.footstepFor(1), nullptr);
    foothold = p.footstepFor(1)->position;
  }
  MpcNode node(settings, ifc::GaitSettings{}, robotModel());
  node.onSimClock(clock(true));
  const Vec3 n0 = Vec3(-std::sin(0.2), 0.0, std::cos(0.2));
  const Vec3 n40 = Vec3(std::sin(0.2), 0.0, std::cos(0.2));
  ifc::Plan plan;
  auto planAt = [&](std::uint64_t tick, std::int64_t wall) {
    node.onRobotState(state(tick), wall);
    node.onGaitState(walking(tick, 0));
    const bool planned = node.step(wall);
    if (planned) ifc::readPlan(node.planMessage(), plan);
    return planned;
  };
  auto landingNormal = [&] { return plan.footstepFor(1)->normal; };
  const std::int64_t s = 1'000'000'000;
  // tick 0: the first estimate is awaited
  EXPECT_FALSE(planAt(0, s));
  EXPECT_FALSE(node.readyToSolve());
  node.onTerrain(scanned(0, n0, foothold));
  EXPECT_TRUE(node.readyToSolve());
  ASSERT_TRUE(node.step(s));
  ifc::readPlan(node.planMessage(), plan);
  EXPECT_LT((landingNormal() - n0).norm(), 1e-9);
  ASSERT_TRUE(planAt(20, s));
  EXPECT_LT((landingNormal() - n0).norm(), 1e-9);
  // tick 40: the scan of tick 40 was announced; the plan waits for its estimate and uses it
  EXPECT_FALSE(planAt(40, 2 * s));
  node.onTerrain(scanned(40, n40, foothold));
  ASSERT_TRUE(node.step(2 * s));
  ifc::readPlan(node.planMessage(), plan);
  EXPECT_LT((landingNormal() - n40).norm(), 1e-9);
  ASSERT_TRUE(planAt(60, 2 * s));
  EXPECT_LT((landingNormal() - n40).norm(), 1e-9);
  // tick 80: that scan's estimate never comes; the node waits kTerrainWaitS, then plans without it
  EXPECT_FALSE(planAt(80, 5 * s));
  EXPECT_FALSE(node.step(5 * s + s / 2));
  EXPECT_EQ(node.terrainWaitsGivenUp(), 0u);
  EXPECT_TRUE(node.step(5 * s + s + s / 10));
  EXPECT_EQ(node.terrainWaitsGivenUp(), 1u);
  // given up: the next plan does not wait again for the same scan
  EXPECT_TRUE(planAt(100, 7 * s));
  EXPECT_EQ(node.terrainWaitsGivenUp(), 1u);
  EXPECT_EQ(node.planMessage().stats.status, msg::SolveStatus::SOLVE_SOLVED);
}

TEST(MpcNode, RejectsNonFiniteInput) {
  MpcNode node(MpcSettings{}, ifc::GaitSettings{}, robotModel());
  msg::RobotState bad = state(0);
  bad.base_position[0] = std::nan("");
  node.onRobotState(bad, 0);
  EXPECT_FALSE(node.step(0));
  node.setBusCounters(0, 0);
  EXPECT_EQ(node.health().rejected_invalid, 1u);
}

}  // namespace
}  // namespace stride::mpc
