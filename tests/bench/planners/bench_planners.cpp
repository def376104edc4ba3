// One planning cycle of each baseline on the states of its own LIP closed loop (walking at
// 0.4 m/s; the states of 4 s of walking are recorded once and replayed in turn, so every phase of
// the stance is measured). Per-cycle wall time and the thread's CPU time, median and p99.
//   build/bin/bench_planners
#include <benchmark/benchmark.h>

#include <algorithm>
#include <ctime>
#include <string>
#include <vector>

#include "stride/hlip/hlip.hpp"
#include "stride/planners/lip_simulator.hpp"
#include "stride/wmg/wmg.hpp"

namespace {

using namespace stride;

double threadCpuMicroseconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

double wallMicroseconds() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

// forwards to a planner and keeps the states it was asked to plan from
class Recorder final : public planners::LipPlanner {
 public:
  explicit Recorder(planners::LipPlanner& p) : p_(p) {}
  std::string_view name() const override { return p_.name(); }
  double stanceDuration() const override { return p_.stanceDuration(); }
  bool plan(const planners::LipState& x, const planners::VelocityCommand& c,
            planners::LipPlan& out) override {
    states.push_back(x);
    return p_.plan(x, c, out);
  }
  void reset() override { p_.reset(); }
  std::vector<planners::LipState> states;

 private:
  planners::LipPlanner& p_;
};

void runPlanner(benchmark::State& state, planners::LipPlanner& planner) {
  Recorder rec(planner);
  planners::LipScenario sc;
  sc.duration = 4.0;
  sc.command = {0.4, 0.0, 0.0};
  sc.passive_ankle = planner.name() == "hlip";
  (void)planners::runLipClosedLoop(rec, planners::LipModel{}, sc);
  const planners::VelocityCommand cmd{0.4, 0.0, 0.0};
  planners::LipPlan plan;
  std::vector<double> wall, cpu;
  std::size_t i = 0, failed = 0;
  for (auto _ : state) {
    const planners::LipState& x = rec.states[i++ % rec.states.size()];
    const double w0 = wallMicroseconds(), c0 = threadCpuMicroseconds();
    if (!planner.plan(x, cmd, plan)) ++failed;
    cpu.push_back(threadCpuMicroseconds() - c0);
    wall.push_back(wallMicroseconds() - w0);
    benchmark::DoNotOptimize(plan);
  }
  const auto pct = [](std::vector<double>& v, double q) {
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
  };
  state.counters["cpu_median_us"] = pct(cpu, 0.5);
  state.counters["cpu_p99_us"] = pct(cpu, 0.99);
  state.counters["wall_median_us"] = pct(wall, 0.5);
  state.counters["wall_p99_us"] = pct(wall, 0.99);
  state.counters["failed"] = static_cast<double>(failed);
}

void BM_WmgPlan(benchmark::State& state) {
  wmg::WmgPlanner planner(wmg::WmgSettings{}, planners::LipModel{});
  runPlanner(state, planner);
}
BENCHMARK(BM_WmgPlan)->Unit(benchmark::kMicrosecond);

void BM_HlipPlan(benchmark::State& state) {
  hlip::HlipPlanner planner(hlip::HlipSettings{}, planners::LipModel{});
  runPlanner(state, planner);
}
BENCHMARK(BM_HlipPlan)->Unit(benchmark::kMicrosecond);

}  // namespace
