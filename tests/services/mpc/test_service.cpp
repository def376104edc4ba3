// stride-mpc's bus shell on the in-process transport: the declared contract, a plan for a
// RobotState, and degraded health when the state goes stale.
#include <gtest/gtest.h>

#include <chrono>

#include "stride/bus/bus.hpp"
#include "stride/model/model.hpp"
#include "stride/mpc/mpc_service.hpp"
#include "stride/mpc/msg_conversion.hpp"

namespace stride::mpc {
namespace {

using namespace std::chrono_literals;

const model::RobotModel& robot() {
  static const model::RobotModel r = model::loadRobotModel(model::defaultModelPath());
  return r;
}

msg::RobotState nominalState(const model::RobotModel& r, std::int64_t sim_time_ns) {
  msg::RobotState s;
  const Eigen::VectorXd& q = r.nominalConfiguration();
  for (int i = 0; i < 3; ++i) s.base_position[i] = q(i);
  for (int i = 0; i < 4; ++i) s.base_orientation[i] = q(3 + i);
  for (int j = 0; j < r.numJoints(); ++j) s.joint_position[j] = q(7 + j);
  s.foot_contact = {true, true};
  s.header.sim_time_ns = sim_time_ns;
  s.header.source_id.assign("test");
  return s;
}

TEST(MpcServiceContract, DeclaredTopicsExistInTheBusTableWithTheirTypes) {
  const ServiceContract c = mpcServiceContract();
  const auto typeOf = [](std::string_view name) { return bus::detail::lookupTopic(name).type_id; };
  EXPECT_EQ(typeOf(c.subscribes[0]), msg::TypeId::kRobotState);
  EXPECT_EQ(typeOf(c.subscribes[1]), msg::TypeId::kTerrainEstimate);
  EXPECT_EQ(typeOf(c.subscribes[2]), msg::TypeId::kVelocityCommand);
  EXPECT_EQ(typeOf(c.publishes[0]), msg::TypeId::kLocomotionPlan);
  EXPECT_EQ(typeOf(c.publishes[1]), msg::TypeId::kServiceHealth);
}

TEST(MpcService, PublishesAPlanForEachRobotStateAndGoesDegradedWhenItIsStale) {
  auto participant = bus::makeParticipant(
      {.vendor = bus::Vendor::kInproc, .domain_id = 17, .name = "test_mpc_service"});
  MpcSettings settings;
  settings.input_timeout_s = 0.1;
  MpcService service(*participant, settings, robot());
  auto plant =
      bus::makeParticipant({.vendor = bus::Vendor::kInproc, .domain_id = 17, .name = "fake_plant"});
  bus::Writer<msg::RobotState> state_out(*plant, bus::topics::kRobotState);
  bus::Writer<msg::VelocityCommand> cmd_out(*plant, bus::topics::kVelocityCommand);
  bus::Reader<msg::LocomotionPlan> plan_in(*plant, bus::topics::kLocomotionPlan);
  bus::Reader<msg::ServiceHealth> health_in(*plant, bus::topics::kServiceHealth);

  auto now = std::chrono::steady_clock::now();
  // nothing received yet: degraded, no plan
  EXPECT_FALSE(service.cycle(now));
  EXPECT_EQ(service.health().mode, msg::HealthMode::HEALTH_DEGRADED);

  msg::VelocityCommand cmd;
  writeVelocityCommand({0.3, 0.0, 0.0}, cmd);
  ASSERT_TRUE(cmd_out.write(cmd));
  ASSERT_TRUE(state_out.write(nominalState(robot(), 1'000'000'000)));
  now += 20ms;
  ASSERT_TRUE(service.cycle(now));
  msg::LocomotionPlan plan;
  ASSERT_TRUE(plan_in.takeLatest(plan));
  EXPECT_EQ(plan.observation_seq, state_out.lastSeq());
  EXPECT_EQ(plan.observation_sim_time_ns, 1'000'000'000);
  EXPECT_EQ(plan.knot_count, static_cast<std::uint32_t>(settings.N + 1));
  EXPECT_EQ(plan.stats.status, msg::SolveStatus::SOLVE_SOLVED);
  EXPECT_FALSE(plan.degraded);
  EXPECT_GE(plan.next_footstep_count, 1u);
  EXPECT_GT(plan.stats.iterations, 0u);
  EXPECT_EQ(service.health().mode, msg::HealthMode::HEALTH_OK);
  // the stance foot is on the ground (nominal pose: soles at z = 0), the CoM above it
  EXPECT_NEAR(plan.current_stance.position[2], 0.0, 1e-6);
  EXPECT_GT(plan.knots[0].com_position[2], 0.4);
  // the weight is carried
  EXPECT_NEAR(plan.knots[0].force[2], robot().totalMass() * 9.81, 0.2 * robot().totalMass() * 9.81);

  // no new state for longer than the timeout: degraded, with the reason
  now += 200ms;
  EXPECT_FALSE(service.cycle(now));
  EXPECT_EQ(service.health().mode, msg::HealthMode::HEALTH_DEGRADED);
  EXPECT_NE(service.health().reason.view().find("stale"), std::string_view::npos);
  msg::ServiceHealth h;
  ASSERT_TRUE(health_in.takeLatest(h));
  EXPECT_EQ(h.mode, msg::HealthMode::HEALTH_DEGRADED);
  EXPECT_EQ(h.service.view(), "mpc");

  // a fresh state: healthy again
  ASSERT_TRUE(state_out.write(nominalState(robot(), 1'020'000'000)));
  now += 20ms;
  EXPECT_TRUE(service.cycle(now));
  EXPECT_EQ(service.health().mode, msg::HealthMode::HEALTH_OK);
}

}  // namespace
}  // namespace stride::mpc
