// Delay compensation (stride/mpc/delay_compensation.hpp): the state predicted over a delay d is
// the SRB simulator's state after d under the same plan's wrench, a touchdown inside the window
// included (the foot lands at the plan's foothold, the stance switches at the scheduled time);
// d = 0 is the identity; the MPC's unmodeled accelerations enter as they do in its model; the
// wrench in force at each instant is that of the newest earlier plan; no allocation.
#include <gtest/gtest.h>

#include "stride/mpc/delay_compensation.hpp"
#include "stride/mpc/srb_simulator.hpp"
#include "stride/test_support/malloc_counter.hpp"
#include "test_support.hpp"

namespace stride::mpc {
namespace {

constexpr double kDt = 1e-3;

// A walk starting from standing on the right foot at 0.4 m/s: the MPC's plan at t = 0 (its first
// touchdown, the left foot, at T_st = 0.38 s is inside the horizon) and a simulator following it.
struct Fixture {
  MpcModel model{testing::testModel()};
  MpcSettings settings{};
  MpcPlan plan{};
  SrbSimulator sim{model, settings.T_st};
  CentroidalWrench push{};

  Fixture() {
    const double h = model.com_height;
    sim.reset(Vec3(0.0, -0.1, 0.0), h, kRightFoot);
    MpcInput in = standingInput(model, 0.0);
    in.x = sim.state();
    in.gait = sim.gait();
    in.command = {0.4, 0.0, 0.0};
    MpcWorkspace ws(settings, model);
    EXPECT_EQ(runMpc(settings, model, in, ws, plan), MpcStatus::kSolved);
    EXPECT_GE(plan.footstep_count, 1);
  }
  const PlannedFootstep& landing() const {
    for (int j = 0; j < plan.footstep_count; ++j)
      if (plan.footsteps[static_cast<std::size_t>(j)].foot == otherFoot(kRightFoot))
        return plan.footsteps[static_cast<std::size_t>(j)];
    return plan.footsteps[0];
  }
  // the simulator under the plan's wrench (contact-consistent), the scheduled touchdown at the
  // plan's foothold, up to `until`
  void runUntil(double until) {
    while (sim.time() < until - 1e-9) {
      if (sim.touchdownDue() && sim.gait().stance_foot == kRightFoot)
        sim.touchdown(landing().position, landing().yaw);
      sim.step(plan.controlAt(sim.time(), sim.gait().stance_foot), push, kDt);
    }
  }
};

TEST(DelayCompensation, ZeroDelayIsTheIdentity) {
  Fixture f;
  f.runUntil(0.1);
  PlanHistory history;
  history.push(f.plan);
  const DelayPrediction p = predictOverDelay(f.model, f.sim.state(), f.sim.gait(), f.sim.time(),
                                             0.0, f.settings.T_st, history);
  EXPECT_FALSE(p.predicted);
  EXPECT_EQ(p.x, f.sim.state());
  EXPECT_EQ(p.time, f.sim.time());
  EXPECT_EQ(p.gait.stance_foot, f.sim.gait().stance_foot);
  EXPECT_EQ(p.gait.stance_start, f.sim.gait().stance_start);
  EXPECT_EQ(p.touchdowns, 0);
  // and without a plan to predict with, any delay
  const DelayPrediction none = predictOverDelay(f.model, f.sim.state(), f.sim.gait(), f.sim.time(),
                                                0.05, f.settings.T_st, PlanHistory{});
  EXPECT_FALSE(none.predicted);
  EXPECT_EQ(none.x, f.sim.state());
}

TEST(DelayCompensation, MatchesTheSrbSimulatorOverTheDelay) {
  Fixture f;
  f.push.force = Vec3(-50.0, 0.0, 0.0);  // the paper's push acts over the window too
  f.push.torque = Vec3(0.0, 20.0, 0.0);
  f.runUntil(0.1);
  ASSERT_GT(f.sim.state().segment<3>(state::kVel).norm(), 0.01) << "the robot is moving";
  PlanHistory history;
  history.push(f.plan);
  const StateVector x0 = f.sim.state();
  const double t0 = f.sim.time(), d = 0.06;
  const DelayPrediction p = predictOverDelay(f.model, x0, f.sim.gait(), t0, d, f.settings.T_st,
                                             history, f.push, Vec3::Zero(), Vec3::Zero(), kDt);
  // the default 2 ms step: within a micrometre of the 1 ms one
  const DelayPrediction coarse =
      predictOverDelay(f.model, x0, f.sim.gait(), t0, d, f.settings.T_st, history, f.push);
  f.runUntil(t0 + d);
  EXPECT_TRUE(p.predicted);
  EXPECT_NEAR(p.time, f.sim.time(), 1e-12);
  EXPECT_EQ(p.touchdowns, 0);
  EXPECT_LT((p.x - f.sim.state()).lpNorm<Eigen::Infinity>(), 1e-9);
  EXPECT_LT((coarse.x - f.sim.state()).lpNorm<Eigen::Infinity>(), 1e-6);
  // and it moved: the prediction is not the observation
  EXPECT_GT((p.x - x0).segment<3>(state::kPos).norm(), 1e-3);
}

TEST(DelayCompensation, ATouchdownInsideTheWindowLandsAtThePlansFootholdAndSwitchesTheStance) {
  Fixture f;
  f.runUntil(0.30);
  PlanHistory history;
  history.push(f.plan);
  const GaitPhase g0 = f.sim.gait();
  const double t0 = f.sim.time(), d = 0.12;  // the touchdown at 0.38 s is inside [0.30, 0.42]
  const DelayPrediction p = predictOverDelay(f.model, f.sim.state(), g0, t0, d, f.settings.T_st,
                                             history, {}, Vec3::Zero(), Vec3::Zero(), kDt);
  f.runUntil(t0 + d);
  ASSERT_EQ(f.sim.gait().stance_foot, kLeftFoot) << "the simulator stepped";
  EXPECT_EQ(p.touchdowns, 1);
  EXPECT_EQ(p.gait.stance_foot, kLeftFoot);
  EXPECT_NEAR(p.gait.stance_start, 0.38, 1e-9);
  EXPECT_NEAR(p.gait.stance_yaw, f.landing().yaw, 1e-12);
  EXPECT_LT((p.x.segment<3>(state::kFoot) - f.landing().position).norm(), 1e-12);
  EXPECT_LT((p.x - f.sim.state()).lpNorm<Eigen::Infinity>(), 1e-9);
  // the contact schedule the MPC then plans from: the next touchdown one stance later
  const TouchdownSchedule s =
      scheduleTouchdowns(p.gait, p.time, f.settings.T_st, f.settings.T_s, f.settings.N);
  EXPECT_EQ(s.touchdowns[0].foot, kRightFoot);
  EXPECT_NEAR(s.touchdowns[0].time, 0.38 + f.settings.T_st, 1e-9);
}

TEST(DelayCompensation, TheMpcsUnmodeledAccelerationsActOverTheWindow) {
  Fixture f;
  f.runUntil(0.1);
  PlanHistory history;
  history.push(f.plan);
  const double d = 0.04;
  const Vec3 a(0.3, -0.2, 0.1);
  const DelayPrediction base = predictOverDelay(f.model, f.sim.state(), f.sim.gait(), f.sim.time(),
                                                d, f.settings.T_st, history);
  const DelayPrediction with = predictOverDelay(f.model, f.sim.state(), f.sim.gait(), f.sim.time(),
                                                d, f.settings.T_st, history, {}, a);
  // p̈ = F/M + a_g + a: the CoM's velocity gains a·d and its position a·d²/2 exactly
  EXPECT_LT(((with.x - base.x).segment<3>(state::kVel) - a * d).norm(), 1e-12);
  EXPECT_LT(((with.x - base.x).segment<3>(state::kPos) - 0.5 * a * d * d).norm(), 1e-12);
}

TEST(DelayCompensation, TheWrenchAtEachInstantIsTheNewestEarlierPlans) {
  Fixture f;
  PlanHistory history;
  EXPECT_EQ(history.inForceAt(0.0), nullptr);
  for (int i = 0; i < PlanHistory::kCapacity + 3; ++i) {
    MpcPlan p = f.plan;
    p.start_time = 0.02 * i;
    history.push(p);
  }
  EXPECT_EQ(history.size(), PlanHistory::kCapacity);
  EXPECT_NEAR(history.inForceAt(0.095)->start_time, 0.08, 1e-12);
  EXPECT_NEAR(history.inForceAt(0.10)->start_time, 0.10, 1e-12);
  EXPECT_NEAR(history.inForceAt(10.0)->start_time, 0.02 * (PlanHistory::kCapacity + 2), 1e-12);
  // before the oldest one kept: the oldest
  EXPECT_NEAR(history.inForceAt(0.0)->start_time, 0.06, 1e-12);
  MpcPlan invalid;
  history.clear();
  history.push(invalid);
  EXPECT_EQ(history.size(), 0) << "a plan that was never written is not kept";
}

TEST(DelayCompensation, PredictingAndKeepingPlansDoNotAllocate) {
  if (!stride::test_support::kCountsAllocations)
    GTEST_SKIP() << "malloc counting is not possible under AddressSanitizer";
  Fixture f;
  f.runUntil(0.30);
  PlanHistory history;
  history.push(f.plan);
  const long before = stride::test_support::g_allocations.load();
  double sum = 0.0;
  for (int i = 0; i < 50; ++i) {
    history.push(f.plan);
    const DelayPrediction p = predictOverDelay(f.model, f.sim.state(), f.sim.gait(), f.sim.time(),
                                               0.002 * i, f.settings.T_st, history);
    sum += p.x(0);
  }
  EXPECT_EQ(stride::test_support::g_allocations.load() - before, 0);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace stride::mpc
