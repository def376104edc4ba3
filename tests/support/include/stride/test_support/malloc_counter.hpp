// Counts the heap allocations of this whole process, for the no-allocation tests of a control
// tick: glibc's allocator is interposed (malloc, calloc, realloc, posix_memalign and aligned_alloc
// count, then call __libc_*; free is counted apart, in g_frees), so allocations from every library
// the tick calls (model, qp, Eigen, std, the DDS stacks) are seen, not only those of Eigen objects.
// It defines those C functions: include it in exactly one source file of a test binary.
// AddressSanitizer owns malloc itself; under it nothing is interposed and kCountsAllocations is
// false (the tests skip).
#pragma once

// the system's declarations of the functions defined below come first (Eigen includes
// mm_malloc.h, whose posix_memalign clashes with a definition it follows)
#include <Eigen/Core>
#include <atomic>
#include <cstddef>
#include <cstdlib>

namespace stride::test_support {

inline std::atomic<bool> g_counting{true};  // allocations count while true
inline std::atomic<long> g_allocations{0};
inline std::atomic<long> g_frees{0};  // free() calls with a non-null pointer, while counting

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kCountsAllocations = false;
#else
inline constexpr bool kCountsAllocations = true;
#endif

}  // namespace stride::test_support

#if !defined(__SANITIZE_ADDRESS__)
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}

namespace stride::test_support::detail {
inline void countAllocation() {
  if (g_counting.load(std::memory_order_relaxed))
    g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace stride::test_support::detail

extern "C" {
void* malloc(std::size_t n) {
  stride::test_support::detail::countAllocation();
  return __libc_malloc(n);
}
void* calloc(std::size_t a, std::size_t b) {
  stride::test_support::detail::countAllocation();
  return __libc_calloc(a, b);
}
void* realloc(void* p, std::size_t n) {
  stride::test_support::detail::countAllocation();
  return __libc_realloc(p, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  stride::test_support::detail::countAllocation();
  *out = __libc_memalign(alignment, n);
  return *out ? 0 : 12;  // ENOMEM
}
void* aligned_alloc(std::size_t alignment, std::size_t n) {
  stride::test_support::detail::countAllocation();
  return __libc_memalign(alignment, n);
}
void free(void* p) {
  if (p && stride::test_support::g_counting.load(std::memory_order_relaxed))
    stride::test_support::g_frees.fetch_add(1, std::memory_order_relaxed);
  __libc_free(p);
}
}
#endif
