// The planner nodes (messages in, LocomotionPlan out, no bus) on stride's robot model, for both
// baselines: the fields the MPC fills, the wrench F = M (p̈ − a_g) and its moment, the stance of
// the controller's GaitState, the lockstep protocol (due ticks, acks, re-sent states), bad input;
// and the whole-body controller's own plan evaluation and QP on the plan they publish.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <memory>

#include "stride/hlip/hlip.hpp"
#include "stride/interface/gait.hpp"
#include "stride/interface/plan.hpp"
#include "stride/model/model.hpp"
#include "stride/planners/node.hpp"
#include "stride/planners/robot.hpp"
#include "stride/test_support/robot_messages.hpp"
#include "stride/wbc/plan_reference.hpp"
#include "stride/wbc/settings.hpp"
#include "stride/wbc/tsc.hpp"
#include "stride/wmg/wmg.hpp"

namespace stride::planners {
namespace {

using test_support::nominalRobotState;
using test_support::robotModel;

constexpr std::int64_t kMs = 1'000'000;

// The controller's gait at the state's tick: walking on `stance` since `stance_start_ns`, or in
// double support (standing / weight shift towards the right foot, lift-off at `stance_start_ns`).
msg::GaitState gaitMessage(const msg::RobotState& state, interface::GaitMode mode, int stance,
                           std::int64_t stance_start_ns) {
  interface::GaitState g;
  g.state_seq = state.header.seq;
  g.tick = state.tick;
  g.t = state.header.sim_time_ns;
  g.mode = mode;
  g.stance_foot = stance;
  g.stance_start =
      mode == interface::GaitMode::kWeightShift ? state.header.sim_time_ns : stance_start_ns;
  g.planned_touchdown =
      mode == interface::GaitMode::kWeightShift ? stance_start_ns : stance_start_ns + 380 * kMs;
  msg::GaitState m;
  interface::writeGaitState(g, m);
  return m;
}

msg::SimClock lockstepClock() {
  msg::SimClock c;
  c.lockstep = true;
  c.step_s = 0.001;
  return c;
}

interface::GaitSettings gaitSettings() {
  return interface::loadGaitSettings(STRIDE_SOURCE_DIR "/deploy/config/gait.yaml");
}

Vec3 vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

std::unique_ptr<LipPlanner> makePlanner(const std::string& name) {
  const LipModel m = lipModelFromRobot(robotModel());
  if (name == "wmg") return std::make_unique<wmg::WmgPlanner>(wmg::WmgSettings{}, m);
  return std::make_unique<hlip::HlipPlanner>(hlip::HlipSettings{}, m);
}

class PlannerNodeTest : public ::testing::TestWithParam<std::string> {};

TEST(LipModelFromRobot, IsTheModelsMassHeightAndFoot) {
  const LipModel m = lipModelFromRobot(robotModel());
  EXPECT_NEAR(m.mass, 24.25, 0.01);
  EXPECT_NEAR(m.z0, 0.648, 1e-3);
  EXPECT_NEAR(m.l_h, 0.05, 1e-9);
  EXPECT_NEAR(m.l_t, 0.085, 1e-9);
}

// One lockstep cycle: the state and the gait of tick k in, the plan (and its ack) out.
struct Cycle {
  std::unique_ptr<LipPlanner> planner;
  std::unique_ptr<LipPlannerNode> node;
  explicit Cycle(const std::string& name) : planner(makePlanner(name)) {
    node = std::make_unique<LipPlannerNode>(robotModel(), *planner, gaitSettings(), 50.0);
    node->onSimClock(lockstepClock());
  }
  bool plan(std::int64_t t_ns, std::uint64_t seq, interface::GaitMode mode, int stance,
            std::int64_t stance_start_ns) {
    const msg::RobotState s = nominalRobotState(t_ns, seq);
    node->onRobotState(s, 0);
    node->onGaitState(gaitMessage(s, mode, stance, stance_start_ns));
    return node->step(0);
  }
};

TEST_P(PlannerNodeTest, AnswersTheStateAndGaitOfATickWithAFullPlanAndAnAck) {
  Cycle c(GetParam());
  msg::VelocityCommand cmd;
  cmd.vx = 0.4;
  c.node->onVelocityCommand(cmd);
  ASSERT_TRUE(c.plan(1000 * kMs, 7, interface::GaitMode::kWalking, 0, 1000 * kMs));
  const msg::LocomotionPlan& plan = c.node->planMessage();
  EXPECT_EQ(plan.header.source_id.view(), GetParam());
  EXPECT_EQ(plan.header.sim_time_ns, 1000 * kMs);
  EXPECT_EQ(plan.observation_seq, 7u);
  EXPECT_EQ(plan.observation_tick, 1000u);
  EXPECT_EQ(plan.next_observation_tick, 1020u);  // 50 Hz of sim time at 1 kHz
  EXPECT_EQ(plan.observation_sim_time_ns, 1000 * kMs);
  EXPECT_EQ(plan.horizon_start_ns, 1000 * kMs);  // the stance started now: on the knot grid
  EXPECT_NEAR(plan.knot_dt, 0.02, 1e-12);
  EXPECT_EQ(plan.knot_count, 32u);
  EXPECT_EQ(plan.stats.status, msg::SolveStatus::SOLVE_SOLVED);
  EXPECT_FALSE(plan.degraded);
  const msg::LockstepAck& ack = c.node->ackMessage();
  EXPECT_EQ(ack.tick, 1000u);
  EXPECT_EQ(ack.next_tick, 1020u);
  EXPECT_EQ(ack.service.view(), GetParam());
  // the gait's stance: right, 0.38 s (gait.yaml)
  EXPECT_EQ(plan.contact_mode, msg::ContactMode::CONTACT_RIGHT_STANCE);
  EXPECT_EQ(plan.current_stance.foot, 0u);
  EXPECT_DOUBLE_EQ(plan.stance_duration, 0.38);
  EXPECT_EQ(plan.stance_start_ns, 1000 * kMs);
  EXPECT_EQ(plan.stance_end_ns, 1380 * kMs);
  EXPECT_NEAR(plan.current_stance.position[2], 0.0, 1e-6);
  ASSERT_EQ(plan.next_footstep_count, 2u);
  EXPECT_EQ(plan.next_footsteps[0].foot, 1u);
  EXPECT_EQ(plan.next_footsteps[0].touchdown_time_ns, 1380 * kMs);
  EXPECT_EQ(plan.next_footsteps[0].liftoff_time_ns, 1000 * kMs);
  EXPECT_EQ(plan.next_footsteps[1].foot, 0u);
  EXPECT_EQ(plan.next_footsteps[1].touchdown_time_ns, 1760 * kMs);
  EXPECT_GT(plan.next_footsteps[0].position[1], plan.current_stance.position[1] + 0.079);
  const LipModel m = c.node->lipModel();
  const Vec3 com0 = vec(plan.knots[0].com_position);
  for (std::uint32_t k = 0; k < plan.knot_count; ++k) {
    const msg::SrbKnot& knot = plan.knots[k];
    // level torso; the CoM returns to z0 above the sole from the measured height (the nominal
    // posture's CoM is z0 above it, at rest: no vertical motion)
    EXPECT_EQ(knot.rpy[0], 0.0);
    EXPECT_EQ(knot.rpy[1], 0.0);
    EXPECT_NEAR(knot.com_position[2], m.z0, 1e-6);
    // F = M (p̈ − a_g): the weight, and the horizontal force towards the CoM from the CoP
    const Vec3 F = vec(knot.force);
    EXPECT_NEAR(F.z(), m.mass * m.gravity, 1e-6);
    const Vec3 M_c = vec(knot.moment);
    const Vec3 r = vec(knot.com_position) - vec(knot.foot_position);
    if (GetParam() == "hlip") {
      EXPECT_LT(M_c.norm(), 1e-9) << "passive ankle";
      // the force points along the leg (through the foot point and the CoM)
      EXPECT_LT(r.cross(F).norm(), 1e-6 * F.norm() * r.norm() + 1e-9) << "knot " << k;
    } else {
      // the moment is that of F at a CoP on the line foot (within 5 mm across it)
      const double yaw = knot.rpy[2];
      const Eigen::Matrix3d R_F = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
      const Vec3 m_F = R_F.transpose() * M_c;
      EXPECT_LE(std::abs(m_F.x()), 0.005 * F.z() + 1e-6) << "knot " << k;
      EXPECT_LE(m_F.y(), m.l_h * F.z() + 1e-6) << "knot " << k;
      EXPECT_GE(m_F.y(), -m.l_t * F.z() - 1e-6) << "knot " << k;
    }
  }
  (void)com0;
}

TEST_P(PlannerNodeTest, BringsAMeasuredVerticalMotionBackToZ0) {
  Cycle c(GetParam());
  msg::RobotState s = nominalRobotState(1000 * kMs, 1);
  s.base_linear_velocity[2] = 0.2;  // the CoM rising at 0.2 m/s, at z0 above the sole
  c.node->onRobotState(s, 0);
  c.node->onGaitState(gaitMessage(s, interface::GaitMode::kWalking, 0, 1000 * kMs));
  ASSERT_TRUE(c.node->step(0));
  const msg::LocomotionPlan& plan = c.node->planMessage();
  const LipModel& m = c.node->lipModel();
  // critically damped at ω = 10 rad/s: e(τ) = v0 τ e^{−ωτ}, the peak v0/(ω e) at τ = 1/ω
  const double tau = 5 * plan.knot_dt;
  EXPECT_NEAR(plan.knots[0].com_position[2] - m.z0, 0.0, 1e-9);
  EXPECT_NEAR(plan.knots[0].com_velocity[2], 0.2, 1e-9);
  EXPECT_NEAR(plan.knots[5].com_position[2] - m.z0, 0.2 * tau * std::exp(-10 * tau), 1e-9);
  EXPECT_LT(std::abs(plan.knots[31].com_position[2] - m.z0), 1e-3);
  // the planned vertical force brakes it: F_z = M (g + z̈), z̈(0) = −2 ω v0
  EXPECT_NEAR(plan.knots[0].force[2], m.mass * (m.gravity - 2 * 10 * 0.2), 1e-6);
}

TEST_P(PlannerNodeTest, TheWholeBodyControllerTracksThePlanUnchanged) {
  Cycle c(GetParam());
  ASSERT_TRUE(c.plan(0, 1, interface::GaitMode::kWalking, 0, 0));
  ASSERT_TRUE(c.plan(20 * kMs, 2, interface::GaitMode::kWalking, 0, 0));
  const msg::LocomotionPlan& plan = c.node->planMessage();
  const wbc::TscSettings settings =
      wbc::loadTscSettings(STRIDE_SOURCE_DIR "/deploy/config/tsc.yaml");
  wbc::TaskSpaceController tsc(robotModel(), settings);
  wbc::TscWorkspace ws(robotModel(), settings);
  const Eigen::VectorXd q = robotModel().nominalConfiguration();
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(robotModel().nv());
  ASSERT_TRUE(tsc.updateState(q, v, ws));
  wbc::PlanTracker tracker;
  wbc::TscReference ref;
  // through the protocol's one conversion, with the gait the controller's state machine would hold
  interface::Plan neutral;
  interface::readPlan(plan, neutral);
  interface::GaitState gait;
  gait.mode = interface::GaitMode::kWalking;
  gait.stance_foot = 0;
  gait.stance_start = 0;
  gait.planned_touchdown = 380 * kMs;
  wbc::SwingShape shape;
  shape.height = settings.swing.height;
  ASSERT_EQ(tracker.evaluate(neutral, gait, 30 * kMs, ws, shape, ref), wbc::PlanStatus::kOk);
  EXPECT_EQ(ref.contact, wbc::ContactState::kRightStance);
  EXPECT_NEAR(ref.com_position.z(), c.node->lipModel().z0 + plan.current_stance.position[2], 1e-6);
  EXPECT_EQ(tsc.solve(ref, ws), wbc::TscStatus::kSolved);
}

TEST_P(PlannerNodeTest, PlansForTheStanceOfTheControllersGait) {
  Cycle c(GetParam());
  // a late left stance that began at 0.5 s: the gait, not a clock of the planner's, says so
  ASSERT_TRUE(c.plan(600 * kMs, 1, interface::GaitMode::kWalking, 1, 500 * kMs));
  EXPECT_EQ(c.node->planMessage().current_stance.foot, 1u);
  EXPECT_EQ(c.node->planMessage().stance_start_ns, 500 * kMs);
  EXPECT_EQ(c.node->planMessage().stance_end_ns, 880 * kMs);
  // the touchdown is late (0.9 s > 0.88 s): planned as if the swing lands one knot from now
  ASSERT_TRUE(c.plan(900 * kMs, 2, interface::GaitMode::kWalking, 1, 500 * kMs));
  EXPECT_EQ(c.node->planMessage().current_stance.foot, 1u);
  EXPECT_EQ(c.node->planMessage().next_footsteps[0].touchdown_time_ns, 920 * kMs);
  EXPECT_EQ(c.node->counters().late_stances, 1u);
  // weight shift towards the right foot, lift-off at 1.5 s: the plan starts there
  ASSERT_TRUE(c.plan(1200 * kMs, 3, interface::GaitMode::kWeightShift, 0, 1500 * kMs));
  EXPECT_EQ(c.node->planMessage().current_stance.foot, 0u);
  EXPECT_EQ(c.node->planMessage().horizon_start_ns, 1500 * kMs);
  EXPECT_EQ(c.node->planMessage().stance_end_ns, 1880 * kMs);
  EXPECT_EQ(c.node->planMessage().observation_sim_time_ns, 1200 * kMs);
}

TEST_P(PlannerNodeTest, InLockstepPlansAtDueTicksOnceTheGaitOfTheSameTickIsIn) {
  Cycle c(GetParam());
  const msg::RobotState s0 = nominalRobotState(0, 1);
  c.node->onRobotState(s0, 0);
  EXPECT_FALSE(c.node->readyToSolve());  // no GaitState of tick 0 yet
  EXPECT_FALSE(c.node->step(0));
  EXPECT_EQ(c.node->health().mode, msg::HealthMode::HEALTH_DEGRADED);
  EXPECT_EQ(c.node->health().reason.view(), "waiting for GaitState");
  c.node->onGaitState(gaitMessage(s0, interface::GaitMode::kStanding, 0, 0));
  ASSERT_TRUE(c.node->readyToSolve());
  ASSERT_TRUE(c.node->step(0));
  EXPECT_EQ(c.node->health().mode, msg::HealthMode::HEALTH_OK);
  // the plant re-sends the state of tick 0 while it waits: the same plan and ack again, no solve
  c.node->onRobotState(s0, 0);
  EXPECT_FALSE(c.node->step(0));
  EXPECT_TRUE(c.node->takeRepeatOwed());
  EXPECT_FALSE(c.node->takeRepeatOwed());
  // ticks 1..19 are not due
  for (std::int64_t t = 1; t < 20; ++t)
    EXPECT_FALSE(c.plan(t * kMs, 1 + t, interface::GaitMode::kStanding, 0, 0));
  EXPECT_EQ(c.node->counters().plans_out, 1u);
  ASSERT_TRUE(c.plan(20 * kMs, 21, interface::GaitMode::kStanding, 0, 0));
  EXPECT_EQ(c.node->ackMessage().tick, 20u);
  EXPECT_EQ(c.node->ackMessage().next_tick, 40u);
}

TEST_P(PlannerNodeTest, RejectsANonFiniteStateAndCountsIt) {
  Cycle c(GetParam());
  msg::RobotState bad = nominalRobotState(0, 1);
  bad.joint_velocity[3] = std::nan("");
  c.node->onRobotState(bad, 0);
  bad = nominalRobotState(0, 2);
  bad.base_orientation = {2.0, 0.0, 0.0, 0.0};
  c.node->onRobotState(bad, 0);
  msg::VelocityCommand cmd;
  cmd.vx = std::numeric_limits<double>::infinity();
  c.node->onVelocityCommand(cmd);
  EXPECT_FALSE(c.node->step(0));
  EXPECT_EQ(c.node->health().reason.view(), "waiting for RobotState");
  c.node->setBusCounters(0, 0);
  EXPECT_EQ(c.node->health().rejected_invalid, 3u);
  EXPECT_EQ(c.node->counters().plans_out, 0u);
  EXPECT_TRUE(c.plan(0, 3, interface::GaitMode::kStanding, 0, 0));
}

// With use_external_force_estimate, the pendulum is planned with the controller's estimate of
// the push (GaitState.external_force): p̈ = λ² (p − c) + F/M. In H-LIP's first stance the knots are
// the closed-form pendulum about the current foot, so against the plan without it the CoM moves
// by (cosh λt − 1) F/(M λ²) and the contact force by (cosh λt − 1) F.
TEST(LipPlannerNode, PlansWithTheControllersForceEstimateWhenAsked) {
  const LipModel m = lipModelFromRobot(robotModel());
  hlip::HlipSettings with;
  with.use_external_force_estimate = true;
  hlip::HlipPlanner plain_planner(hlip::HlipSettings{}, m), pushed_planner(with, m);
  LipPlannerNode plain(robotModel(), plain_planner, gaitSettings(), 50.0);
  LipPlannerNode pushed(robotModel(), pushed_planner, gaitSettings(), 50.0);
  const msg::RobotState s = nominalRobotState(1000 * kMs, 1);
  msg::GaitState g = gaitMessage(s, interface::GaitMode::kWalking, 0, 1000 * kMs);
  g.external_force_estimate = {-50.0, 0.0, 0.0};
  for (LipPlannerNode* node : {&plain, &pushed}) {
    node->onSimClock(lockstepClock());
    node->onRobotState(s, 0);
    node->onGaitState(g);
    ASSERT_TRUE(node->step(0));
  }
  const msg::LocomotionPlan &a = plain.planMessage(), &b = pushed.planMessage();
  const double lambda = m.lambda(), F = -50.0;
  for (int k = 0; k < 19; ++k) {  // the first stance: 0.38 s of 0.02 s knots
    const double t = k * a.knot_dt, c = std::cosh(lambda * t) - 1.0;
    const auto K = static_cast<std::size_t>(k);
    EXPECT_NEAR(b.knots[K].com_position[0] - a.knots[K].com_position[0],
                c * F / (m.mass * lambda * lambda), 1e-9)
        << "knot " << k;
    EXPECT_NEAR(b.knots[K].force[0] - a.knots[K].force[0], c * F, 1e-6) << "knot " << k;
    EXPECT_NEAR(b.knots[K].com_position[1], a.knots[K].com_position[1], 1e-12);
  }
  // and it steps back further, against the push
  EXPECT_LT(b.next_footsteps[0].position[0], a.next_footsteps[0].position[0] - 0.02);
}

TEST(LipPlannerNode, RefusesAPlannerWhoseStanceDurationIsNotTheGaits) {
  hlip::HlipSettings s;
  s.T_SSP = 0.4;
  hlip::HlipPlanner planner(s, lipModelFromRobot(robotModel()));
  try {
    LipPlannerNode node(robotModel(), planner, gaitSettings(), 50.0);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("stance duration 0.4 s is not the gait's T_st = 0.38 s"),
              std::string::npos)
        << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Baselines, PlannerNodeTest, ::testing::Values("wmg", "hlip"));

}  // namespace
}  // namespace stride::planners
