// The whole-body controller node without a bus: one JointCommand and one GaitState per RobotState
// with its seq, standing balance without a plan, the gait starting only with a plan at hand, the
// lockstep wait for an announced plan, stale plans rejected, joint damping on a stale state stream
// (realtime only), NaN states rejected, and all of it visible in ServiceHealth.
#include <gtest/gtest.h>

#include "stride/interface/plan.hpp"
#include "stride/wbc/node.hpp"
#include "tsc_fixture.hpp"

namespace {

using namespace stride::wbc;
namespace msg = stride::msg;
using stride::test_support::robotModel;
using stride::wbc::testing::testSettings;
namespace ifc = stride::interface;

WbcNode makeNode() { return WbcNode(robotModel(), testSettings(), ifc::GaitSettings{}); }

msg::SimClock clock(bool lockstep) {
  msg::SimClock c;
  c.lockstep = lockstep;
  c.step_s = 0.001;
  return c;
}

msg::RobotState standingState(std::uint64_t seq) {
  ifc::MeasuredState m;
  m.seq = seq;
  m.tick = seq - 1;
  m.t = static_cast<std::int64_t>(seq) * 1'000'000;
  m.q = robotModel().nominalConfiguration();
  m.contact = {true, true};
  m.normal_force = {120.0, 120.0};
  msg::RobotState s;
  ifc::writeRobotState(m, s);
  s.header.seq = seq;
  return s;
}

msg::LocomotionPlan standingPlan(const Eigen::Vector3d& com, std::uint64_t tick,
                                 std::uint64_t next_tick) {
  ifc::Plan p;
  p.observation_tick = tick;
  p.observation_time = static_cast<std::int64_t>(tick) * 1'000'000;
  p.next_observation_tick = next_tick;
  p.horizon_start = p.observation_time;
  p.knot_dt = 0.04;
  p.knot_count = 10;
  for (int k = 0; k < 10; ++k) {
    p.knots[static_cast<std::size_t>(k)].com_position = com;
    p.knots[static_cast<std::size_t>(k)].force = {0, 0, robotModel().totalMass() * 9.81};
    p.knots[static_cast<std::size_t>(k)].stance_foot = 0;
  }
  msg::LocomotionPlan m;
  ifc::writePlan(p, m);
  return m;
}

constexpr std::int64_t kMs = 1'000'000;

TEST(WbcNode, AnswersEveryStateWithItsSeqAndItsGaitState) {
  WbcNode service = makeNode();
  for (std::uint64_t seq = 1; seq <= 5; ++seq) {
    const msg::JointCommand& cmd = service.onRobotState(standingState(seq), 100 * kMs + seq * kMs);
    EXPECT_EQ(cmd.state_seq, seq);
    EXPECT_EQ(cmd.header.sim_time_ns, static_cast<std::int64_t>(seq) * kMs);
    EXPECT_FALSE(cmd.pd_enabled);
    EXPECT_EQ(service.gaitState().state_seq, seq);
    EXPECT_EQ(service.gaitState().tick, seq - 1);
    EXPECT_EQ(service.gaitState().mode, msg::GaitMode::GAIT_STANDING);
  }
  EXPECT_EQ(service.commandsOut(), 5u);
  // no plan, no walk requested: standing balance, which is a normal mode
  EXPECT_EQ(service.mode(), ServiceMode::kStanding);
  const msg::ServiceHealth h = service.health();
  EXPECT_EQ(h.mode, msg::HealthMode::HEALTH_OK);
  EXPECT_EQ(h.messages_in, 5u);
  EXPECT_EQ(h.messages_out, 5u);
  EXPECT_EQ(h.solver_failures, 0u);
}

TEST(WbcNode, InLockstepAReSentStateGetsTheSameCommandWithoutASecondTick) {
  // the plant re-sends the state it waits on; how many copies arrive must not change the run
  WbcNode node = makeNode();
  node.onSimClock(clock(true));
  const msg::JointCommand first = node.onRobotState(standingState(1), kMs);
  const msg::GaitState gait = node.gaitState();
  msg::RobotState copy = standingState(1);
  copy.header.seq = 42;  // the same tick, re-sent under a new seq
  const msg::JointCommand again = node.onRobotState(copy, 2 * kMs);
  EXPECT_EQ(again.state_seq, 42u);
  EXPECT_EQ(again.torque, first.torque);
  EXPECT_EQ(node.gaitState().state_seq, gait.state_seq) << "the gait did not tick again";
  EXPECT_EQ(node.commandsOut(), 2u);
  // the next tick is a new controller tick
  EXPECT_EQ(node.onRobotState(standingState(2), 3 * kMs).state_seq, 2u);
  EXPECT_EQ(node.gaitState().tick, 1u);
}

TEST(WbcNode, StandingTorquesHoldTheNominalPose) {
  WbcNode service = makeNode();
  const msg::JointCommand& cmd = service.onRobotState(standingState(1), kMs);
  // knees carry the weight: clearly non-zero knee torques of the right sign on both legs
  const int rk = robotModel().jointIndex("right_knee"), lk = robotModel().jointIndex("left_knee");
  EXPECT_GT(std::abs(cmd.torque[rk]), 1.0);
  EXPECT_GT(std::abs(cmd.torque[lk]), 1.0);
  EXPECT_GT(cmd.torque[rk] * cmd.torque[lk], 0.0);
}

TEST(WbcNode, NanStateIsRejectedAndAnsweredWithDamping) {
  WbcNode service = makeNode();
  msg::RobotState s = standingState(7);
  s.joint_velocity[3] = std::numeric_limits<double>::quiet_NaN();
  const msg::JointCommand& cmd = service.onRobotState(s, kMs);
  EXPECT_EQ(cmd.state_seq, 7u);  // the lockstep still gets its answer
  EXPECT_TRUE(cmd.pd_enabled);
  EXPECT_GT(cmd.kd[0], 0.0);
  EXPECT_TRUE(msg::isFinite(cmd));
  EXPECT_EQ(service.mode(), ServiceMode::kInvalidState);
  EXPECT_EQ(service.health().rejected_invalid, 1u);
  // the next good state brings it back
  service.onRobotState(standingState(8), 2 * kMs);
  EXPECT_EQ(service.mode(), ServiceMode::kStanding);
}

TEST(WbcNode, StaleStateGivesJointDampingInRealtimeOnly) {
  const TscSettings settings = testSettings();
  WbcNode service(robotModel(), settings, ifc::GaitSettings{});
  service.onRobotState(standingState(1), 1000 * kMs);
  msg::JointCommand damping;
  EXPECT_FALSE(service.checkStale(1000 * kMs + 10 * kMs, damping));
  const auto late =
      1000 * kMs + static_cast<std::int64_t>(settings.safety.state_stale_s * 1e9) + kMs;
  ASSERT_TRUE(service.checkStale(late, damping));
  EXPECT_EQ(service.mode(), ServiceMode::kStateStale);
  EXPECT_TRUE(damping.pd_enabled);
  EXPECT_EQ(damping.state_seq, 0u);
  for (int j = 0; j < 18; ++j) {
    EXPECT_EQ(damping.torque[j], 0.0);
    EXPECT_EQ(damping.kp[j], 0.0);
    EXPECT_EQ(damping.kd[j], settings.safety.damping_kd);
  }
  EXPECT_EQ(service.health().mode, msg::HealthMode::HEALTH_SAFE_STOP);
  // lockstep: a quiet state stream is the plant's choice, not a fault
  service.onRobotState(standingState(2), late + kMs);
  service.onSimClock(clock(true));
  EXPECT_FALSE(service.checkStale(late + 10'000 * kMs, damping));
}

TEST(WbcNode, AWalkStartsOnlyWithAPlanAndGoesThroughTheWeightShift) {
  WbcNode node = makeNode();
  msg::VelocityCommand v;
  ifc::writeVelocityCommand({0.4, 0.0, 0.0, ifc::GaitRequest::kAuto, 0}, v);
  node.onVelocityCommand(v);
  node.onRobotState(standingState(1), kMs);
  EXPECT_EQ(node.gaitState().mode, msg::GaitMode::GAIT_STANDING) << "no plan yet";
  node.onPlan(standingPlan(node.workspace().data.com, 1, 0));
  node.onRobotState(standingState(2), 2 * kMs);
  EXPECT_EQ(node.gaitState().mode, msg::GaitMode::GAIT_WEIGHT_SHIFT);
  EXPECT_EQ(node.mode(), ServiceMode::kStanding);
  EXPECT_EQ(node.health().mode, msg::HealthMode::HEALTH_OK);
}

TEST(WbcNode, APlanAgesFromItsObservationNotFromItsArrival) {
  // the plan observed at 0 s arrives 100 ms late: it is fresh until safety.plan_stale_s (0.15 s)
  // after its observation, whenever it arrived, and delivering it again does not renew it
  WbcNode node = makeNode();
  node.onSimClock(clock(false));
  const Eigen::Vector3d com = node.workspace().data.com;
  for (std::uint64_t seq = 1; seq <= 100; ++seq) (void)node.onRobotState(standingState(seq), 0);
  node.onPlan(standingPlan(com, 0, 0));
  for (std::uint64_t seq = 101; seq <= 150; ++seq) (void)node.onRobotState(standingState(seq), 0);
  EXPECT_EQ(node.planLosses(), 0u) << "150 ms after its observation: fresh";
  for (std::uint64_t seq = 151; seq <= 160; ++seq) (void)node.onRobotState(standingState(seq), 0);
  EXPECT_EQ(node.planLosses(), 1u) << "160 ms after its observation: stale, 60 ms after arrival";
  node.onPlan(standingPlan(com, 0, 0));  // the same plan again
  for (std::uint64_t seq = 161; seq <= 170; ++seq) (void)node.onRobotState(standingState(seq), 0);
  EXPECT_EQ(node.planLosses(), 1u);
  EXPECT_NE(node.health().reason.view().find("plans lost"), std::string_view::npos)
      << node.health().reason.view();
  // a newer observation ends the loss
  node.onPlan(standingPlan(com, 165, 0));
  (void)node.onRobotState(standingState(171), 0);
  EXPECT_EQ(node.health().reason.view().find("plans lost"), std::string_view::npos);
}

TEST(WbcNode, InLockstepAnAnnouncedPlanIsAwaitedAndOlderPlansAreRejected) {
  WbcNode node = makeNode();
  node.onSimClock(clock(true));
  const Eigen::Vector3d com = robotModel().nominalConfiguration().head<3>();
  EXPECT_FALSE(node.planMissingFor(standingState(1))) << "nothing announced yet";
  node.onPlan(standingPlan(com, 0, 20));
  EXPECT_FALSE(node.planMissingFor(standingState(21)))
      << "tick 20: the plan of tick 20 comes later";
  EXPECT_TRUE(node.planMissingFor(standingState(22))) << "tick 21 needs the plan of tick 20";
  node.onPlan(standingPlan(com, 20, 40));
  EXPECT_FALSE(node.planMissingFor(standingState(22)));
  node.onPlan(standingPlan(com, 0, 20));  // a replayed old plan
  EXPECT_EQ(node.plansRejected(), 1u);
  EXPECT_FALSE(node.planMissingFor(standingState(22)));
  // a plan of the same observation delivered again (a duplicate on the link) is the same plan
  node.onPlan(standingPlan(com, 20, 40));
  EXPECT_EQ(node.plansRejected(), 1u);
  // realtime: never waits
  WbcNode rt = makeNode();
  rt.onSimClock(clock(false));
  rt.onPlan(standingPlan(com, 0, 20));
  EXPECT_FALSE(rt.planMissingFor(standingState(100)));
}

TEST(WbcNode, InLockstepWithAPlannerTheFirstPlanIsAwaitedAfterTickZero) {
  const Eigen::Vector3d com = robotModel().nominalConfiguration().head<3>();
  WbcNode node = makeNode();
  node.onSimClock(clock(true));
  node.awaitFirstPlan(true);
  EXPECT_FALSE(node.planMissingFor(standingState(1))) << "tick 0 is answered without a plan";
  node.onRobotState(standingState(1), kMs);
  EXPECT_TRUE(node.planMissingFor(standingState(2))) << "tick 1 needs the plan of tick 0";
  node.onPlan(standingPlan(com, 0, 20));
  EXPECT_FALSE(node.planMissingFor(standingState(2)));
  // the planner never came: after the app's bounded wait nothing is awaited until a plan comes
  WbcNode lost = makeNode();
  lost.onSimClock(clock(true));
  lost.awaitFirstPlan(true);
  lost.onRobotState(standingState(1), kMs);
  ASSERT_TRUE(lost.planMissingFor(standingState(2)));
  lost.planWaitTimedOut();
  EXPECT_FALSE(lost.planMissingFor(standingState(2)));
  // a controller that joins a run later (restarted) does not wait for a plan of tick 0
  WbcNode late = makeNode();
  late.onSimClock(clock(true));
  late.awaitFirstPlan(true);
  late.onRobotState(standingState(501), kMs);
  EXPECT_FALSE(late.planMissingFor(standingState(502)));
  // without a planner (the standing stack) nothing is awaited
  WbcNode alone = makeNode();
  alone.onSimClock(clock(true));
  alone.onRobotState(standingState(1), kMs);
  EXPECT_FALSE(alone.planMissingFor(standingState(2)));
}

}  // namespace
