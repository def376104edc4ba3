// A planning cycle of either baseline does no heap allocation once the planner is built (the
// house rule for a control tick). Every malloc of this process is counted by interposing glibc's
// allocator, as tests/services/mpc/test_no_alloc.cpp does.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>

#include "stride/hlip/hlip.hpp"
#include "stride/wmg/wmg.hpp"

// AddressSanitizer owns malloc itself; under it the counter is not installed and the test skips.
#if defined(__SANITIZE_ADDRESS__)
#define STRIDE_COUNT_MALLOC 0
#else
#define STRIDE_COUNT_MALLOC 1
#endif

#if STRIDE_COUNT_MALLOC
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
}

namespace {
std::atomic<long> g_allocations{0};
}

extern "C" {
void* malloc(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t m) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, m);
}
void* realloc(void* p, std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
void free(void* p) { __libc_free(p); }
}
#else
namespace {
std::atomic<long> g_allocations{0};
}
#endif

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
  if (!STRIDE_COUNT_MALLOC)
    GTEST_SKIP() << "malloc counting is not possible under AddressSanitizer";
  wmg::WmgPlanner planner(wmg::WmgSettings{}, LipModel{});
  EXPECT_EQ(allocationsOverCycles(planner), 0);
  EXPECT_EQ(planner.solverFallbacks(), 0) << "the interior point (which may allocate) answered";
}

TEST(PlannersNoAllocation, HlipCyclesDoNotAllocate) {
  if (!STRIDE_COUNT_MALLOC)
    GTEST_SKIP() << "malloc counting is not possible under AddressSanitizer";
  hlip::HlipPlanner planner(hlip::HlipSettings{}, LipModel{});
  EXPECT_EQ(allocationsOverCycles(planner), 0);
}

}  // namespace
}  // namespace stride::planners
