// The link-fault layer on real DDS, across vendors (so the samples cross real UDP sockets):
//  - a Cyclone DDS FaultyReader under the sim clock, fed by a Fast DDS writer: what it shows each
//    tick is exactly what the same FaultQueue computes offline from the same stamps (the layer
//    adds nothing that depends on the middleware's threads or timing);
//  - a Cyclone DDS FaultyWriter under the wall clock, read by Fast DDS: exactly the samples the
//    model lets through arrive, each no earlier than its delay.
// Domains kBusFaults (130, 131).
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

#include "stride/bus/faults.hpp"
#include "stride/bus/test_domains.hpp"
#include "stride/test_support/wait.hpp"

namespace {

namespace bus = stride::bus;
namespace msg = stride::msg;
using namespace std::chrono_literals;
using stride::test_support::waitUntil;

constexpr int kSimDomain = bus::test_domains::kBusFaults.first;       // 130
constexpr int kWallDomain = bus::test_domains::kBusFaults.first + 1;  // 131
static_assert(bus::test_domains::kBusFaults.contains(kWallDomain));
constexpr std::int64_t kMs = 1'000'000;
const bus::QosOverride kDeep{.history_depth = 32};  // no keep-last-1 overwrites in the test itself

TEST(FaultsOverDds, SimClockReaderMatchesTheOfflineModel) {
  auto fast =
      bus::makeParticipant({.vendor = bus::Vendor::kFast, .domain_id = kSimDomain, .name = "w"});
  auto cyc =
      bus::makeParticipant({.vendor = bus::Vendor::kCyclone, .domain_id = kSimDomain, .name = "r"});
  bus::Writer<msg::LocomotionPlan> w(*fast, bus::topics::kLocomotionPlan, kDeep);
  // discovery: data must flow to a plain reader first (kept, so the writer's match count is exact)
  bus::Reader<msg::LocomotionPlan> probe(*cyc, bus::topics::kLocomotionPlan, kDeep);
  {
    msg::LocomotionPlan p{}, got;
    p.header.sim_time_ns = -1;
    ASSERT_TRUE(waitUntil(
        [&] {
          (void)w.write(p);
          return probe.waitFor(got, 20ms);
        },
        20s))
        << "no sample from Fast DDS to Cyclone DDS in 20 s";
  }
  bus::LinkFaultSpec s;
  s.topic = std::string(bus::topics::kLocomotionPlan.spec.name);
  s.seed = 2024;
  s.delay_ns = 7 * kMs;
  s.jitter_ns = 3 * kMs;
  s.loss = 0.1;
  s.burst = {.enabled = true, .p_good_bad = 0.03, .p_bad_good = 0.3};
  s.duplicate = 0.05;
  s.reorder = 0.05;
  s.reorder_extra_ns = 6 * kMs;
  bus::FaultyReader<msg::LocomotionPlan> r(*cyc, bus::topics::kLocomotionPlan, &s, kDeep);
  ASSERT_TRUE(waitUntil([&] { return w.status().matched >= 2 && r.status().matched >= 1; }, 10s));
  std::this_thread::sleep_for(300ms);

  bus::FaultQueue<msg::LocomotionPlan> offline(s);
  msg::LocomotionPlan out, expect, m{};
  int mismatches = 0, taken = 0;
  constexpr int kTicks = 400;
  for (int k = 1; k <= kTicks; ++k) {
    const std::int64_t t = k * kMs;
    if (k % 2 == 0) {  // a plan every 2 ms of sim time
      m.header.sim_time_ns = t;
      m.observation_seq = static_cast<std::uint64_t>(k);
      const std::uint64_t arrived = r.status().samples + 1;
      ASSERT_TRUE(w.write(m));
      ASSERT_TRUE(waitUntil([&] { return r.status().samples >= arrived; }, 5s))
          << "plan " << k << " did not arrive (probe got " << probe.status().samples << ", layer "
          << r.status().samples << ", writer wrote " << w.status().samples << ", matched "
          << w.status().matched << ")";
      msg::LocomotionPlan sent = m;
      sent.header.seq = w.lastSeq();
      offline.push(sent, sent.header.seq, t);
    }
    r.advance(t);
    bool have_expect = false;
    while (offline.pop(t, expect)) have_expect = true;
    const bool have = r.takeLatest(out);
    if (have != have_expect || (have && out.observation_seq != expect.observation_seq))
      ++mismatches;
    taken += have;
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(taken, 120);
  const bus::FaultCounters c = r.faultCounters(), o = offline.counters();
  EXPECT_EQ(c.offered, 200u);
  EXPECT_EQ(c.delivered, o.delivered);
  EXPECT_EQ(c.dropped_loss, o.dropped_loss);
  EXPECT_EQ(c.dropped_burst, o.dropped_burst);
  EXPECT_EQ(c.duplicated, o.duplicated);
  EXPECT_EQ(c.out_of_order, o.out_of_order);
  EXPECT_EQ(c.imbalance(), 0);
  EXPECT_GT(c.dropped_loss + c.dropped_burst, 10u);
}

TEST(FaultsOverDds, WallClockWriterDelaysAndLosesWhatTheModelSays) {
  auto cyc = bus::makeParticipant(
      {.vendor = bus::Vendor::kCyclone, .domain_id = kWallDomain, .name = "w"});
  auto fast =
      bus::makeParticipant({.vendor = bus::Vendor::kFast, .domain_id = kWallDomain, .name = "r"});
  constexpr int kN = 200;
  std::mutex mutex;
  std::array<std::int64_t, kN + 1> received_ns{};
  std::array<int, kN + 1> copies{};
  bus::Reader<msg::LocomotionPlan> r(*fast, bus::topics::kLocomotionPlan, kDeep);
  r.onData([&](const msg::LocomotionPlan& p) {
    if (p.observation_seq == 0 || p.observation_seq > kN) return;
    std::lock_guard lock(mutex);
    if (copies[p.observation_seq]++ == 0)
      received_ns[p.observation_seq] = bus::detail::monotonicNowNs();
  });
  {  // discovery with a plain writer
    bus::Writer<msg::LocomotionPlan> probe(*cyc, bus::topics::kLocomotionPlan, kDeep);
    msg::LocomotionPlan p{};
    ASSERT_TRUE(waitUntil(
        [&] {
          (void)probe.write(p);
          std::this_thread::sleep_for(20ms);
          return r.status().samples > 0;
        },
        20s))
        << "no sample from Cyclone DDS to Fast DDS in 20 s";
  }
  bus::LinkFaultSpec s;
  s.topic = std::string(bus::topics::kLocomotionPlan.spec.name);
  s.side = bus::FaultSide::kWriter;
  s.clock = bus::FaultClock::kWall;
  s.seed = 99;
  s.delay_ns = 25 * kMs;
  s.jitter_ns = 5 * kMs;
  s.loss = 0.3;
  s.duplicate = 0.1;
  bus::FaultyWriter<msg::LocomotionPlan> w(*cyc, bus::topics::kLocomotionPlan, &s, kDeep);
  ASSERT_TRUE(waitUntil([&] { return w.status().matched >= 1; }, 10s));
  std::this_thread::sleep_for(300ms);  // the Fast DDS reader matches the new writer too

  std::array<std::int64_t, kN + 1> sent_ns{};
  msg::LocomotionPlan m{};
  for (int k = 1; k <= kN; ++k) {
    m.observation_seq = static_cast<std::uint64_t>(k);
    sent_ns[k] = bus::detail::monotonicNowNs();
    ASSERT_TRUE(w.write(m));
    std::this_thread::sleep_for(3ms);
  }
  bus::FaultModel model(s);  // the writer's index is its own write count: 1, 2, ...
  int expected = 0, expected_dups = 0;
  std::array<bool, kN + 1> survives{};
  for (int k = 1; k <= kN; ++k) {
    const bus::FaultDecision d = model.decide(static_cast<std::uint64_t>(k));
    survives[k] = d.copies > 0;
    expected += survives[k];
    expected_dups += d.copies == 2;
  }
  ASSERT_TRUE(waitUntil([&] { return w.faultCounters().pending == 0; }, 2s));
  ASSERT_TRUE(waitUntil(
      [&] {
        std::lock_guard lock(mutex);
        int got = 0;
        for (int k = 1; k <= kN; ++k) got += copies[k] > 0;
        return got >= expected;
      },
      5s));
  std::this_thread::sleep_for(100ms);
  std::lock_guard lock(mutex);
  int wrong = 0, dups = 0;
  double min_ms = 1e9, max_ms = 0;
  for (int k = 1; k <= kN; ++k) {
    wrong += survives[k] != (copies[k] > 0);
    dups += copies[k] == 2;
    if (copies[k] > 0) {
      const double ms = static_cast<double>(received_ns[k] - sent_ns[k]) * 1e-6;
      min_ms = std::min(min_ms, ms);
      max_ms = std::max(max_ms, ms);
    }
  }
  EXPECT_EQ(wrong, 0) << "the samples that arrived are not those the model let through";
  EXPECT_EQ(dups, expected_dups);
  EXPECT_NEAR(expected, 0.7 * kN, 30);
  EXPECT_GE(min_ms, 20.0);  // delay - jitter
  // 30 ms at most plus the wire; measured 30-59 ms at load average 15 on 2 cores
  EXPECT_LT(max_ms, 150.0) << "released far too late";
  std::printf(
      "wall-clock writer: %d of %d arrived, %d twice, latency %.1f .. %.1f ms (20 .. 30 + wire)\n",
      expected, kN, dups, min_ms, max_ms);
  const bus::FaultCounters c = w.faultCounters();
  EXPECT_EQ(c.offered, static_cast<std::uint64_t>(kN));
  EXPECT_EQ(c.delivered, static_cast<std::uint64_t>(expected + expected_dups));
  EXPECT_EQ(c.imbalance(), 0);
}

}  // namespace
