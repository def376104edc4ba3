// The gait state machine (stride/interface/gait.hpp) driven tick by tick with synthetic contacts:
// start-up through the weight shift, early, on-time, late and forced touchdowns with the stance
// starting at the event, the stop after steps in place, the stand request, and which foot stands
// first.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "stride/interface/gait.hpp"

namespace {

namespace ifc = stride::interface;
using ifc::GaitMode;
using ifc::TimeNs;
using ifc::TouchdownKind;

constexpr TimeNs kTick = 1'000'000;  // 1 kHz

class GaitTest : public ::testing::Test {
 protected:
  GaitTest() : machine(settings()) {}
  static ifc::GaitSettings settings() {
    ifc::GaitSettings s;  // the defaults (gait.yaml but for the weight shift, 0.8 s there)
    s.weight_shift_duration = 0.5;
    s.stop_after_steps = 2;
    return s;
  }
  // one tick; `loaded` says which feet touch with a normal force of 100 N
  const ifc::GaitState& tick(bool right_loaded, bool left_loaded) {
    in.tick = static_cast<std::uint64_t>(t / kTick);
    in.t = t;
    in.contact = {right_loaded, left_loaded};
    in.normal_force = {right_loaded ? 100.0 : 0.0, left_loaded ? 100.0 : 0.0};
    in.planner_ready = true;
    const ifc::GaitState& s = machine.update(in);
    t += kTick;
    return s;
  }
  // runs until `until` with the swing foot in the air and the stance foot loaded
  void swingUntil(TimeNs until) {
    while (t < until) {
      const int stance = machine.state().stance_foot;
      tick(stance == 0 || !machine.state().singleSupport(),
           stance == 1 || !machine.state().singleSupport());
    }
  }
  // walking from standing: returns the time of the first lift-off
  TimeNs startWalking() {
    in.command.vx = 0.4;
    tick(true, true);  // standing -> weight shift (planner ready, walk requested)
    EXPECT_EQ(machine.state().mode, GaitMode::kWeightShift);
    const TimeNs liftoff = machine.state().planned_touchdown;
    while (machine.state().mode == GaitMode::kWeightShift) tick(true, true);
    return liftoff;
  }

  ifc::GaitStateMachine machine;
  ifc::GaitInputs in;
  TimeNs t{0};
};

TEST_F(GaitTest, StandsUntilAWalkIsRequestedAndAPlanIsAtHand) {
  for (int i = 0; i < 10; ++i) EXPECT_EQ(tick(true, true).mode, GaitMode::kStanding);
  in.command.vx = 0.4;
  in.planner_ready = false;
  in.tick = 10;
  in.t = t;
  EXPECT_EQ(machine.update(in).mode, GaitMode::kStanding) << "no plan yet: no step";
  EXPECT_EQ(tick(true, true).mode, GaitMode::kWeightShift);
}

TEST_F(GaitTest, TheWeightShiftEndsInTheFirstSingleSupportOnTheRightFoot) {
  const TimeNs liftoff = startWalking();
  EXPECT_EQ(machine.state().mode, GaitMode::kWalking);
  EXPECT_EQ(machine.state().stance_foot, 0);
  EXPECT_EQ(machine.state().swingFoot(), 1);
  EXPECT_EQ(machine.state().stance_start, liftoff);
  EXPECT_EQ(machine.state().planned_touchdown, liftoff + ifc::toNanoseconds(0.38));
}

TEST_F(GaitTest, AnEarlyTouchdownStartsTheNextStanceAtTheEvent) {
  startWalking();
  const TimeNs planned = machine.state().planned_touchdown;
  // contact well before the schedule but after min_swing_fraction of the swing
  swingUntil(planned - ifc::toNanoseconds(0.05));
  tick(true, true);  // first tick of contact: not yet
  EXPECT_EQ(machine.state().stance_foot, 0);
  const TimeNs second = t;
  tick(true, true);  // second tick: touchdown
  const ifc::GaitState& s = machine.state();
  EXPECT_EQ(s.stance_foot, 1);
  EXPECT_EQ(s.stance_start, second);
  EXPECT_EQ(s.planned_touchdown, second + ifc::toNanoseconds(0.38));
  EXPECT_EQ(s.last_touchdown.kind, TouchdownKind::kEarly);
  EXPECT_EQ(s.last_touchdown.planned_time, planned);
  EXPECT_EQ(s.early_touchdowns, 1u);
  EXPECT_EQ(s.steps, 1u);
}

TEST_F(GaitTest, ContactEarlyInTheSwingIsNotATouchdown) {
  startWalking();
  // the swing foot scuffs the ground at 20 % of the swing
  swingUntil(machine.state().stance_start + ifc::toNanoseconds(0.076));
  for (int i = 0; i < 5; ++i) tick(true, true);
  EXPECT_EQ(machine.state().stance_foot, 0);
  EXPECT_EQ(machine.state().steps, 0u);
}

TEST_F(GaitTest, ATouchdownWithinTheToleranceIsOnTime) {
  startWalking();
  const TimeNs planned = machine.state().planned_touchdown;
  swingUntil(planned - kTick);
  tick(true, true);
  tick(true, true);
  EXPECT_EQ(machine.state().last_touchdown.kind, TouchdownKind::kOnTime);
}

TEST_F(GaitTest, ALateTouchdownDescendsThenCountsAsLate) {
  startWalking();
  const TimeNs planned = machine.state().planned_touchdown;
  swingUntil(planned + ifc::toNanoseconds(0.05));
  EXPECT_TRUE(machine.state().late_descent);
  tick(true, true);
  tick(true, true);
  EXPECT_EQ(machine.state().last_touchdown.kind, TouchdownKind::kLate);
  EXPECT_FALSE(machine.state().late_descent);
  EXPECT_EQ(machine.state().late_touchdowns, 1u);
}

TEST_F(GaitTest, NoContactWithinTheBoundedDescentForcesTheSwitch) {
  startWalking();
  const TimeNs planned = machine.state().planned_touchdown;
  const TimeNs bound = planned + ifc::toNanoseconds(machine.settings().max_descent_time);
  while (t < bound) tick(true, false);
  EXPECT_EQ(machine.state().stance_foot, 0);
  tick(true, false);
  EXPECT_EQ(machine.state().stance_foot, 1);
  EXPECT_EQ(machine.state().last_touchdown.kind, TouchdownKind::kForced);
  EXPECT_EQ(machine.state().forced_touchdowns, 1u);
}

TEST_F(GaitTest, ALightTouchIsNotContact) {
  startWalking();
  const TimeNs planned = machine.state().planned_touchdown;
  swingUntil(planned - ifc::toNanoseconds(0.03));
  for (int i = 0; i < 5; ++i) {
    in.contact = {true, true};
    in.normal_force = {200.0, machine.settings().touchdown_force * 0.5};
    in.t = t;
    machine.update(in);
    t += kTick;
  }
  EXPECT_EQ(machine.state().stance_foot, 0);
}

TEST_F(GaitTest, AtZeroVelocityItStepsInPlaceThenStands) {
  startWalking();
  in.command.vx = 0.0;  // request auto, zero velocity: stop_after_steps = 2 steps, then stand
  for (int step = 0; step < 2; ++step) {
    const TimeNs planned = machine.state().planned_touchdown;
    swingUntil(planned);
    tick(true, true);
    tick(true, true);
  }
  EXPECT_EQ(machine.state().mode, GaitMode::kStanding);
  EXPECT_EQ(machine.state().steps, 2u);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(tick(true, true).mode, GaitMode::kStanding);
}

TEST_F(GaitTest, RequestStepKeepsSteppingAtZeroVelocityAndStandStopsAtTheNextTouchdown) {
  in.command.gait = ifc::GaitRequest::kStep;
  tick(true, true);
  while (machine.state().mode != GaitMode::kWalking) tick(true, true);
  for (int step = 0; step < 6; ++step) {
    swingUntil(machine.state().planned_touchdown);
    tick(true, true);
    tick(true, true);
    EXPECT_EQ(machine.state().mode, GaitMode::kWalking) << step;
  }
  in.command.gait = ifc::GaitRequest::kStand;
  swingUntil(machine.state().planned_touchdown);
  tick(true, true);
  tick(true, true);
  EXPECT_EQ(machine.state().mode, GaitMode::kStanding);
}

TEST_F(GaitTest, ALateralOrTurningCommandSwingsTheFootOnItsSideFirst) {
  in.command.vy = 0.2;  // to the left: stand on the right, swing the left
  tick(true, true);
  EXPECT_EQ(machine.state().stance_foot, 0);
  ifc::GaitStateMachine other(settings());
  ifc::GaitInputs right = in;
  right.command = {};
  right.command.vy = -0.2;
  right.planner_ready = true;
  other.update(right);
  right.tick = 1;
  right.t = kTick;
  EXPECT_EQ(other.update(right).stance_foot, 1);
}

TEST(LineFootNormal, IsTheSlopeAlongTheFootAndLevelAcross) {
  // a foot pitched 10° nose-down along a slope, rolled 15° about its own line
  const double pitch = 10 * M_PI / 180, roll = 15 * M_PI / 180, yaw = 0.3;
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const Eigen::Vector3d n = ifc::lineFootNormal(R);
  EXPECT_NEAR(n.norm(), 1.0, 1e-12);
  EXPECT_NEAR(n.dot(R.col(0)), 0.0, 1e-12) << "the foot lies in the plane";
  // level across the foot: the horizontal axis across the heading lies in the plane
  const Eigen::Vector3d across(-std::sin(yaw), std::cos(yaw), 0.0);
  EXPECT_NEAR(n.dot(across), 0.0, 1e-12);
  EXPECT_NEAR(std::acos(n.z()), pitch, 1e-12) << "the slope is the foot's pitch, not its roll";
}

TEST(GaitSettings, TheDeployedFileHoldsTheTablesValues) {
  // docs/gait.md's settings table is deploy/config/gait.yaml; the defaults differ only in the
  // weight shift (0.5 s; the deployed 0.8 s is the docs' measured choice)
  const ifc::GaitSettings g = ifc::loadGaitSettings(STRIDE_SOURCE_DIR "/deploy/config/gait.yaml");
  EXPECT_DOUBLE_EQ(g.T_st, 0.38);
  EXPECT_DOUBLE_EQ(g.min_swing_fraction, 0.5);
  EXPECT_DOUBLE_EQ(g.touchdown_force, 15.0);
  EXPECT_EQ(g.touchdown_ticks, 2);
  EXPECT_DOUBLE_EQ(g.on_time_tolerance, 0.01);
  EXPECT_DOUBLE_EQ(g.max_descent_time, 0.15);
  EXPECT_DOUBLE_EQ(g.descent_speed, 0.3);
  EXPECT_DOUBLE_EQ(g.weight_shift_duration, 0.8);
  EXPECT_EQ(g.first_stance_foot, 0);
  EXPECT_EQ(g.stop_after_steps, 4);
  const ifc::GaitSettings d;
  EXPECT_DOUBLE_EQ(d.weight_shift_duration, 0.5);
  EXPECT_DOUBLE_EQ(d.T_st, g.T_st);
  EXPECT_DOUBLE_EQ(d.touchdown_force, g.touchdown_force);
  EXPECT_EQ(d.stop_after_steps, g.stop_after_steps);
}

}  // namespace
