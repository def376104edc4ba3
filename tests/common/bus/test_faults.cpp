// The link-fault layer (stride/bus/faults.hpp, fault_config.hpp): each fault model's statistics
// against its parameters with fixed seeds, determinism (same seed, same faults; the draws of a
// sample do not depend on which samples came before it), the queue's release order and books, the
// Reader/Writer wrappers on the in-process bus under the sim clock and the wall clock, no heap
// allocation per sample after set-up, and the one parser's answers and errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <new>
#include <vector>

#include "stride/bus/fault_config.hpp"
#include "stride/bus/faults.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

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

namespace bus = stride::bus;
namespace msg = stride::msg;
using bus::FaultDecision;
using bus::LinkFaultSpec;

constexpr std::int64_t kMs = 1'000'000;

LinkFaultSpec spec(std::uint64_t seed = 1) {
  LinkFaultSpec s;
  s.topic = "stride/locomotion_plan";
  s.seed = seed;
  return s;
}

// --- statistics of each model ---------------------------------------------------------------

TEST(FaultModel, BernoulliLossRateMatchesItsProbability) {
  for (const double p : {0.01, 0.1, 0.5}) {
    LinkFaultSpec s = spec(42);
    s.loss = p;
    bus::FaultModel m(s);
    constexpr int n = 200'000;
    int lost = 0;
    for (int i = 1; i <= n; ++i) lost += m.decide(i).drop == FaultDecision::Drop::kLoss;
    const double rate = static_cast<double>(lost) / n;
    const double sigma = std::sqrt(p * (1 - p) / n);
    EXPECT_NEAR(rate, p, 4 * sigma) << "p " << p;  // 4 sigma of a binomial
  }
}

// Gilbert's model: loss only in the bad state. Mean loss p/(p+r), mean burst 1/r.
TEST(FaultModel, GilbertElliottMeanLossAndBurstLength) {
  LinkFaultSpec s = spec(7);
  s.burst = {
      .enabled = true, .p_good_bad = 0.02, .p_bad_good = 0.25, .loss_good = 0.0, .loss_bad = 1.0};
  bus::FaultModel m(s);
  constexpr int n = 400'000;
  int lost = 0, bursts = 0, run = 0, entries = 0;
  long burst_samples = 0;
  for (int i = 1; i <= n; ++i) {
    const FaultDecision d = m.decide(i);
    entries += d.burst_entry;
    if (d.drop == FaultDecision::Drop::kBurst) {
      ++lost;
      ++run;
    } else if (run > 0) {
      ++bursts;
      burst_samples += run;
      run = 0;
    }
  }
  const double rate = static_cast<double>(lost) / n;
  const double mean_burst = static_cast<double>(burst_samples) / bursts;
  std::printf(
      "Gilbert-Elliott: loss %.4f (expected %.4f), mean burst %.3f (expected 4) over %d bursts\n",
      rate, s.burst.meanLoss(), mean_burst, bursts);
  // Bounds: the variance of a
  // bursty rate is about (1 + 2 * (1 - r) / r) = 7 times the binomial one; 4 of those sigma.
  EXPECT_NEAR(rate, s.burst.meanLoss(), 4 * std::sqrt(7 * 0.074 * 0.926 / n));
  EXPECT_NEAR(mean_burst, 4.0, 0.1);  // about 7400 bursts: sigma of the mean 0.04
  EXPECT_NEAR(static_cast<double>(entries) / n, 0.02 * (1 - s.burst.stationaryBad()), 0.001);
}

TEST(FaultModel, GilbertElliottWithLossInBothStates) {
  LinkFaultSpec s = spec(3);
  s.burst = {
      .enabled = true, .p_good_bad = 0.05, .p_bad_good = 0.2, .loss_good = 0.01, .loss_bad = 0.5};
  bus::FaultModel m(s);
  constexpr int n = 400'000;
  int lost = 0, bad = 0;
  for (int i = 1; i <= n; ++i) {
    const FaultDecision d = m.decide(i);
    lost += d.drop == FaultDecision::Drop::kBurst;
    bad += d.bad_state;
  }
  EXPECT_NEAR(static_cast<double>(bad) / n, 0.2, 0.01);  // P(bad) = 0.05 / 0.25
  EXPECT_NEAR(static_cast<double>(lost) / n, 0.2 * 0.5 + 0.8 * 0.01, 0.006);
}

TEST(FaultModel, FixedDelayAndUniformJitter) {
  LinkFaultSpec s = spec(5);
  s.delay_ns = 20 * kMs;
  bus::FaultModel fixed(s);
  for (int i = 1; i <= 1000; ++i) ASSERT_EQ(fixed.decide(i).delay_ns[0], 20 * kMs);

  s.jitter_ns = 6 * kMs;
  bus::FaultModel m(s);
  constexpr int n = 100'000;
  double sum = 0, sum2 = 0;
  std::int64_t lo = INT64_MAX, hi = 0;
  for (int i = 1; i <= n; ++i) {
    const std::int64_t d = m.decide(i).delay_ns[0];
    lo = std::min(lo, d);
    hi = std::max(hi, d);
    sum += static_cast<double>(d);
    sum2 += static_cast<double>(d) * static_cast<double>(d);
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_GE(lo, 14 * kMs);
  EXPECT_LE(hi, 26 * kMs);
  EXPECT_LT(lo, 14.01 * kMs);  // the whole range is used
  EXPECT_GT(hi, 25.99 * kMs);
  EXPECT_NEAR(mean, 20.0 * kMs, 0.05 * kMs);                            // sigma 0.011 ms
  EXPECT_NEAR(std::sqrt(var), 6.0 * kMs / std::sqrt(3.0), 0.05 * kMs);  // 3.46 ms

  // jitter wider than the delay is clamped at zero, never negative
  s.delay_ns = 1 * kMs;
  bus::FaultModel clamped(s);
  for (int i = 1; i <= 10'000; ++i) ASSERT_GE(clamped.decide(i).delay_ns[0], 0);
}

TEST(FaultModel, DuplicationAndReorderingRates) {
  LinkFaultSpec s = spec(9);
  s.delay_ns = 5 * kMs;
  s.duplicate = 0.05;
  s.reorder = 0.1;
  s.reorder_extra_ns = 30 * kMs;
  bus::FaultModel m(s);
  constexpr int n = 200'000;
  int dup = 0, reordered = 0, copies = 0;
  for (int i = 1; i <= n; ++i) {
    const FaultDecision d = m.decide(i);
    dup += d.copies == 2;
    for (int c = 0; c < d.copies; ++c) {
      ++copies;
      reordered += d.reordered[c];
      ASSERT_EQ(d.delay_ns[c], d.reordered[c] ? 35 * kMs : 5 * kMs);
    }
  }
  EXPECT_NEAR(static_cast<double>(dup) / n, 0.05, 4 * std::sqrt(0.05 * 0.95 / n));
  EXPECT_NEAR(static_cast<double>(reordered) / copies, 0.1, 4 * std::sqrt(0.1 * 0.9 / copies));
}

// --- determinism -----------------------------------------------------------------------------

TEST(FaultModel, SameSeedSameFaultsOtherSeedOthers) {
  LinkFaultSpec s = spec(11);
  s.loss = 0.2;
  s.jitter_ns = 3 * kMs;
  s.duplicate = 0.1;
  s.burst = {.enabled = true, .p_good_bad = 0.05, .p_bad_good = 0.3};
  bus::FaultModel a(s), b(s);
  s.seed = 12;
  bus::FaultModel c(s);
  int differ = 0;
  for (int i = 1; i <= 5000; ++i) {
    const FaultDecision da = a.decide(i), db = b.decide(i), dc = c.decide(i);
    ASSERT_EQ(da.drop, db.drop);
    ASSERT_EQ(da.copies, db.copies);
    ASSERT_EQ(da.delay_ns[0], db.delay_ns[0]);
    ASSERT_EQ(da.delay_ns[1], db.delay_ns[1]);
    differ += da.drop != dc.drop || da.delay_ns[0] != dc.delay_ns[0];
  }
  EXPECT_GT(differ, 4000);
}

// A sample's fate depends on its index, not on which samples the layer saw before it: the chain
// steps over the indices it did not see with the same draws.
TEST(FaultModel, FateDoesNotDependOnSamplesLostBeforeTheLayer) {
  LinkFaultSpec s = spec(21);
  s.loss = 0.1;
  s.jitter_ns = 2 * kMs;
  s.burst = {.enabled = true, .p_good_bad = 0.05, .p_bad_good = 0.3};
  bus::FaultModel all(s), odd(s);
  for (int i = 1; i <= 3000; ++i) {
    const FaultDecision d = all.decide(i);
    if (i % 2 == 0 && i % 10 != 0) continue;  // odd sees 1, 3, 5, ..., 10, 11, 13, ...
    const FaultDecision e = odd.decide(i);
    ASSERT_EQ(d.drop, e.drop) << i;
    ASSERT_EQ(d.bad_state, e.bad_state) << i;
    ASSERT_EQ(d.delay_ns[0], e.delay_ns[0]) << i;
  }
}

TEST(FaultModel, TopicAndSideArePartOfTheKey) {
  LinkFaultSpec s = spec(1);
  s.loss = 0.5;
  LinkFaultSpec t = s;
  t.topic = "stride/robot_state";
  LinkFaultSpec w = s;
  w.side = bus::FaultSide::kWriter;
  bus::FaultModel ms(s), mt(t), mw(w);
  int st = 0, sw = 0;
  for (int i = 1; i <= 1000; ++i) {
    const auto a = ms.decide(i).drop, b = mt.decide(i).drop, c = mw.decide(i).drop;
    st += a != b;
    sw += a != c;
  }
  EXPECT_GT(st, 400);  // independent: about half differ
  EXPECT_GT(sw, 400);
}

// --- the queue ------------------------------------------------------------------------------

msg::LocomotionPlan plan(std::uint64_t seq, std::int64_t sim_ns) {
  msg::LocomotionPlan p{};
  p.header.seq = seq;
  p.header.sim_time_ns = sim_ns;
  return p;
}

TEST(FaultQueue, ReleasesAtSendPlusDelayInOrder) {
  LinkFaultSpec s = spec();
  s.delay_ns = 20 * kMs;
  bus::FaultQueue<msg::LocomotionPlan> q(s);
  q.push(plan(1, 0), 1, 0);
  q.push(plan(2, 10 * kMs), 2, 10 * kMs);
  msg::LocomotionPlan out;
  EXPECT_FALSE(q.pop(20 * kMs - 1, out));
  ASSERT_TRUE(q.pop(20 * kMs, out));
  EXPECT_EQ(out.header.seq, 1u);
  EXPECT_FALSE(q.pop(29 * kMs, out));
  ASSERT_EQ(q.nextRelease().value(), 30 * kMs);
  ASSERT_TRUE(q.pop(30 * kMs, out));
  EXPECT_EQ(out.header.seq, 2u);
  EXPECT_FALSE(q.nextRelease().has_value());
  const auto& c = q.counters();
  EXPECT_EQ(c.offered, 2u);
  EXPECT_EQ(c.delivered, 2u);
  EXPECT_EQ(c.delay_total_ns, 40 * kMs);
  EXPECT_EQ(c.delay_max_ns, 20 * kMs);
  EXPECT_EQ(c.imbalance(), 0);
}

// Every fault at once over 20000 samples at 1 kHz, polled every tick: the books balance, reordered
// and jittered copies overtake (out_of_order), duplicates arrive twice, the queue never overflows
// when it is big enough, and overflows are counted when it is not.
TEST(FaultQueue, BooksBalanceUnderEveryFault) {
  for (const std::uint32_t queue : {64u, 4u}) {
    LinkFaultSpec s = spec(33);
    s.delay_ns = 10 * kMs;
    s.jitter_ns = 2 * kMs;
    s.loss = 0.05;
    s.burst = {.enabled = true, .p_good_bad = 0.01, .p_bad_good = 0.25};
    s.duplicate = 0.02;
    s.reorder = 0.05;
    s.reorder_extra_ns = 5 * kMs;
    s.queue = queue;
    bus::FaultQueue<msg::LocomotionPlan> q(s);
    msg::LocomotionPlan out;
    std::uint64_t seen = 0, late = 0, max_seq = 0;
    for (std::uint64_t k = 1; k <= 20'000; ++k) {
      const std::int64_t t = static_cast<std::int64_t>(k) * kMs;
      q.push(plan(k, t), k, t);
      while (q.pop(t, out)) {
        ++seen;
        late += out.header.seq < max_seq;
        max_seq = std::max<std::uint64_t>(max_seq, out.header.seq);
        ASSERT_GE(t - out.header.sim_time_ns, 8 * kMs);
      }
    }
    const auto& c = q.counters();
    EXPECT_EQ(c.imbalance(), 0) << queue;
    EXPECT_EQ(c.delivered, seen);
    EXPECT_EQ(c.out_of_order, late);
    EXPECT_GT(c.out_of_order, 500u);  // jitter of +-2 ms at a 1 ms period reorders often
    EXPECT_GT(c.duplicated, 300u);
    EXPECT_GT(c.dropped_loss, 800u);
    EXPECT_GT(c.dropped_burst, 500u);
    if (queue == 64) {
      EXPECT_EQ(c.dropped_overflow, 0u);
      EXPECT_LE(c.max_pending, 20u);  // 10-17 ms held at 1 kHz
    } else {
      EXPECT_GT(c.dropped_overflow, 10'000u);
      EXPECT_EQ(c.max_pending, 4u);
    }
  }
}

// --- the wrappers on the in-process bus ------------------------------------------------------

// A lockstep-like run: a writer publishes a plan every 5 ms of sim time, the consumer advances
// its sim clock every 1 ms tick and takes the newest. What it sees each tick is the same in two
// runs with the same seed, and every plan it takes is at least the delay old.
std::vector<std::pair<std::int64_t, std::uint64_t>> lockstepRun(bool faults_at_reader) {
  auto p = bus::makeParticipant({.vendor = bus::Vendor::kInproc, .name = "t"});
  LinkFaultSpec s = spec(77);
  s.delay_ns = 12 * kMs;
  s.jitter_ns = 3 * kMs;
  s.loss = 0.1;
  s.duplicate = 0.05;
  s.reorder = 0.05;
  s.side = faults_at_reader ? bus::FaultSide::kReader : bus::FaultSide::kWriter;
  bus::FaultyWriter<msg::LocomotionPlan> w(*p, bus::topics::kLocomotionPlan,
                                           faults_at_reader ? nullptr : &s);
  bus::FaultyReader<msg::LocomotionPlan> r(*p, bus::topics::kLocomotionPlan,
                                           faults_at_reader ? &s : nullptr);
  std::vector<std::pair<std::int64_t, std::uint64_t>> seen;
  msg::LocomotionPlan out;
  for (int tick = 0; tick < 2000; ++tick) {
    const std::int64_t t = tick * kMs;
    if (tick % 5 == 0) {
      msg::LocomotionPlan m = plan(0, t);
      m.observation_seq = static_cast<std::uint64_t>(tick);
      EXPECT_TRUE(w.write(m));
    }
    w.advance(t);
    r.advance(t);
    if (r.takeLatest(out)) {
      EXPECT_GE(t - out.header.sim_time_ns, 9 * kMs);
      EXPECT_LE(t - out.header.sim_time_ns, 16 * kMs + 10 * kMs);  // reorder extra 10 ms
      seen.emplace_back(t, out.observation_seq);
    }
  }
  const bus::FaultCounters c = faults_at_reader ? r.faultCounters() : w.faultCounters();
  EXPECT_EQ(c.offered, 400u);
  EXPECT_EQ(c.imbalance(), 0);
  EXPECT_GT(c.dropped_loss, 20u);
  EXPECT_GT(c.delivered, 300u);
  EXPECT_EQ((faults_at_reader ? w.faultCounters() : r.faultCounters()).offered, 0u);
  return seen;
}

TEST(FaultyEndpoints, LockstepRunsAreDeterministicOnEitherSide) {
  for (const bool at_reader : {true, false}) {
    const auto a = lockstepRun(at_reader);
    const auto b = lockstepRun(at_reader);
    EXPECT_EQ(a, b) << (at_reader ? "reader" : "writer");
    EXPECT_GT(a.size(), 250u);
  }
}

TEST(FaultyEndpoints, WithoutASpecTheyAreThePlainEndpoints) {
  auto p = bus::makeParticipant({.vendor = bus::Vendor::kInproc, .name = "t"});
  bus::FaultyWriter<msg::LocomotionPlan> w(*p, bus::topics::kLocomotionPlan, nullptr);
  bus::FaultyReader<msg::LocomotionPlan> r(*p, bus::topics::kLocomotionPlan, nullptr);
  EXPECT_FALSE(w.faulty());
  EXPECT_FALSE(r.faulty());
  int callbacks = 0;
  r.onData([&](const msg::LocomotionPlan&) { ++callbacks; });
  ASSERT_TRUE(w.write(plan(0, 5)));
  msg::LocomotionPlan out;
  ASSERT_TRUE(r.takeLatest(out));  // no advance needed
  EXPECT_EQ(out.header.seq, 1u);
  EXPECT_EQ(callbacks, 1);
  EXPECT_EQ(r.faultCounters().offered, 0u);
}

// Zero delay under the sim clock: a plan is visible as soon as the consumer's clock has reached
// its stamp; a non-finite sample is refused by the writer (false) and counted by the bus.
TEST(FaultyEndpoints, ZeroDelaySimClockAndNonFiniteSamples) {
  auto p = bus::makeParticipant({.vendor = bus::Vendor::kInproc, .name = "t"});
  LinkFaultSpec s = spec();
  s.loss = 0.0;
  bus::FaultyWriter<msg::LocomotionPlan> w(*p, bus::topics::kLocomotionPlan, &s);
  LinkFaultSpec rs = s;
  bus::FaultyReader<msg::LocomotionPlan> r(*p, bus::topics::kLocomotionPlan, &rs);
  msg::LocomotionPlan out;
  ASSERT_TRUE(w.write(plan(0, 3 * kMs)));
  EXPECT_FALSE(r.takeLatest(out));  // the reader's clock has not started
  r.advance(2 * kMs);
  EXPECT_FALSE(r.takeLatest(out));
  r.advance(3 * kMs);
  ASSERT_TRUE(r.takeLatest(out));
  ASSERT_TRUE(w.write(plan(0, 3 * kMs)));  // due at once: the reader's clock is past it
  ASSERT_TRUE(r.takeLatest(out));
  msg::LocomotionPlan bad = plan(0, 4 * kMs);
  bad.knot_dt = std::nan("");
  EXPECT_FALSE(w.write(bad));
  EXPECT_EQ(w.status().rejected_invalid, 1u);
  EXPECT_EQ(w.faultCounters().offered, 2u);
}

// Under the wall clock the layer's thread releases samples when the delay has passed.
TEST(FaultyEndpoints, WallClockDelayOnEitherSide) {
  for (const bool at_reader : {true, false}) {
    auto p = bus::makeParticipant({.vendor = bus::Vendor::kInproc, .name = "t"});
    LinkFaultSpec s = spec();
    s.clock = bus::FaultClock::kWall;
    s.delay_ns = 30 * kMs;
    bus::FaultyWriter<msg::LocomotionPlan> w(*p, bus::topics::kLocomotionPlan,
                                             at_reader ? nullptr : &s);
    bus::FaultyReader<msg::LocomotionPlan> r(*p, bus::topics::kLocomotionPlan,
                                             at_reader ? &s : nullptr);
    msg::LocomotionPlan out;
    for (int i = 0; i < 5; ++i) {
      const std::int64_t t0 = bus::detail::monotonicNowNs();
      ASSERT_TRUE(w.write(plan(0, 0)));
      ASSERT_TRUE(r.waitFor(out, std::chrono::milliseconds(500)));
      const double ms = static_cast<double>(bus::detail::monotonicNowNs() - t0) * 1e-6;
      EXPECT_GE(ms, 30.0);
      EXPECT_LT(ms, 130.0) << "released far too late";  // measured 30-31 ms (load 15, 2 cores)
    }
  }
}

// After set-up, writing, releasing and taking a LocomotionPlan through the layer allocates nothing
// (sim clock: on the caller's thread; wall clock: on the release thread).
TEST(FaultyEndpoints, NoHeapAllocationPerSample) {
  if (!STRIDE_COUNT_ALLOCATIONS) GTEST_SKIP() << "AddressSanitizer owns operator new";
  for (const bool wall : {false, true}) {
    auto p = bus::makeParticipant({.vendor = bus::Vendor::kInproc, .name = "t"});
    LinkFaultSpec s = spec(5);
    s.clock = wall ? bus::FaultClock::kWall : bus::FaultClock::kSim;
    s.delay_ns = wall ? 0 : 3 * kMs;
    s.jitter_ns = wall ? 0 : 1 * kMs;
    s.loss = 0.1;
    s.duplicate = 0.1;
    s.burst = {.enabled = true, .p_good_bad = 0.05, .p_bad_good = 0.3};
    LinkFaultSpec ws = s;
    ws.side = bus::FaultSide::kWriter;
    bus::FaultyWriter<msg::LocomotionPlan> w(*p, bus::topics::kLocomotionPlan, &ws);
    bus::FaultyReader<msg::LocomotionPlan> r(*p, bus::topics::kLocomotionPlan, &s);
    std::atomic<int> callbacks{0};
    r.onData([&](const msg::LocomotionPlan&) { ++callbacks; });
    msg::LocomotionPlan out, m = plan(0, 0);
    auto loop = [&](int from, int to) {
      for (int k = from; k < to; ++k) {
        m.header.sim_time_ns = k * kMs;
        (void)w.write(m);
        w.advance(k * kMs);
        r.advance(k * kMs);
        (void)r.takeLatest(out);
        if (wall) usleep(200);  // a sample every 0.2 ms, not a burst that overflows the queue
      }
    };
    loop(0, 200);  // warm-up
    if (wall) usleep(20'000);
    const long before = g_allocations.load();
    loop(200, 1200);
    if (wall) usleep(20'000);
    const long allocations = g_allocations.load() - before;
    EXPECT_EQ(allocations, 0) << (wall ? "wall" : "sim");
    EXPECT_GT(callbacks.load(), 500) << (wall ? "wall" : "sim");
    EXPECT_EQ(r.faultCounters().dropped_overflow + w.faultCounters().dropped_overflow, 0u);
  }
}

// --- configuration ----------------------------------------------------------------------------

TEST(FaultConfig, ParsesEveryKey) {
  const auto set = bus::parseLinkFaults(R"(
mode: lockstep
link_faults:
  seed: 7
  stride/locomotion_plan:
    at: reader
    service: wbc
    delay_ms: 20
    jitter_ms: 2.5
    loss: 0.1
    burst: {loss: 0.1, length: 4}
    duplicate: 0.01
    reorder: {probability: 0.05, extra_ms: 15}
    queue: 32
  stride/robot_state:
    - {at: writer, clock: wall, loss: 0.02, seed: 3}
    - {at: reader, burst: {p_good_bad: 0.01, p_bad_good: 0.5, loss_good: 0.001, loss_bad: 0.9}}
)",
                                        "x.yaml", "link_faults", true);
  ASSERT_EQ(set.specs.size(), 3u);
  const LinkFaultSpec* p = set.find("stride/locomotion_plan", bus::FaultSide::kReader, "wbc");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(set.find("stride/locomotion_plan", bus::FaultSide::kReader, "viewer"), nullptr);
  EXPECT_EQ(p->clock, bus::FaultClock::kSim);
  EXPECT_EQ(p->delay_ns, 20 * kMs);
  EXPECT_EQ(p->jitter_ns, 2'500'000);
  EXPECT_DOUBLE_EQ(p->loss, 0.1);
  EXPECT_TRUE(p->burst.enabled);
  EXPECT_DOUBLE_EQ(p->burst.p_bad_good, 0.25);
  EXPECT_NEAR(p->burst.meanLoss(), 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(p->duplicate, 0.01);
  EXPECT_DOUBLE_EQ(p->reorder, 0.05);
  EXPECT_EQ(p->reorder_extra_ns, 15 * kMs);
  EXPECT_EQ(p->queue, 32u);
  EXPECT_EQ(p->seed, 7u);
  EXPECT_EQ(p->source, "x.yaml:6");
  const LinkFaultSpec* w = set.find("stride/robot_state", bus::FaultSide::kWriter, "plant");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->clock, bus::FaultClock::kWall);
  EXPECT_EQ(w->seed, 3u);
  const LinkFaultSpec* r = set.find("stride/robot_state", bus::FaultSide::kReader, "wbc");
  ASSERT_NE(r, nullptr);
  EXPECT_DOUBLE_EQ(r->burst.loss_bad, 0.9);
  EXPECT_NE(p->describe().find("delay 20 ms"), std::string::npos) << p->describe();
  std::string json;
  bus::appendJson(json, *p);
  EXPECT_NE(json.find("\"delay_ms\":20"), std::string::npos) << json;
}

TEST(FaultConfig, AutoClockFollowsTheRunMode) {
  const char* text = "stride/locomotion_plan: {delay_ms: 5}";
  EXPECT_EQ(bus::parseLinkFaults(text, "--faults", "", true).specs.at(0).clock,
            bus::FaultClock::kSim);
  EXPECT_EQ(bus::parseLinkFaults(text, "--faults", "", false).specs.at(0).clock,
            bus::FaultClock::kWall);
  EXPECT_TRUE(bus::scenarioIsLockstep("name: x", "s.yaml"));
  EXPECT_FALSE(bus::scenarioIsLockstep("mode: realtime", "s.yaml"));
  EXPECT_TRUE(bus::parseLinkFaults("mode: lockstep\n", "s.yaml", "link_faults", true).empty());
}

std::string errorOf(const std::string& text, const std::string& prefix = "") {
  try {
    (void)bus::parseLinkFaults(text, prefix.empty() ? "--faults" : "s.yaml", prefix, true);
  } catch (const bus::FaultConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(FaultConfig, ErrorsNameSourceLineKeyAndValue) {
  EXPECT_EQ(errorOf("stride/locomotion_plan: {loss: 1.5}"),
            "--faults:1: stride/locomotion_plan.loss = '1.5': expected a probability in [0, 1]");
  EXPECT_EQ(errorOf("mode: lockstep\nlink_faults:\n  stride/locomotion_plan:\n    at: both\n",
                    "link_faults"),
            "s.yaml:4: link_faults.stride/locomotion_plan.at = 'both': expected reader or writer");
  EXPECT_EQ(
      errorOf("stride/locomotion_plan: {delay_ms: -1}"),
      "--faults:1: stride/locomotion_plan.delay_ms = '-1': expected milliseconds in [0, 10000]");
  EXPECT_EQ(errorOf("stride/locomotion_plan: {delay_ms: soon}"),
            "--faults:1: stride/locomotion_plan.delay_ms = 'soon': expected a number");
  EXPECT_NE(errorOf("stride/plan: {loss: 0.1}").find("--faults:1: stride/plan: unknown topic"),
            std::string::npos);
  EXPECT_NE(errorOf("stride/locomotion_plan: {los: 0.1}")
                .find("stride/locomotion_plan.los: unknown key (allowed: at, burst"),
            std::string::npos);
  EXPECT_NE(errorOf("stride/locomotion_plan: {burst: {loss: 0.1, length: 4, p_bad_good: 0.2}}")
                .find("give either {loss, length}"),
            std::string::npos);
  EXPECT_EQ(errorOf("stride/locomotion_plan: {burst: {loss: 0.1, length: 0.5}}"),
            "--faults:1: stride/locomotion_plan.burst.length = '0.5': expected a mean burst length "
            ">= 1 (samples)");
  EXPECT_NE(errorOf("stride/locomotion_plan: {burst: {loss: 0.9, length: 1}}").find("too high"),
            std::string::npos);
  EXPECT_EQ(errorOf("stride/locomotion_plan: {queue: 0}"),
            "--faults:1: stride/locomotion_plan.queue = '0': expected an integer in [1, 4096]");
  EXPECT_EQ(errorOf("stride/locomotion_plan: {reorder: {extra_ms: 4}}"),
            "--faults:1: stride/locomotion_plan.reorder: needs probability");
  EXPECT_EQ(errorOf("stride/locomotion_plan: {delay_ms: 1}\nstride/robot_state: {clock: fast}"),
            "--faults:2: stride/robot_state.clock = 'fast': expected auto, sim or wall");
  EXPECT_NE(errorOf("stride/locomotion_plan: {delay_ms: [1}").find("--faults:1: not valid YAML"),
            std::string::npos);
  EXPECT_NE(errorOf("- 1\n- 2").find("expected a mapping of topic names"), std::string::npos);
  EXPECT_NE(errorOf("stride/locomotion_plan: [{at: reader}, {at: reader}]").find("two specs"),
            std::string::npos);
}

// loadLinkFaults: the scenario file's section and mode, then --faults on top (replacing the same
// topic/side/service), else $STRIDE_LINK_FAULTS.
TEST(FaultConfig, LoadFromScenarioAndLaunchLine) {
  const std::string path = testing::TempDir() + "faults_scenario.yaml";
  {
    std::ofstream f(path);
    f << "name: t\nmode: realtime\nlink_faults:\n  stride/locomotion_plan: {delay_ms: 20, loss: "
         "0.1}\n"
         "  stride/robot_state: {loss: 0.01}\n";
  }
  const std::string arg = "--scenario=" + path;
  {
    const char* argv[] = {"svc", arg.c_str(), "--faults", "stride/locomotion_plan: {delay_ms: 40}"};
    const auto set = bus::loadLinkFaults(4, argv);
    ASSERT_EQ(set.specs.size(), 2u);
    const auto* p = set.find("stride/locomotion_plan", bus::FaultSide::kReader, "wbc");
    ASSERT_NE(p, nullptr);
    EXPECT_EQ(p->delay_ns, 40 * kMs);
    EXPECT_DOUBLE_EQ(p->loss, 0.0);               // replaced whole
    EXPECT_EQ(p->clock, bus::FaultClock::kWall);  // the scenario runs in realtime
  }
  {
    const char* argv[] = {"svc", arg.c_str(), "--mode", "lockstep"};
    ::setenv("STRIDE_LINK_FAULTS", "stride/robot_state: {loss: 0.5}\nseed: 4", 1);
    const auto set = bus::loadLinkFaults(4, argv);
    ::unsetenv("STRIDE_LINK_FAULTS");
    const auto* s = set.find("stride/robot_state", bus::FaultSide::kReader, "x");
    ASSERT_NE(s, nullptr);
    EXPECT_DOUBLE_EQ(s->loss, 0.5);
    EXPECT_EQ(s->seed, 4u);
    EXPECT_EQ(s->clock, bus::FaultClock::kSim);
    EXPECT_EQ(s->source, "$STRIDE_LINK_FAULTS:1");
  }
  {
    const char* argv[] = {"svc", "--scenario", "/nonexistent/s.yaml"};
    EXPECT_THROW((void)bus::loadLinkFaults(3, argv), bus::FaultConfigError);
  }
  {
    const char* argv[] = {"svc", arg.c_str(), "--faults", "stride/robot_state: {loss: 2}"};
    try {
      (void)bus::loadLinkFaults(4, argv);
      ADD_FAILURE() << "no error";
    } catch (const bus::FaultConfigError& e) {
      EXPECT_STREQ(e.what(),
                   "--faults:1: stride/robot_state.loss = '2': expected a probability in [0, 1]");
    }
  }
}

TEST(FaultConfig, ReportJson) {
  LinkFaultSpec s = spec(3);
  s.delay_ns = 5 * kMs;
  bus::FaultCounters c;
  c.offered = 10;
  c.delivered = 9;
  c.dropped_loss = 1;
  c.delay_total_ns = 45 * kMs;
  const std::string j = bus::faultReportJson("wbc", {{&s, c}});
  EXPECT_NE(j.find("\"service\":\"wbc\""), std::string::npos) << j;
  EXPECT_NE(j.find("\"delay_mean_ms\":5"), std::string::npos) << j;
  const std::string dir = testing::TempDir();
  const std::string path = bus::writeFaultReport("wbc", {{&s, c}}, dir);
  ASSERT_FALSE(path.empty());
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, j);
}

}  // namespace
