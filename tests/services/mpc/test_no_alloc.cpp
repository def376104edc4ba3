// The MPC iteration does no heap allocation once the workspace is set up (MuJoCo's rule for
// mj_step). Every malloc of this process is counted by interposing glibc's allocator.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>

#include "stride/mpc/mpc.hpp"
#include "stride/mpc/srb_simulator.hpp"
#include "stride/test_support/malloc_counter.hpp"
#include "test_support.hpp"

using stride::test_support::g_allocations;

namespace stride::mpc {
namespace {

void expectIterationsDoNotAllocate(const MpcSettings& s) {
  const MpcModel model = testing::testModel();
  MpcWorkspace ws(s, model);
  MpcPlan plan;
  MpcInput in = testing::midStanceInput(model);
  ASSERT_EQ(runMpc(s, model, in, ws, plan), MpcStatus::kSolved);  // first solve may size things
  // sanity: the counter sees allocations at all
  const long before_probe = g_allocations.load();
  void* volatile probe = std::malloc(64);
  std::free(probe);
  ASSERT_GT(g_allocations.load(), before_probe);

  long allocations = 0;
  for (int i = 0; i < 20; ++i) {
    in.time += 0.02;  // walk through the stance: the touchdown moves through the horizon
    in.x(state::kPos) += 0.008;
    if (i == 10) in.gait.stance_start = in.time;  // a touchdown: the warm start's other branch
    const long before = g_allocations.load();
    const MpcStatus st = runMpc(s, model, in, ws, plan);
    allocations += g_allocations.load() - before;
    EXPECT_EQ(st, MpcStatus::kSolved) << i;
  }
  EXPECT_EQ(allocations, 0) << "heap allocations in 20 MPC iterations";
}

TEST(MpcNoAllocation, IterationsAfterSetupDoNotAllocate) {
  if (!stride::test_support::kCountsAllocations)
    GTEST_SKIP() << "malloc counting is not possible under AddressSanitizer";
  expectIterationsDoNotAllocate(MpcSettings{});
}

TEST(MpcNoAllocation, WarmStartedIterationsDoNotAllocate) {
  if (!stride::test_support::kCountsAllocations)
    GTEST_SKIP() << "malloc counting is not possible under AddressSanitizer";
  MpcSettings s;
  s.warm_start = true;  // deploy/config/mpc.yaml's setting: the moved previous answer
  expectIterationsDoNotAllocate(s);
}

}  // namespace
}  // namespace stride::mpc
