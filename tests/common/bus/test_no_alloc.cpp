// The hot path does not allocate: after warm-up, write() and the delivery to a Reader (take,
// convert, finite check, latest slot, onData) make no heap allocation on the in-process backend.
// Cyclone DDS's path allocates nothing either; Fast DDS 2.9 allocates inside its write/receive
// path (about 11 per message, none of them in stride code), so for it the count is only reported.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <thread>

#include "stride/bus/bus.hpp"
#include "stride/bus/test_domains.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// AddressSanitizer owns operator new; counting there would measure the sanitizer.
#if defined(__SANITIZE_ADDRESS__)
#define STRIDE_COUNT_ALLOCATIONS 0
#else
#define STRIDE_COUNT_ALLOCATIONS 1
void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#endif

namespace {

using namespace std::chrono_literals;
namespace bus = stride::bus;
namespace msg = stride::msg;

// Allocations made by n write + receive cycles of a LocomotionPlan after warm-up.
long allocationsPerLoop(bus::Vendor vendor, int n) {
  if (!STRIDE_COUNT_ALLOCATIONS) {
    ADD_FAILURE() << "not reached: the tests skip under AddressSanitizer";
    return 0;
  }
  auto p = bus::makeParticipant(
      {.vendor = vendor, .domain_id = bus::test_domains::kTestNoAlloc, .name = "a"});
  const auto topic = bus::makeTopic<msg::LocomotionPlan>("test/no_alloc", bus::qos::kPlanStream);
  std::atomic<int> callbacks{0};  // before the reader: its callback may run until it is gone
  bus::Reader<msg::LocomotionPlan> reader(*p, topic);
  bus::Writer<msg::LocomotionPlan> writer(*p, topic);
  reader.onData([&](const msg::LocomotionPlan&) { ++callbacks; });
  msg::LocomotionPlan plan;
  msg::LocomotionPlan got;
  for (int i = 0; i < 2000 && reader.status().samples < 20; ++i) {  // warm-up, discovery
    (void)writer.write(plan);
    (void)reader.waitFor(got, 2ms);
  }
  const long before = g_allocations.load();
  for (int i = 0; i < n; ++i) {
    plan.knot_count = static_cast<std::uint32_t>(i);
    EXPECT_TRUE(writer.write(plan));
    (void)reader.waitFor(got, 50ms);
  }
  return g_allocations.load() - before;
}

TEST(BusNoAlloc, InprocWriteAndDeliveryDoNotAllocate) {
  if (!STRIDE_COUNT_ALLOCATIONS) GTEST_SKIP() << "AddressSanitizer replaces operator new";
  EXPECT_EQ(allocationsPerLoop(bus::Vendor::kInproc, 1000), 0);
}

TEST(BusNoAlloc, CycloneWriteAndDeliveryDoNotAllocate) {
  if (!STRIDE_COUNT_ALLOCATIONS) GTEST_SKIP() << "AddressSanitizer replaces operator new";
  EXPECT_EQ(allocationsPerLoop(bus::Vendor::kCyclone, 200), 0);
}

TEST(BusNoAlloc, FastDdsAllocationsAreBoundedPerMessage) {
  if (!STRIDE_COUNT_ALLOCATIONS) GTEST_SKIP() << "AddressSanitizer replaces operator new";
  const long count = allocationsPerLoop(bus::Vendor::kFast, 200);
  RecordProperty("fast_allocations_per_message", std::to_string(count / 200.0));
  // a regression in stride's own conversion (e.g. a std::string) would add per-field allocations
  EXPECT_LE(count, 200 * 16);
}

}  // namespace
