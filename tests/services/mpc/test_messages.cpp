// Round trips of the MPC's plan through the stack's neutral plan type and its message
// (MpcPlan <-> interface::Plan <-> LocomotionPlan).
#include <gtest/gtest.h>

#include "stride/interface/plan.hpp"
#include "stride/interface/terrain.hpp"
#include "stride/mpc/plan_conversion.hpp"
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

  interface::Plan neutral;
  toPlan(plan, s.T_st, neutral);
  neutral.observation_seq = 42;
  msg::LocomotionPlan m;
  interface::writePlan(neutral, m);
  EXPECT_EQ(m.observation_seq, 42u);
  EXPECT_EQ(m.knot_count, static_cast<std::uint32_t>(s.N + 1));
  EXPECT_EQ(m.contact_mode, msg::ContactMode::CONTACT_RIGHT_STANCE);
  EXPECT_EQ(m.next_footstep_count, 1u);
  EXPECT_EQ(m.next_footsteps[0].foot, 1u);
  EXPECT_EQ(m.stats.status, msg::SolveStatus::SOLVE_SOLVED);
  EXPECT_FALSE(m.degraded);
  EXPECT_NEAR(m.phase, 0.5, 1e-9);
  EXPECT_TRUE(msg::isFinite(m));

  interface::Plan read_back;
  interface::readPlan(m, read_back);
  const MpcPlan back = fromPlan(read_back);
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
  interface::Plan neutral_again;
  toPlan(back, s.T_st, neutral_again);
  msg::LocomotionPlan again;
  interface::writePlan(neutral_again, again);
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
  interface::Plan neutral;
  toPlan(plan, s.T_st, neutral);
  msg::LocomotionPlan m;
  interface::writePlan(neutral, m);
  EXPECT_TRUE(m.degraded);
  EXPECT_EQ(m.stats.status, msg::SolveStatus::SOLVE_NOT_RUN);
  interface::Plan back;
  interface::readPlan(m, back);
  EXPECT_EQ(fromPlan(back).status, MpcStatus::kInvalidInput);
}

TEST(MpcMessages, TheTerrainPlaneNearestTheFootIsTheUsableOneNearestIt) {
  interface::TerrainEstimate t;
  t.plane_count = 3;
  t.planes[0] = interface::TerrainPlane::flat(0.5);
  t.planes[0].center = {2.0, 0, 0.5};
  t.planes[1].normal = Vec3(0.2, 0, 1).normalized();
  t.planes[1].offset = 0.05;
  t.planes[1].center = {0.1, 0, 0};
  t.planes[2].normal = Vec3::Zero();  // unusable
  const auto p = t.planeNear(Vec3(0, 0, 0));
  ASSERT_TRUE(p.has_value());
  EXPECT_TRUE(p->normal.isApprox(t.planes[1].normal));
  EXPECT_DOUBLE_EQ(p->offset, 0.05);
  EXPECT_FALSE(interface::TerrainEstimate{}.planeNear(Vec3::Zero()).has_value());
}

}  // namespace
}  // namespace stride::mpc
