// The service logic without a bus: one JointCommand per RobotState with its seq, standing balance
// without a plan, joint damping on a stale state stream, NaN states rejected, and all of it visible
// in ServiceHealth.
#include <gtest/gtest.h>

#include "stride/wbc/service.hpp"
#include "tsc_fixture.hpp"

namespace {

using namespace stride::wbc;
namespace msg = stride::msg;
using stride::wbc::testing::robotModel;
using stride::wbc::testing::testSettings;

msg::RobotState standingState(std::uint64_t seq) {
  const Eigen::VectorXd q = robotModel().nominalConfiguration();
  msg::RobotState s;
  s.header.seq = seq;
  s.header.sim_time_ns = static_cast<std::int64_t>(seq) * 1'000'000;
  for (int i = 0; i < 3; ++i) s.base_position[i] = q(i);
  for (int i = 0; i < 4; ++i) s.base_orientation[i] = q(3 + i);
  for (int j = 0; j < 18; ++j) s.joint_position[j] = q(7 + j);
  s.foot_contact = {true, true};
  return s;
}

constexpr std::int64_t kMs = 1'000'000;

TEST(WbcService, AnswersEveryStateWithItsSeq) {
  WbcService service(robotModel(), testSettings());
  for (std::uint64_t seq = 1; seq <= 5; ++seq) {
    const msg::JointCommand& cmd = service.onRobotState(standingState(seq), 100 * kMs + seq * kMs);
    EXPECT_EQ(cmd.state_seq, seq);
    EXPECT_EQ(cmd.header.sim_time_ns, static_cast<std::int64_t>(seq) * kMs);
    EXPECT_FALSE(cmd.pd_enabled);
  }
  EXPECT_EQ(service.commandsOut(), 5u);
  // no plan: standing balance, reported as degraded with the reason
  EXPECT_EQ(service.mode(), ServiceMode::kStanding);
  const msg::ServiceHealth h = service.health();
  EXPECT_EQ(h.mode, msg::HealthMode::HEALTH_DEGRADED);
  EXPECT_NE(std::string(h.reason.view()).find("no plan"), std::string::npos);
  EXPECT_EQ(h.messages_in, 5u);
  EXPECT_EQ(h.messages_out, 5u);
  EXPECT_EQ(h.solver_failures, 0u);
}

TEST(WbcService, StandingTorquesHoldTheNominalPose) {
  WbcService service(robotModel(), testSettings());
  const msg::JointCommand& cmd = service.onRobotState(standingState(1), kMs);
  // knees carry the weight: clearly non-zero knee torques of the right sign on both legs
  const int rk = robotModel().jointIndex("right_knee"), lk = robotModel().jointIndex("left_knee");
  EXPECT_GT(std::abs(cmd.torque[rk]), 1.0);
  EXPECT_GT(std::abs(cmd.torque[lk]), 1.0);
  EXPECT_GT(cmd.torque[rk] * cmd.torque[lk], 0.0);
}

TEST(WbcService, NanStateIsRejectedAndAnsweredWithDamping) {
  WbcService service(robotModel(), testSettings());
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

TEST(WbcService, StaleStateGivesJointDamping) {
  const TscSettings settings = testSettings();
  WbcService service(robotModel(), settings);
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
  service.setLockstep(true);
  EXPECT_FALSE(service.checkStale(late + 10'000 * kMs, damping));
}

TEST(WbcService, FreshPlanIsTrackedAndAnExpiredOneFallsBackToStanding) {
  WbcService service(robotModel(), testSettings());
  service.onRobotState(standingState(1), kMs);
  const Eigen::Vector3d com = service.workspace().data.com;
  msg::LocomotionPlan plan;
  plan.horizon_start_ns = 0;
  plan.knot_dt = 0.04;
  plan.knot_count = 10;
  for (int k = 0; k < 10; ++k) {
    plan.knots[k].com_position = {com.x(), com.y(), com.z()};
    plan.knots[k].force = {0, 0, robotModel().totalMass() * 9.81};
    plan.knots[k].contact_mode = msg::ContactMode::CONTACT_DOUBLE_SUPPORT;
  }
  service.onPlan(plan);
  service.onRobotState(standingState(2), 2 * kMs);
  EXPECT_EQ(service.mode(), ServiceMode::kTracking);
  EXPECT_EQ(service.health().mode, msg::HealthMode::HEALTH_OK);
  // sim time 0.5 s is after the 0.4 s horizon
  msg::RobotState late = standingState(500);
  service.onRobotState(late, 3 * kMs);
  EXPECT_EQ(service.mode(), ServiceMode::kStanding);
  EXPECT_NE(service.reason().find("expired"), std::string::npos);
}

}  // namespace
