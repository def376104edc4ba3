// The plant node's realtime safety path (docs/plant.md "Modes", Realtime), driven without a bus
// and with the wall clock passed in, so every tick's decision is exact: a command older than
// realtime.command_deadline_s is held (HEALTH_DEGRADED, one deadline miss) for grace_period_s,
// then the joints are damped with τ = −fallback_damping q̇, clamped at the efforts
// (HEALTH_SAFE_STOP); a fresh command brings HEALTH_OK and the command back. The hold and damping
// ticks are counted in the summary.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "plant_test_util.hpp"
#include "stride/interface/time.hpp"
#include "stride/plant/node.hpp"
#include "stride/plant/scenario.hpp"
#include "stride/test_support/robot.hpp"

namespace stride::plant {
namespace {

using test_support::robotModel;
constexpr int kNj = 18;
constexpr double kTauFf = 1.5;  // N m on every joint: the command the plant holds

msg::JointCommand feedForward() {
  msg::JointCommand c{};
  c.header.source_id.assign("test");
  for (int j = 0; j < kNj; ++j) c.torque[j] = kTauFf;
  c.pd_enabled = false;
  return c;
}

// τ = −kd q̇, at most the joint's effort (the plant clamps every torque)
double dampingLaw(double kd, double qd, int joint) {
  const double effort = robotModel().jointEffortLimits()(joint);
  return std::clamp(-kd * qd, -effort, effort);
}

// wall time of tick k: 1 ms ticks, half a tick off the deadlines so no age lands on a boundary
interface::TimeNs wallAt(int k) {
  return k * 1'000'000LL + 500'000LL;
}

TEST(PlantNodeRealtime, HoldsAStaleCommandForTheGracePeriodThenDampsThenRecovers) {
  Scenario sc = loadScenario(std::string(STRIDE_SOURCE_DIR) + "/deploy/scenarios/stand_flat.yaml");
  sc.mode = RunMode::kRealtime;
  sc.duration = 1.0;
  sc.log.enabled = false;
  sc.disturbances.clear();
  sc.realtime.command_deadline_s = 0.005;
  sc.realtime.grace_period_s = 0.05;
  sc.realtime.fallback_damping = 5.0;
  ASSERT_DOUBLE_EQ(sc.physics.dt, 0.001);
  PlantNode node(sc, robotModel());
  ASSERT_FALSE(node.lockstep());

  const auto tau = [&] { return node.run().state().tau; };
  node.onJointCommand(feedForward(), wallAt(0));
  int k = 0;
  // fresh (age ≤ 5 ms): the command, HEALTH_OK
  for (; k <= 5; ++k) {
    node.stepRealtime(wallAt(k));
    ASSERT_EQ(node.healthMode(), msg::HealthMode::HEALTH_OK) << "tick " << k;
    for (int j = 0; j < kNj; ++j) ASSERT_EQ(tau()(j), kTauFf) << "tick " << k << " joint " << j;
  }
  // stale, within the grace period (5 ms < age ≤ 55 ms): the same command held, HEALTH_DEGRADED
  for (; k <= 55; ++k) {
    node.stepRealtime(wallAt(k));
    ASSERT_EQ(node.healthMode(), msg::HealthMode::HEALTH_DEGRADED) << "tick " << k;
    EXPECT_NE(node.healthReason().find("holding the last command"), std::string::npos);
    for (int j = 0; j < kNj; ++j) ASSERT_EQ(tau()(j), kTauFf) << "tick " << k << " joint " << j;
  }
  // beyond it: joint damping τ = −fallback_damping q̇ (implicit: the rate after the step),
  // HEALTH_SAFE_STOP; the robot, no longer held, moves, so the law is checked on moving joints
  double largest_rate = 0.0;
  for (; k < 300; ++k) {
    node.stepRealtime(wallAt(k));
    ASSERT_EQ(node.healthMode(), msg::HealthMode::HEALTH_SAFE_STOP) << "tick " << k;
    EXPECT_NE(node.healthReason().find("joint damping"), std::string::npos);
    const auto& s = node.run().state();
    for (int j = 0; j < kNj; ++j) {
      const double qd = s.v(6 + j);
      largest_rate = std::max(largest_rate, std::abs(qd));
      ASSERT_NEAR(s.tau(j), dampingLaw(5.0, qd, j), 1e-9 * (1.0 + std::abs(qd)))
          << "tick " << k << " joint " << j;
    }
  }
  EXPECT_GT(largest_rate, 0.05) << "rad/s: the joints did move under damping alone";
  // a fresh command: back to it, HEALTH_OK
  node.onJointCommand(feedForward(), wallAt(k));
  node.stepRealtime(wallAt(k));
  EXPECT_EQ(node.healthMode(), msg::HealthMode::HEALTH_OK);
  for (int j = 0; j < kNj; ++j) EXPECT_EQ(tau()(j), kTauFf) << "joint " << j;
  ++k;

  // counted: 50 held ticks (ages 5.5 .. 54.5 ms), 244 damped ones (ticks 56 .. 299), one miss
  std::string path;
  const RunSummary summary = node.finish(0.0, "test", {}, path);
  EXPECT_EQ(summary.hold_ticks, 50u);
  EXPECT_EQ(summary.damping_ticks, 244u);
  EXPECT_EQ(summary.deadline_misses.at("stride/joint_command"), 1u);
  EXPECT_EQ(summary.ticks, static_cast<std::uint64_t>(k));
}

TEST(PlantNodeRealtime, WithoutAnyCommandTheJointsAreDampedFromTheStart) {
  Scenario sc = loadScenario(std::string(STRIDE_SOURCE_DIR) + "/deploy/scenarios/stand_flat.yaml");
  sc.mode = RunMode::kRealtime;
  sc.log.enabled = false;
  sc.realtime.fallback_damping = 7.0;
  PlantNode node(sc, robotModel());
  for (int k = 0; k < 50; ++k) {
    node.stepRealtime(wallAt(k));
    ASSERT_EQ(node.healthMode(), msg::HealthMode::HEALTH_SAFE_STOP);
    const auto& s = node.run().state();
    for (int j = 0; j < kNj; ++j)
      ASSERT_NEAR(s.tau(j), dampingLaw(7.0, s.v(6 + j), j), 1e-9 * (1.0 + std::abs(s.v(6 + j))));
  }
  std::string path;
  EXPECT_EQ(node.finish(0.0, "test", {}, path).damping_ticks, 50u);
}

}  // namespace
}  // namespace stride::plant
