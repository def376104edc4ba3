// A planning cycle of either baseline does no heap allocation once the planner is built (the
// house rule for a control tick). Every malloc of this process is counted by interposing glibc's
// allocator, as tests/services/mpc/test_no_alloc.cpp does.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>

#include "stride/hlip/hlip.hpp"
#include "stride/test_support/malloc_counter.hpp"
#include "stride/wmg/wmg.hpp"

using stride::test_support::g_allocations;

namespace stride::planners {
namespace {

// 40 cycles through a stance and a touchdown of walking at 0.4 m/s, after one warm-up cycle
long allocationsOverCycles(LipPlanner& planner) {
  LipState x;
  x.stance_foot = kRightFoot;
  x.stance_position = Vec3(0.0, -0.1, 0.0);
  x.com = Vec3(0.0, -0.06, 0.648);
  x.com_velocity = Vec3(0.35, 0.1, 0.0);
  const VelocityCommand cmd{0.4, 0.0, 0.1};
  LipPlan plan;
  EXPECT_TRUE(planner.plan(x, cmd, plan));
  const long before = g_allocations.load();
  for (int k = 1; k <= 40; ++k) {
    x.time = 0.02 * k;
    if (x.time >= x.stance_start + 0.38) {
      x.stance_start += 0.38;
      x.stance_foot = otherFoot(x.stance_foot);
      x.stance_position = plan.footsteps[0].position;
    }
    x.com += 0.02 * x.com_velocity;
    EXPECT_TRUE(planner.plan(x, cmd, plan)) << "cycle " << k;
  }
  return g_allocations.load() - before;
}

TEST(PlannersNoAllocation, WmgCyclesDoNotAllocate) {
  if (!stride::test_support::kCountsAllocations)
    GTEST_SKIP() << "malloc counting is not possible under AddressSanitizer";
  wmg::WmgPlanner planner(wmg::WmgSettings{}, LipModel{});
  EXPECT_EQ(allocationsOverCycles(planner), 0);
  EXPECT_EQ(planner.solverFallbacks(), 0) << "the interior point (which may allocate) answered";
}

TEST(PlannersNoAllocation, HlipCyclesDoNotAllocate) {
  if (!stride::test_support::kCountsAllocations)
    GTEST_SKIP() << "malloc counting is not possible under AddressSanitizer";
  hlip::HlipPlanner planner(hlip::HlipSettings{}, LipModel{});
  EXPECT_EQ(allocationsOverCycles(planner), 0);
}

}  // namespace
}  // namespace stride::planners
