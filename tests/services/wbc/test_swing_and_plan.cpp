// Swing-foot trajectory (boundary conditions, clearance, derivatives by finite differences) and the
// evaluation of a time-indexed LocomotionPlan at the current sim time.
#include <gtest/gtest.h>

#include "stride/wbc/plan_reference.hpp"
#include "tsc_fixture.hpp"

namespace {

using namespace stride::wbc;
namespace msg = stride::msg;
using stride::wbc::testing::robotModel;
using stride::wbc::testing::standingQ;
using stride::wbc::testing::testSettings;
using stride::wbc::testing::zeroV;

SwingTrajectory exampleSwing() {
  SwingTrajectory s;
  s.liftoff_position = {0.0, -0.1, 0.0};
  s.touchdown_position = {0.25, -0.08, 0.04};
  s.liftoff_yaw = 0.1;
  s.touchdown_yaw = 0.3;
  s.liftoff_time = 1.0;
  s.touchdown_time = 1.4;
  s.height = 0.08;
  return s;
}

TEST(SwingTrajectory, StartsAndEndsAtRestAtTheFootholds) {
  const SwingTrajectory s = exampleSwing();
  const SwingSample a = s.evaluate(1.0), b = s.evaluate(1.4);
  EXPECT_LT((a.position - s.liftoff_position).norm(), 1e-12);
  EXPECT_LT((b.position - s.touchdown_position).norm(), 1e-12);
  EXPECT_LT(a.velocity.norm() + b.velocity.norm(), 1e-12);
  EXPECT_LT(a.acceleration.norm() + b.acceleration.norm(), 1e-9);
  EXPECT_NEAR(b.yaw, 0.3, 1e-12);
  // clamped outside the swing window
  EXPECT_LT((s.evaluate(0.5).position - s.liftoff_position).norm(), 1e-12);
  EXPECT_LT((s.evaluate(2.0).position - s.touchdown_position).norm(), 1e-12);
}

TEST(SwingTrajectory, ClearsTheGroundAtMidSwing) {
  const SwingTrajectory s = exampleSwing();
  const SwingSample mid = s.evaluate(1.2);
  // the straight line is at 0.02 m at mid-swing; the clearance adds h there
  EXPECT_NEAR(mid.position.z(), 0.02 + 0.08, 1e-12);
}

TEST(SwingTrajectory, DerivativesMatchFiniteDifferences) {
  const SwingTrajectory s = exampleSwing();
  const double h = 1e-6;
  for (const double t : {1.05, 1.13, 1.2, 1.31, 1.39}) {
    const SwingSample m = s.evaluate(t - h), c = s.evaluate(t), p = s.evaluate(t + h);
    EXPECT_LT((c.velocity - (p.position - m.position) / (2 * h)).norm(), 1e-6) << t;
    EXPECT_LT((c.acceleration - (p.velocity - m.velocity) / (2 * h)).norm(), 1e-5) << t;
    EXPECT_NEAR(c.yaw_rate, (p.yaw - m.yaw) / (2 * h), 1e-6);
  }
}

msg::LocomotionPlan examplePlan(msg::ContactMode mode) {
  msg::LocomotionPlan plan;
  plan.horizon_start_ns = 2'000'000'000;
  plan.knot_dt = 0.04;
  plan.knot_count = 3;
  for (int k = 0; k < 3; ++k) {
    auto& knot = plan.knots[k];
    knot.com_position = {0.1 * k, 0.0, 0.6};
    knot.com_velocity = {1.0 + k, 0.0, 0.0};
    knot.rpy = {0.0, 0.0, 0.2 * k};
    knot.rpy_rate = {0.0, 0.0, 5.0};
    knot.force = {0.0, 0.0, 240.0};
    knot.contact_mode = mode;
  }
  plan.contact_mode = mode;
  plan.stance_end_ns = 2'300'000'000;
  return plan;
}

class PlanTest : public ::testing::Test {
 protected:
  PlanTest() : tsc(robotModel(), testSettings()), ws(robotModel(), tsc.settings()) {
    EXPECT_TRUE(tsc.updateState(standingQ(), zeroV(), ws));
  }
  TaskSpaceController tsc;
  TscWorkspace ws;
  PlanTracker tracker;
};

TEST_F(PlanTest, InterpolatesKnotsAtTheCurrentTime) {
  const msg::LocomotionPlan plan = examplePlan(msg::ContactMode::CONTACT_DOUBLE_SUPPORT);
  TscReference ref;
  // halfway between knots 0 and 1
  ASSERT_EQ(tracker.evaluate(plan, 2'020'000'000, ws, 0.08, ref), PlanStatus::kOk);
  EXPECT_EQ(ref.contact, ContactState::kDoubleSupport);
  EXPECT_NEAR(ref.com_position.x(), 0.05, 1e-12);
  EXPECT_NEAR(ref.com_velocity.x(), 1.5, 1e-12);
  EXPECT_NEAR(ref.com_acceleration.x(), 1.0 / 0.04, 1e-9);
  EXPECT_NEAR(ref.torso_omega.z(), 5.0, 1e-12);
  const double yaw = std::atan2(ref.torso_rotation(1, 0), ref.torso_rotation(0, 0));
  EXPECT_NEAR(yaw, 0.1, 1e-12);
  // double support splits the planned wrench
  EXPECT_NEAR(ref.foot_wrench[0](2), 120.0, 1e-12);
  EXPECT_NEAR(ref.foot_wrench[1](2), 120.0, 1e-12);
}

TEST_F(PlanTest, ExpiresAfterItsHorizon) {
  const msg::LocomotionPlan plan = examplePlan(msg::ContactMode::CONTACT_DOUBLE_SUPPORT);
  TscReference ref;
  EXPECT_EQ(planHorizonEnd(plan), 2'120'000'000);
  EXPECT_EQ(tracker.evaluate(plan, 2'119'000'000, ws, 0.08, ref), PlanStatus::kOk);
  EXPECT_EQ(tracker.evaluate(plan, 2'121'000'000, ws, 0.08, ref), PlanStatus::kExpired);
  msg::LocomotionPlan empty;
  EXPECT_EQ(tracker.evaluate(empty, 0, ws, 0.08, ref), PlanStatus::kEmpty);
  EXPECT_EQ(
      tracker.evaluate(examplePlan(msg::ContactMode::CONTACT_FLIGHT), 2'000'000'000, ws, 0.08, ref),
      PlanStatus::kFlight);
}

TEST_F(PlanTest, SwingGoesFromWhereTheFootWasToThePlannedFoothold) {
  msg::LocomotionPlan plan = examplePlan(msg::ContactMode::CONTACT_RIGHT_STANCE);
  plan.knot_count = 10;
  for (int k = 3; k < 10; ++k) plan.knots[k] = plan.knots[2];
  plan.next_footstep_count = 1;
  plan.next_footsteps[0].foot = 1;  // left foot swings
  plan.next_footsteps[0].position = {0.2, 0.1, 0.0};
  plan.next_footsteps[0].yaw = 0.0;
  plan.next_footsteps[0].touchdown_time_ns = 2'300'000'000;
  TscReference ref;
  ASSERT_EQ(tracker.evaluate(plan, 2'000'000'000, ws, 0.08, ref), PlanStatus::kOk);
  EXPECT_EQ(ref.contact, ContactState::kRightStance);
  EXPECT_LT((ref.swing.position - ws.X_WF[1].translation).norm(), 1e-9);
  EXPECT_EQ(ref.foot_wrench[1].norm(), 0.0);
  EXPECT_NEAR(ref.foot_wrench[0](2), 240.0, 1e-12);
  ASSERT_EQ(tracker.evaluate(plan, 2'300'000'000, ws, 0.08, ref), PlanStatus::kOk);
  EXPECT_LT((ref.swing.position - Eigen::Vector3d(0.2, 0.1, 0.0)).norm(), 1e-9);
  EXPECT_NEAR(tracker.swing().liftoff_time, 2.0, 1e-12);
}

}  // namespace
