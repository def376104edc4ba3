// Round trips of the MPC's pure message conversions (library types <-> stride::msg).
#include <gtest/gtest.h>

#include "stride/mpc/msg_conversion.hpp"
#include "test_support.hpp"

namespace stride::mpc {
namespace {

TEST(MpcMessages, PlanRoundTripsThroughLocomotionPlan) {
  const MpcModel model = testing::testModel();
  const MpcSettings s;
  MpcWorkspace ws(s, model);
  MpcPlan plan;
  MpcInput in = testing::midStanceInput(model);
  in.terrain.normal = Vec3(-0.1, 0.0, 1.0).normalized();
  in.terrain.offset = in.terrain.normal.dot(in.x.segment<3>(state::kFoot));
  ASSERT_EQ(runMpc(s, model, in, ws, plan), MpcStatus::kSolved);

  msg::LocomotionPlan m;
  writePlanMessage(plan, s.T_st, 42, m);
  EXPECT_EQ(m.observation_seq, 42u);
  EXPECT_EQ(m.knot_count, static_cast<std::uint32_t>(s.N + 1));
  EXPECT_EQ(m.contact_mode, msg::ContactMode::CONTACT_RIGHT_STANCE);
  EXPECT_EQ(m.next_footstep_count, 1u);
  EXPECT_EQ(m.next_footsteps[0].foot, 1u);
  EXPECT_EQ(m.stats.status, msg::SolveStatus::SOLVE_SOLVED);
  EXPECT_FALSE(m.degraded);
  EXPECT_NEAR(m.phase, 0.5, 1e-9);
  EXPECT_TRUE(msg::isFinite(m));

  const MpcPlan back = readPlanMessage(m);
  EXPECT_EQ(back.N, plan.N);
  EXPECT_DOUBLE_EQ(back.T_s, plan.T_s);
  EXPECT_NEAR(back.start_time, plan.start_time, 1e-9);
  for (int k = 0; k <= plan.N; ++k) EXPECT_TRUE(back.x[k].isApprox(plan.x[k], 1e-12)) << k;
  for (int k = 0; k < plan.N; ++k) {
    EXPECT_TRUE(back.u[k].isApprox(plan.u[k], 1e-12)) << k;
    EXPECT_EQ(back.stage_foot[k], plan.stage_foot[k]) << k;
  }
  EXPECT_EQ(back.gait.stance_foot, plan.gait.stance_foot);
  EXPECT_NEAR(back.gait.stance_start, plan.gait.stance_start, 1e-9);
  EXPECT_NEAR(back.stance_end, plan.stance_end, 1e-9);
  ASSERT_EQ(back.footstep_count, plan.footstep_count);
  for (int j = 0; j < plan.footstep_count; ++j) {
    EXPECT_TRUE(back.footsteps[j].position.isApprox(plan.footsteps[j].position, 1e-12));
    EXPECT_EQ(back.footsteps[j].foot, plan.footsteps[j].foot);
    EXPECT_EQ(back.footsteps[j].stage, plan.footsteps[j].stage);
    EXPECT_NEAR(back.footsteps[j].touchdown_time, plan.footsteps[j].touchdown_time, 1e-9);
    EXPECT_NEAR(back.footsteps[j].liftoff_time, plan.footsteps[j].liftoff_time, 1e-9);
  }
  EXPECT_TRUE(back.terrain.normal.isApprox(plan.terrain.normal, 1e-12));
  EXPECT_NEAR(back.terrain.offset, plan.terrain.offset, 1e-12);
  EXPECT_EQ(back.status, MpcStatus::kSolved);
  EXPECT_EQ(back.iterations, plan.iterations);
  // the wrench the whole-body controller would hold is the one the planner would
  for (double t = plan.start_time; t < plan.start_time + plan.N * plan.T_s; t += 0.01) {
    EXPECT_TRUE(back.controlAt(t, kRightFoot).isApprox(plan.controlAt(t, kRightFoot)));
  }

  // and once more: message -> plan -> message is the identity
  msg::LocomotionPlan again;
  writePlanMessage(back, s.T_st, 42, again);
  EXPECT_EQ(again.knots, m.knots);
  EXPECT_EQ(again.next_footsteps, m.next_footsteps);
  EXPECT_EQ(again.current_stance, m.current_stance);
}

TEST(MpcMessages, DegradedPlanSaysSo) {
  const MpcModel model = testing::testModel();
  const MpcSettings s;
  MpcWorkspace ws(s, model);
  MpcPlan plan;
  MpcInput in = testing::midStanceInput(model);
  in.x(0) = std::nan("");
  ASSERT_EQ(runMpc(s, model, in, ws, plan), MpcStatus::kInvalidInput);
  msg::LocomotionPlan m;
  writePlanMessage(plan, s.T_st, 7, m);
  EXPECT_TRUE(m.degraded);
  EXPECT_EQ(m.stats.status, msg::SolveStatus::SOLVE_NOT_RUN);
  EXPECT_EQ(readPlanMessage(m).status, MpcStatus::kInvalidInput);
}

TEST(MpcMessages, VelocityCommandAndTerrainPlaneRoundTrip) {
  msg::VelocityCommand m;
  writeVelocityCommand({0.4, -0.1, 0.3}, m);
  const VelocityCommand c = readVelocityCommand(m);
  EXPECT_DOUBLE_EQ(c.vx, 0.4);
  EXPECT_DOUBLE_EQ(c.vy, -0.1);
  EXPECT_DOUBLE_EQ(c.yaw_rate, 0.3);

  msg::TerrainEstimate t;
  t.plane_count = 3;
  const TerrainPlane far{Vec3(0, 0, 1), 0.5};
  const TerrainPlane near{Vec3(0.2, 0, 1).normalized(), 0.05};
  writeTerrainPlane(far, Vec3(2.0, 0, 0.5), t.planes[0]);
  writeTerrainPlane(near, Vec3(0.1, 0, 0), t.planes[1]);
  writeTerrainPlane({Vec3(0, 0, 0), 0.0}, Vec3(0, 0, 0), t.planes[2]);  // unusable: zero normal
  const auto p = readTerrainPlane(t, Vec3(0, 0, 0));
  ASSERT_TRUE(p.has_value());
  EXPECT_TRUE(p->normal.isApprox(near.normal));
  EXPECT_DOUBLE_EQ(p->offset, near.offset);
  msg::TerrainEstimate empty;
  EXPECT_FALSE(readTerrainPlane(empty, Vec3::Zero()).has_value());
}

}  // namespace
}  // namespace stride::mpc
