// One estimator update (the node's onHeightScan: fusion, regions, fits, grid, the message) and the
// state and plan inputs do not allocate once the node is built. malloc is interposed for this
// binary, so allocations from every library the update calls (model, Eigen, std) are seen.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>

#include "node_fixture.hpp"
#include "stride/test_support/malloc_counter.hpp"

using stride::test_support::g_allocations;
using stride::test_support::g_counting;

namespace {

using namespace stride;
using namespace stride::perception;
using namespace stride::perception::testing;

TEST(PerceptionAllocation, UpdateDoesNotAllocate) {
  StandingPlant stand(wave22(), 1.2);
  PerceptionNode node(robotModel(), PerceptionSettings{});
  msg::LocomotionPlan plan{};
  plan.contact_mode = msg::ContactMode::CONTACT_RIGHT_STANCE;
  plan.next_footstep_count = 1;
  plan.next_footsteps[0].foot = 1;
  plan.next_footsteps[0].position = {1.4, 0.1, 0.0};
  std::int64_t now = 0;
  auto tick = [&](bool with_plan) {
    stand.next();
    now += 40'000'000;
    plan.header.sim_time_ns = stand.state().header.sim_time_ns;
    g_counting = true;
    node.onRobotState(stand.state(), now);
    if (with_plan) node.onPlan(plan, now);
    const msg::TerrainEstimate* e = node.onHeightScan(stand.scan(), now);
    node.checkStale(now);
    const msg::ServiceHealth h = node.health();
    g_counting = false;
    ASSERT_NE(e, nullptr);
    ASSERT_EQ(h.mode, msg::HealthMode::HEALTH_OK);
  };
  for (int k = 0; k < 3; ++k) tick(k % 2 == 0);  // warm-up
  g_allocations = 0;
  for (int k = 0; k < 20; ++k) tick(k % 2 == 0);  // with a plan and on the nominal step
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_GT(node.estimate().plane_count, 1u);
}

}  // namespace
