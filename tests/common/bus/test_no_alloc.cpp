// What the hot path allocates: after warm-up, n write() + delivery cycles of a LocomotionPlan
// (take, convert, finite check, latest slot, onData) on one participant, with every heap call of
// the process counted (glibc's malloc, calloc, realloc, posix_memalign, aligned_alloc and free are
// interposed: stride/test_support/malloc_counter.hpp), so the allocations of libddsc and
// libfastrtps and of their own threads are seen, not only operator new. Each cycle waits for its
// message's callback: the count is of n delivered messages, and the test checks that all n came,
// in order. Writer and reader share one participant (the stacks' intra-process delivery).
//   - in-process backend: no allocation at all;
//   - Cyclone DDS 0.10 and Fast DDS 2.9 allocate inside their own write path (none of it in
//     stride code); each is bounded at its measured count per message, so that one allocation
//     per message more (a std::string in stride's conversion, say) fails the test.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <thread>

#include "stride/bus/bus.hpp"
#include "stride/bus/test_domains.hpp"
#include "stride/test_support/malloc_counter.hpp"

namespace {

using namespace std::chrono_literals;
namespace bus = stride::bus;
namespace msg = stride::msg;
using stride::test_support::g_allocations;
using stride::test_support::g_frees;
using stride::test_support::kCountsAllocations;

// Heap calls per delivered message, measured (docs/bus.md "Allocation per message"): Cyclone 3.00
// (one malloc of the serialized sample and two reallocs of its buffer, all inside dds_write),
// Fast DDS 12.00. The bound is the measured count per message plus kN/4 in all for the stacks'
// own timers and threads (seen: up to 8): one more allocation per message (+kN) fails it.
constexpr long kCyclonePerMessage = 3;
constexpr long kFastPerMessage = 12;

struct LoopCount {
  long allocations{0};  // malloc, calloc, realloc, posix_memalign, aligned_alloc calls
  long frees{0};
  int delivered{0};  // callbacks during the measured loop
  int in_order{0};   // callbacks that carried the message just written
};

// n write + delivery cycles after warm-up; each waits (up to 2 s) for its own callback.
LoopCount countLoop(bus::Vendor vendor, int n) {
  auto p = bus::makeParticipant(
      {.vendor = vendor, .domain_id = bus::test_domains::kTestNoAlloc, .name = "a"});
  const auto topic = bus::makeTopic<msg::LocomotionPlan>("test/no_alloc", bus::qos::kPlanStream);
  // before the reader: its callback may run until the reader is gone
  std::atomic<int> callbacks{0};
  std::atomic<std::uint32_t> last_knot{0};
  bus::Reader<msg::LocomotionPlan> reader(*p, topic);
  bus::Writer<msg::LocomotionPlan> writer(*p, topic);
  reader.onData([&](const msg::LocomotionPlan& m) {
    last_knot.store(m.knot_count);
    callbacks.fetch_add(1);
  });
  msg::LocomotionPlan plan;
  msg::LocomotionPlan got;
  plan.knot_count = 1'000'000;  // warm-up messages are told apart from the measured ones
  for (int i = 0; i < 2000 && reader.status().samples < 20; ++i) {  // warm-up, discovery
    (void)writer.write(plan);
    (void)reader.waitFor(got, 2ms);
  }
  std::this_thread::sleep_for(50ms);  // late warm-up deliveries land before the count starts
  LoopCount c;
  const int callbacks_before = callbacks.load();
  const long allocations_before = g_allocations.load(), frees_before = g_frees.load();
  for (int i = 0; i < n; ++i) {
    plan.knot_count = static_cast<std::uint32_t>(i);
    EXPECT_TRUE(writer.write(plan));
    for (int k = 0; k < 40 && callbacks.load() - callbacks_before <= i; ++k)
      (void)reader.waitFor(got, 50ms);
    c.in_order += last_knot.load() == static_cast<std::uint32_t>(i) ? 1 : 0;
  }
  c.allocations = g_allocations.load() - allocations_before;
  c.frees = g_frees.load() - frees_before;
  c.delivered = callbacks.load() - callbacks_before;
  return c;
}

void record(const char* vendor, const LoopCount& c, int n) {
  ::testing::Test::RecordProperty(std::string(vendor) + "_allocations_per_message",
                                  std::to_string(static_cast<double>(c.allocations) / n));
  std::printf("%s: %d messages delivered, %ld allocations, %ld frees (%.2f / %.2f per message)\n",
              vendor, c.delivered, c.allocations, c.frees, static_cast<double>(c.allocations) / n,
              static_cast<double>(c.frees) / n);
}

TEST(BusNoAlloc, InprocWriteAndDeliveryDoNotAllocate) {
  if (!kCountsAllocations) GTEST_SKIP() << "AddressSanitizer owns malloc";
  constexpr int kN = 1000;
  const LoopCount c = countLoop(bus::Vendor::kInproc, kN);
  record("inproc", c, kN);
  EXPECT_EQ(c.delivered, kN);
  EXPECT_EQ(c.in_order, kN);
  EXPECT_EQ(c.allocations, 0);
  EXPECT_EQ(c.frees, 0);
}

TEST(BusNoAlloc, CycloneAllocationsAreBoundedPerMessage) {
  if (!kCountsAllocations) GTEST_SKIP() << "AddressSanitizer owns malloc";
  constexpr int kN = 200;
  const LoopCount c = countLoop(bus::Vendor::kCyclone, kN);
  record("cyclone", c, kN);
  EXPECT_EQ(c.delivered, kN);
  EXPECT_EQ(c.in_order, kN);
  EXPECT_LE(c.allocations, kN * kCyclonePerMessage + kN / 4);
}

TEST(BusNoAlloc, FastDdsAllocationsAreBoundedPerMessage) {
  if (!kCountsAllocations) GTEST_SKIP() << "AddressSanitizer owns malloc";
  constexpr int kN = 200;
  const LoopCount c = countLoop(bus::Vendor::kFast, kN);
  record("fast", c, kN);
  EXPECT_EQ(c.delivered, kN);
  EXPECT_EQ(c.in_order, kN);
  EXPECT_LE(c.allocations, kN * kFastPerMessage + kN / 4);
}

}  // namespace
