// Allocation counting for the qp tests that link the EIGEN_RUNTIME_NO_MALLOC copy of the library:
// Eigen's own allocations assert there, and this replaced operator new counts every other heap
// allocation while a NoAllocationScope is alive. It defines the global operator new/delete, so
// include it in exactly one source file of a test binary.
#pragma once

#include <Eigen/Core>
#include <atomic>
#include <cstdlib>
#include <new>

// GCC pairs the replaced operator delete with the builtin operator new and warns; they match here
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace stride::qp::testing {
inline std::atomic<bool> g_counting{false};
inline std::atomic<long> g_allocations{0};

/// While alive: Eigen may not allocate, and g_allocations counts operator new calls.
struct NoAllocationScope {
  NoAllocationScope() {
    g_allocations = 0;
    g_counting = true;
    Eigen::internal::set_is_malloc_allowed(false);
  }
  ~NoAllocationScope() {
    Eigen::internal::set_is_malloc_allowed(true);
    g_counting = false;
  }
};
}  // namespace stride::qp::testing

void* operator new(std::size_t size) {
  if (stride::qp::testing::g_counting.load(std::memory_order_relaxed))
    stride::qp::testing::g_allocations.fetch_add(1);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
