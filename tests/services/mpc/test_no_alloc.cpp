// The MPC iteration does no heap allocation once the workspace is set up (MuJoCo's rule for
// mj_step). Every malloc of this process is counted by interposing glibc's allocator.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>

#include "stride/mpc/mpc.hpp"
#include "stride/mpc/srb_simulator.hpp"
#include "test_support.hpp"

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

namespace stride::mpc {
namespace {

TEST(MpcNoAllocation, IterationsAfterSetupDoNotAllocate) {
  if (!STRIDE_COUNT_MALLOC) GTEST_SKIP() << "malloc counting is not possible under AddressSanitizer";
  const MpcModel model = testing::testModel();
  const MpcSettings s;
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
    const long before = g_allocations.load();
    const MpcStatus st = runMpc(s, model, in, ws, plan);
    allocations += g_allocations.load() - before;
    EXPECT_EQ(st, MpcStatus::kSolved) << i;
  }
  EXPECT_EQ(allocations, 0) << "heap allocations in 20 MPC iterations";
}

}  // namespace
}  // namespace stride::mpc
