// The cost of the link-fault layer per LocomotionPlan (the largest message, 32 knots), with the
// queue at its default 64 slots: the model alone, a push and the release of one copy through the
// FaultQueue (the slot scan is linear), and a write + advance + take through FaultyWriter and
// FaultyReader on the in-process bus against the plain Writer/Reader as the baseline.
#include <benchmark/benchmark.h>

#include "stride/bus/faults.hpp"

namespace {

namespace bus = stride::bus;
namespace msg = stride::msg;
constexpr std::int64_t kMs = 1'000'000;

bus::LinkFaultSpec everyFault() {
  bus::LinkFaultSpec s;
  s.topic = "stride/locomotion_plan";
  s.delay_ns = 20 * kMs;
  s.jitter_ns = 2 * kMs;
  s.loss = 0.1;
  s.burst = {.enabled = true, .p_good_bad = 0.02, .p_bad_good = 0.25};
  s.duplicate = 0.01;
  s.reorder = 0.05;
  return s;
}

void BM_FaultModelDecide(benchmark::State& state) {
  bus::FaultModel m(everyFault());
  std::uint64_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(m.decide(++i));
}
BENCHMARK(BM_FaultModelDecide);

// one plan every 1 ms pushed and released 20 ms later: about 20 of the 64 slots held
void BM_FaultQueuePushPop(benchmark::State& state) {
  bus::FaultQueue<msg::LocomotionPlan> q(everyFault());
  msg::LocomotionPlan p{}, out;
  std::int64_t t = 0;
  for (auto _ : state) {
    t += kMs;
    p.header.sim_time_ns = t;
    q.push(p, static_cast<std::uint64_t>(t / kMs), t);
    while (q.pop(t, out)) benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_FaultQueuePushPop);

void BM_PlainInproc(benchmark::State& state) {
  auto part = bus::makeParticipant({.vendor = bus::Vendor::kInproc, .name = "b"});
  bus::Writer<msg::LocomotionPlan> w(*part, bus::topics::kLocomotionPlan);
  bus::Reader<msg::LocomotionPlan> r(*part, bus::topics::kLocomotionPlan);
  msg::LocomotionPlan p{}, out;
  for (auto _ : state) {
    (void)w.write(p);
    benchmark::DoNotOptimize(r.takeLatest(out));
  }
}
BENCHMARK(BM_PlainInproc);

void BM_FaultyReaderInproc(benchmark::State& state) {
  auto part = bus::makeParticipant({.vendor = bus::Vendor::kInproc, .name = "b"});
  const bus::LinkFaultSpec s = everyFault();
  bus::Writer<msg::LocomotionPlan> w(*part, bus::topics::kLocomotionPlan);
  bus::FaultyReader<msg::LocomotionPlan> r(*part, bus::topics::kLocomotionPlan, &s);
  msg::LocomotionPlan p{}, out;
  std::int64_t t = 0;
  for (auto _ : state) {
    t += kMs;
    p.header.sim_time_ns = t;
    (void)w.write(p);
    r.advance(t);
    benchmark::DoNotOptimize(r.takeLatest(out));
  }
}
BENCHMARK(BM_FaultyReaderInproc);

}  // namespace
