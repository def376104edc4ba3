// The swing trajectory (stride/wbc/swing_trajectory.hpp): boundary conditions, the apex clearance,
// derivatives by finite differences, no jump in position, velocity or acceleration when the
// foothold moves, the late-touchdown descent, the landing pitch; and the plan tracker
// (plan_reference.hpp): knots at the current time, contact from the gait, the contact-consistent
// wrench hold, the swing aimed at the plan's foothold; the external wrench observer on a synthetic
// momentum history.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "stride/wbc/plan_reference.hpp"
#include "stride/wbc/wrench_observer.hpp"
#include "tsc_fixture.hpp"

namespace {

using namespace stride::wbc;
namespace ifc = stride::interface;
using stride::test_support::robotModel;
using stride::wbc::testing::standingQ;
using stride::wbc::testing::testSettings;
using stride::wbc::testing::zeroV;

SwingTarget target(double x, double y, double z, double t) {
  SwingTarget g;
  g.position = {x, y, z};
  g.yaw = 0.3;
  g.time = t;
  return g;
}

SwingTrajectory exampleSwing(SwingShape shape = {}) {
  SwingTrajectory s;
  s.start(1.0, {0.0, -0.1, 0.0}, 0.1, 0.0, target(0.25, -0.08, 0.04, 1.38), shape);
  return s;
}

TEST(SwingTrajectory, LeavesAtRestAndArrivesDescendingAtTheFoothold) {
  const SwingShape shape;
  const SwingTrajectory s = exampleSwing(shape);
  const SwingSample a = s.evaluate(1.0), b = s.evaluate(1.38);
  EXPECT_LT((a.position - Eigen::Vector3d(0.0, -0.1, 0.0)).norm(), 1e-12);
  EXPECT_LT(a.velocity.norm(), 1e-12);
  EXPECT_LT((b.position - Eigen::Vector3d(0.25, -0.08, 0.04)).norm(), 1e-9);
  EXPECT_LT(b.velocity.head<2>().norm(), 1e-9);
  EXPECT_NEAR(b.velocity.z(), -shape.touchdown_speed, 1e-9);
  EXPECT_NEAR(b.yaw, 0.3, 1e-12);
  EXPECT_NEAR(b.yaw_rate, 0.0, 1e-9);
}

TEST(SwingTrajectory, TheApexClearsTheHigherEndByTheHeight) {
  const SwingTrajectory s = exampleSwing();
  double top = -1;
  for (double t = 1.0; t <= 1.38; t += 1e-3) top = std::max(top, s.evaluate(t).position.z());
  EXPECT_NEAR(top, 0.04 + 0.08, 1e-6);
  EXPECT_NEAR(s.evaluate(1.19).position.z(), 0.12, 1e-9) << "the apex is at mid-swing";
  // terrain reported under the path raises it
  SwingTrajectory over;
  over.start(1.0, {0, 0, 0}, 0, 0, target(0.3, 0, 0, 1.38), SwingShape{}, 0.05);
  EXPECT_NEAR(over.apexHeight(), 0.05 + 0.08, 1e-12);
}

TEST(SwingTrajectory, DerivativesMatchFiniteDifferences) {
  const SwingTrajectory s = exampleSwing();
  const double h = 1e-6;
  for (const double t : {1.05, 1.13, 1.2, 1.31, 1.37, 1.40, 1.45}) {
    const SwingSample m = s.evaluate(t - h), c = s.evaluate(t), p = s.evaluate(t + h);
    EXPECT_LT((c.velocity - (p.position - m.position) / (2 * h)).norm(), 1e-6) << t;
    EXPECT_LT((c.acceleration - (p.velocity - m.velocity) / (2 * h)).norm(), 1e-4) << t;
    EXPECT_NEAR(c.yaw_rate, (p.yaw - m.yaw) / (2 * h), 1e-6) << t;
  }
}

TEST(SwingTrajectory, AMovedFootholdIsReplannedWithoutAJump) {
  for (const double t_move : {1.08, 1.19, 1.30}) {  // before, at and after the apex
    SwingTrajectory s = exampleSwing();
    const SwingSample before = s.evaluate(t_move);
    ASSERT_TRUE(s.retarget(t_move, target(0.32, -0.02, 0.06, 1.40)));
    const SwingSample after = s.evaluate(t_move);
    EXPECT_LT((after.position - before.position).norm(), 1e-9) << t_move;
    EXPECT_LT((after.velocity - before.velocity).norm(), 1e-9) << t_move;
    EXPECT_LT((after.acceleration - before.acceleration).norm(), 1e-6) << t_move;
    EXPECT_NEAR(after.yaw - before.yaw, 0.0, 1e-12);
    const SwingSample end = s.evaluate(1.40);
    EXPECT_LT((end.position - Eigen::Vector3d(0.32, -0.02, 0.06)).norm(), 1e-9) << t_move;
  }
  // too close to touchdown: the target is frozen
  SwingTrajectory s = exampleSwing();
  EXPECT_FALSE(s.retarget(1.37, target(0.5, 0.0, 0.0, 1.38)));
  EXPECT_FALSE(s.retarget(1.1, target(0.25, -0.08, 0.04, 1.38))) << "an unchanged target";
}

TEST(SwingTrajectory, LateItKeepsDescendingAtTheDescentSpeedHoldingXY) {
  const SwingShape shape;
  const SwingTrajectory s = exampleSwing(shape);
  const SwingSample late = s.evaluate(1.38 + 0.1);
  EXPECT_NEAR(late.velocity.z(), -shape.descent_speed, 1e-9);
  EXPECT_LT(late.position.z(), 0.04 - 0.02);
  EXPECT_LT((late.position.head<2>() - Eigen::Vector2d(0.25, -0.08)).norm(), 1e-9);
  // the speed ramps: continuous at the scheduled touchdown
  EXPECT_NEAR(s.evaluate(1.38 + 1e-7).velocity.z(), -shape.touchdown_speed, 1e-4);
}

TEST(SwingTrajectory, TheFootLandsPitchedToTheFootholdsSurface) {
  SwingTarget g = target(0.3, 0.0, 0.05, 1.38);
  const double slope = 10 * M_PI / 180;
  g.yaw = 0.0;
  g.normal = {-std::sin(slope), 0.0, std::cos(slope)};  // rising along +x
  SwingTrajectory s;
  s.start(1.0, {0, 0, 0}, 0.0, 0.0, g, SwingShape{});
  EXPECT_NEAR(s.evaluate(1.1).pitch, 0.0, 1e-12) << "held early in the swing";
  EXPECT_NEAR(s.evaluate(1.38).pitch, -slope, 1e-12) << "nose up on an up-slope";
  EXPECT_NEAR(SwingTrajectory::landingPitch(g.normal, M_PI), slope, 1e-12) << "walking down it";
}

class PlanTest : public ::testing::Test {
 protected:
  PlanTest() : tsc(robotModel(), testSettings()), ws(robotModel(), tsc.settings()) {
    EXPECT_TRUE(tsc.updateState(standingQ(), zeroV(), ws));
    plan.horizon_start = 2'000'000'000;
    plan.knot_dt = 0.04;
    plan.knot_count = 10;
    for (int k = 0; k < 10; ++k) {
      ifc::PlanKnot& knot = plan.knots[static_cast<std::size_t>(k)];
      knot.com_position = {0.1 * k, 0.0, 0.6};
      knot.com_velocity = {1.0 + k, 0.0, 0.0};
      knot.rpy = {0.0, 0.0, 0.2 * k};
      knot.rpy_rate = {0.0, 0.0, 5.0};
      knot.force = {0.0, 0.0, 240.0 + k};
      knot.stance_foot = k < 5 ? 0 : 1;  // the plan's touchdown of the left foot at knot 5
    }
    plan.footstep_count = 1;
    plan.footsteps[0].foot = 1;
    plan.footsteps[0].position = {0.2, 0.1, 0.0};
    gait.mode = ifc::GaitMode::kWalking;
    gait.stance_foot = 0;
    gait.stance_start = 1'900'000'000;
    gait.planned_touchdown = 2'280'000'000;
  }
  TaskSpaceController tsc;
  TscWorkspace ws;
  PlanTracker tracker;
  ifc::Plan plan;
  ifc::GaitState gait;
};

TEST_F(PlanTest, InterpolatesKnotsAtTheCurrentTime) {
  TscReference ref;
  ASSERT_EQ(tracker.evaluate(plan, gait, 2'020'000'000, ws, SwingShape{}, ref), PlanStatus::kOk);
  EXPECT_EQ(ref.contact, ContactState::kRightStance);
  EXPECT_NEAR(ref.com_position.x(), 0.05, 1e-12);
  EXPECT_NEAR(ref.com_velocity.x(), 1.5, 1e-12);
  EXPECT_NEAR(ref.com_acceleration.x(), 1.0 / 0.04, 1e-9);
  EXPECT_NEAR(ref.torso_omega.z(), 5.0, 1e-12);
  EXPECT_NEAR(std::atan2(ref.torso_rotation(1, 0), ref.torso_rotation(0, 0)), 0.1, 1e-12);
  // held, not interpolated: knot 0's wrench, on the stance foot only
  EXPECT_NEAR(ref.foot_wrench[0](2), 240.0, 1e-12);
  EXPECT_EQ(ref.foot_wrench[1].norm(), 0.0);
}

TEST_F(PlanTest, ALatePlanIsEvaluatedAtTheControllersTimeNotReplayedFromItsStart) {
  // the plan arrives 100 ms after its horizon began (a slow link): the reference is its knots at
  // 2.1 s, halfway between knots 2 and 3, and the wrench is knot 2's, not knot 0's
  TscReference ref;
  ASSERT_EQ(tracker.evaluate(plan, gait, 2'100'000'000, ws, SwingShape{}, ref), PlanStatus::kOk);
  EXPECT_NEAR(ref.com_position.x(), 0.25, 1e-12);
  EXPECT_NEAR(ref.com_velocity.x(), 3.5, 1e-12);
  EXPECT_NEAR(ref.foot_wrench[0](2), 242.0, 1e-12);
}

TEST_F(PlanTest, ContactComesFromTheGaitAndTheWrenchFromAKnotOfThatStance) {
  TscReference ref;
  // the left foot landed early (before knot 5): the gait says left stance at knot 3's time
  gait.stance_foot = 1;
  gait.stance_start = 2'120'000'000;
  gait.planned_touchdown = 2'500'000'000;
  ASSERT_EQ(tracker.evaluate(plan, gait, 2'125'000'000, ws, SwingShape{}, ref), PlanStatus::kOk);
  EXPECT_EQ(ref.contact, ContactState::kLeftStance);
  EXPECT_NEAR(ref.foot_wrench[1](2), 245.0, 1e-12) << "the first knot planned for the left foot";
  EXPECT_EQ(ref.foot_wrench[0].norm(), 0.0) << "the right foot is in the air now";
  // the right foot stays down past the plan's touchdown (late): it keeps its own last knot
  gait.stance_foot = 0;
  gait.stance_start = 1'900'000'000;
  ASSERT_EQ(tracker.evaluate(plan, gait, 2'250'000'000, ws, SwingShape{}, ref), PlanStatus::kOk);
  EXPECT_NEAR(ref.foot_wrench[0](2), 244.0, 1e-12);
}

TEST_F(PlanTest, ExpiresAfterItsHorizon) {
  TscReference ref;
  EXPECT_EQ(plan.horizonEnd(), 2'400'000'000);
  EXPECT_EQ(tracker.evaluate(plan, gait, 2'399'000'000, ws, SwingShape{}, ref), PlanStatus::kOk);
  EXPECT_EQ(tracker.evaluate(plan, gait, 2'401'000'000, ws, SwingShape{}, ref),
            PlanStatus::kExpired);
  EXPECT_EQ(tracker.evaluate(ifc::Plan{}, gait, 0, ws, SwingShape{}, ref), PlanStatus::kEmpty);
}

TEST_F(PlanTest, TheSwingGoesFromWhereTheFootWasToThePlannedFootholdAtTheGaitsTouchdown) {
  TscReference ref;
  ASSERT_EQ(tracker.evaluate(plan, gait, 2'000'000'000, ws, SwingShape{}, ref), PlanStatus::kOk);
  EXPECT_EQ(tracker.swingFoot(), 1);
  EXPECT_NEAR(tracker.swing().liftoffTime(), 1.9, 1e-12);
  EXPECT_LT((tracker.swing().liftoffPosition() - ws.X_WF[1].translation).norm(), 1e-12);
  ASSERT_EQ(tracker.evaluate(plan, gait, 2'280'000'000, ws, SwingShape{}, ref), PlanStatus::kOk);
  EXPECT_LT((ref.swing.position - Eigen::Vector3d(0.2, 0.1, 0.0)).norm(), 1e-9);
}

TEST(ExternalWrenchObserver, RecoversAConstantWrenchFromTheMomentumItDidNotPredict) {
  WrenchObserverSettings settings;
  settings.time_constant = 0.05;
  ExternalWrenchObserver obs(settings);
  using V6 = ExternalWrenchObserver::Vector6d;
  V6 w;
  w << -50, 5, 0, 0, 20, -1;  // the push
  V6 h = V6::Zero();
  const V6 predicted = V6::Constant(0.3);  // what the QP expects from its contacts
  const double dt = 1e-3;
  for (int k = 0; k < 500; ++k) {
    obs.update(k * dt, h, true);
    obs.predict(k * dt, h, predicted);
    h += dt * (predicted + w);  // the robot also feels the push
  }
  EXPECT_LT((obs.estimate() - w).norm(), 1e-3 * w.norm());
  // untrusted ticks (an unmodelled contact) hold it
  const V6 held = obs.estimate();
  obs.update(0.5, h + V6::Constant(100), false);
  EXPECT_EQ(obs.estimate(), held);
  // bounded
  ExternalWrenchObserver small(WrenchObserverSettings{true, 0.001, 0.0, 10.0, 1.0});
  small.predict(0.0, V6::Zero(), V6::Zero());
  small.update(0.001, V6::Constant(1.0), true);
  EXPECT_LE(small.estimate().head<3>().cwiseAbs().maxCoeff(), 10.0);
  EXPECT_LE(small.estimate().tail<3>().cwiseAbs().maxCoeff(), 1.0);
}

TEST(ExternalWrenchObserver, FollowsThePapersPushWithItsTimeConstant) {
  // docs/wbc.md: the deployed observer (T_f = 0.1 s, tsc.yaml) is a first-order lag; a step of
  // the paper's push (F_x = -50 N, tau_y = +20 N m) is 1 - e^-1.5 = 78 % estimated 0.15 s after
  // it began and 95 % after 0.3 s.
  const ExternalWrenchObserver::Vector6d w =
      (ExternalWrenchObserver::Vector6d() << -50, 0, 0, 0, 20, 0).finished();
  ExternalWrenchObserver obs(WrenchObserverSettings{});
  ASSERT_DOUBLE_EQ(WrenchObserverSettings{}.time_constant, 0.1);
  ExternalWrenchObserver::Vector6d h = ExternalWrenchObserver::Vector6d::Zero();
  const ExternalWrenchObserver::Vector6d predicted = ExternalWrenchObserver::Vector6d::Zero();
  const double dt = 1e-3;
  double share_015 = 0.0, share_030 = 0.0;
  for (int k = 0; k <= 300; ++k) {
    obs.update(k * dt, h, true);
    obs.predict(k * dt, h, predicted);
    h += dt * (predicted + w);  // the push acts from tick 0 on
    const double share = obs.estimate().dot(w) / w.squaredNorm();
    if (k == 150) share_015 = share;  // 150 updates: 0.15 s of the push
    if (k == 300) share_030 = share;
  }
  std::printf("observer: %.3f of the push after 0.15 s, %.3f after 0.3 s\n", share_015, share_030);
  EXPECT_NEAR(share_015, 1.0 - std::exp(-1.5), 0.03);
  EXPECT_NEAR(share_030, 1.0 - std::exp(-3.0), 0.03);
  EXPECT_LT((obs.estimate() - share_030 * w).norm(), 1e-9 * w.norm()) << "along the push only";
}

}  // namespace
