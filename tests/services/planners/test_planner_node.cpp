// The planner nodes (messages in, LocomotionPlan out, no bus) on stride's robot model, for both
// baselines: the fields the MPC fills, the wrench F = M (p̈ − a_g) and its moment, the gait, bad
// input; and the whole-body controller's own plan evaluation and QP on the plan they publish.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <memory>

#include "stride/hlip/hlip.hpp"
#include "stride/interface/gait.hpp"
#include "stride/interface/plan.hpp"
#include "stride/model/model.hpp"
#include "stride/planners/node.hpp"
#include "stride/planners/plan_message.hpp"
#include "stride/planners/robot.hpp"
#include "stride/wbc/plan_reference.hpp"
#include "stride/wbc/settings.hpp"
#include "stride/wbc/tsc.hpp"
#include "stride/wmg/wmg.hpp"

namespace stride::planners {
namespace {

const model::RobotModel& robot() {
  static const model::RobotModel r = model::loadRobotModel(model::defaultModelPath());
  return r;
}

msg::RobotState nominalState(std::int64_t sim_time_ns, std::uint64_t seq) {
  const model::RobotModel& r = robot();
  msg::RobotState s;
  const Eigen::VectorXd& q = r.nominalConfiguration();
  for (int i = 0; i < 3; ++i) s.base_position[static_cast<std::size_t>(i)] = q(i);
  for (int i = 0; i < 4; ++i) s.base_orientation[static_cast<std::size_t>(i)] = q(3 + i);
  for (int j = 0; j < r.numJoints(); ++j) s.joint_position[static_cast<std::size_t>(j)] = q(7 + j);
  s.foot_contact = {true, true};
  s.header.sim_time_ns = sim_time_ns;
  s.header.seq = seq;
  return s;
}

Vec3 vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

std::unique_ptr<LipPlanner> makePlanner(const std::string& name) {
  const LipModel m = lipModelFromRobot(robot());
  if (name == "wmg") return std::make_unique<wmg::WmgPlanner>(wmg::WmgSettings{}, m);
  return std::make_unique<hlip::HlipPlanner>(hlip::HlipSettings{}, m);
}

class PlannerNodeTest : public ::testing::TestWithParam<std::string> {};

TEST(LipModelFromRobot, IsTheModelsMassHeightAndFoot) {
  const LipModel m = lipModelFromRobot(robot());
  EXPECT_NEAR(m.mass, 24.25, 0.01);
  EXPECT_NEAR(m.z0, 0.648, 1e-3);
  EXPECT_NEAR(m.l_h, 0.05, 1e-9);
  EXPECT_NEAR(m.l_t, 0.085, 1e-9);
}

TEST_P(PlannerNodeTest, AnswersARobotStateWithAFullPlan) {
  const auto planner = makePlanner(GetParam());
  LipPlannerNode node(robot(), *planner);
  msg::VelocityCommand cmd;
  cmd.vx = 0.4;
  node.onVelocityCommand(cmd);
  msg::LocomotionPlan plan;
  ASSERT_TRUE(node.onRobotState(nominalState(1'000'000'000, 7), plan));
  EXPECT_EQ(plan.header.source_id.view(), GetParam());
  EXPECT_EQ(plan.header.sim_time_ns, 1'000'000'000);
  EXPECT_EQ(plan.observation_seq, 7u);
  EXPECT_EQ(plan.observation_sim_time_ns, 1'000'000'000);
  EXPECT_EQ(plan.horizon_start_ns, 1'000'000'000);  // the gait started now: on the knot grid
  EXPECT_NEAR(plan.knot_dt, 0.02, 1e-12);
  EXPECT_EQ(plan.knot_count, 32u);
  EXPECT_EQ(plan.stats.status, msg::SolveStatus::SOLVE_SOLVED);
  EXPECT_FALSE(plan.degraded);
  // the gait: right stance first (both feet down), 0.38 s
  EXPECT_EQ(plan.contact_mode, msg::ContactMode::CONTACT_RIGHT_STANCE);
  EXPECT_EQ(plan.current_stance.foot, 0u);
  EXPECT_DOUBLE_EQ(plan.stance_duration, 0.38);
  EXPECT_EQ(plan.stance_start_ns, 1'000'000'000);
  EXPECT_EQ(plan.stance_end_ns, 1'380'000'000);
  EXPECT_NEAR(plan.current_stance.position[2], 0.0, 1e-6);
  ASSERT_EQ(plan.next_footstep_count, 2u);
  EXPECT_EQ(plan.next_footsteps[0].foot, 1u);
  EXPECT_EQ(plan.next_footsteps[0].touchdown_time_ns, 1'380'000'000);
  EXPECT_EQ(plan.next_footsteps[0].liftoff_time_ns, 1'000'000'000);
  EXPECT_EQ(plan.next_footsteps[1].foot, 0u);
  EXPECT_EQ(plan.next_footsteps[1].touchdown_time_ns, 1'760'000'000);
  EXPECT_GT(plan.next_footsteps[0].position[1], plan.current_stance.position[1] + 0.079);
  const LipModel m = node.lipModel();
  for (std::uint32_t k = 0; k < plan.knot_count; ++k) {
    const msg::SrbKnot& knot = plan.knots[k];
    // level torso, the CoM at z0 above the sole
    EXPECT_EQ(knot.rpy[0], 0.0);
    EXPECT_EQ(knot.rpy[1], 0.0);
    EXPECT_NEAR(knot.com_position[2], m.z0, 1e-6);
    // F = M (p̈ − a_g): the weight, and the horizontal force towards the CoM from the CoP
    const Vec3 F = vec(knot.force);
    EXPECT_NEAR(F.z(), m.mass * m.gravity, 1e-9);
    const Vec3 M_c = vec(knot.moment);
    const Vec3 r = vec(knot.com_position) - vec(knot.foot_position);
    if (GetParam() == "hlip") {
      EXPECT_EQ(M_c.norm(), 0.0) << "passive ankle";
      // the force points along the leg (through the foot point and the CoM)
      EXPECT_LT(r.cross(F).norm(), 1e-6 * F.norm() * r.norm() + 1e-9) << "knot " << k;
    } else {
      // the moment is that of F at a CoP on the line foot (within 5 mm across it)
      const double yaw = knot.rpy[2];
      const Eigen::Matrix3d R_F = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
      const Vec3 m_F = R_F.transpose() * M_c;
      EXPECT_LE(std::abs(m_F.x()), 0.005 * F.z() + 1e-9) << "knot " << k;
      EXPECT_LE(m_F.y(), m.l_h * F.z() + 1e-9) << "knot " << k;
      EXPECT_GE(m_F.y(), -m.l_t * F.z() - 1e-9) << "knot " << k;
    }
  }
}

TEST_P(PlannerNodeTest, TheWholeBodyControllerTracksThePlanUnchanged) {
  const auto planner = makePlanner(GetParam());
  LipPlannerNode node(robot(), *planner);
  msg::LocomotionPlan plan;
  ASSERT_TRUE(node.onRobotState(nominalState(0, 1), plan));
  // plan 0.1 s later: the stance is still right
  ASSERT_TRUE(node.onRobotState(nominalState(100'000'000, 2), plan));
  const wbc::TscSettings settings =
      wbc::loadTscSettings(STRIDE_SOURCE_DIR "/deploy/config/tsc.yaml");
  wbc::TaskSpaceController tsc(robot(), settings);
  wbc::TscWorkspace ws(robot(), settings);
  const Eigen::VectorXd q = robot().nominalConfiguration();
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(robot().nv());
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
  gait.planned_touchdown = 380'000'000;
  wbc::SwingShape shape;
  shape.height = settings.swing.height;
  ASSERT_EQ(tracker.evaluate(neutral, gait, 110'000'000, ws, shape, ref), wbc::PlanStatus::kOk);
  EXPECT_EQ(ref.contact, wbc::ContactState::kRightStance);
  EXPECT_NEAR(ref.com_position.z(), node.lipModel().z0 + plan.current_stance.position[2], 1e-6);
  EXPECT_EQ(tsc.solve(ref, ws), wbc::TscStatus::kSolved);
}

TEST_P(PlannerNodeTest, TheGaitAlternatesEveryStanceDuration) {
  const auto planner = makePlanner(GetParam());
  LipPlannerNode node(robot(), *planner);
  msg::LocomotionPlan plan;
  std::uint64_t seq = 0;
  for (std::int64_t t = 0; t <= 800'000'000; t += 20'000'000) {
    ASSERT_TRUE(node.onRobotState(nominalState(t, ++seq), plan));
    const int expected = (t < 380'000'000 || t >= 760'000'000) ? 0 : 1;
    EXPECT_EQ(static_cast<int>(plan.current_stance.foot), expected) << "t = " << t;
    EXPECT_LE(plan.horizon_start_ns, t);
    EXPECT_GT(plan.horizon_start_ns, t - 20'000'001);
  }
}

TEST_P(PlannerNodeTest, RejectsANonFiniteStateAndCountsIt) {
  const auto planner = makePlanner(GetParam());
  LipPlannerNode node(robot(), *planner);
  msg::LocomotionPlan plan;
  msg::RobotState bad = nominalState(0, 1);
  bad.joint_velocity[3] = std::nan("");
  EXPECT_FALSE(node.onRobotState(bad, plan));
  bad = nominalState(0, 2);
  bad.base_orientation = {2.0, 0.0, 0.0, 0.0};
  EXPECT_FALSE(node.onRobotState(bad, plan));
  msg::VelocityCommand cmd;
  cmd.vx = std::numeric_limits<double>::infinity();
  node.onVelocityCommand(cmd);
  EXPECT_EQ(node.command().vx, 0.0);
  EXPECT_EQ(node.counters().rejected_invalid, 3u);
  EXPECT_EQ(node.counters().plans_out, 0u);
  EXPECT_TRUE(node.onRobotState(nominalState(0, 3), plan));
}

INSTANTIATE_TEST_SUITE_P(Baselines, PlannerNodeTest, ::testing::Values("wmg", "hlip"));

}  // namespace
}  // namespace stride::planners
