// The task-space QP (tests/data/qp_tsc_double_support.json) on the dense active-set path, cold and
// warm, next to the interior point's figures in bench_qp.cpp (same binary, same counters:
// median_us / p99_us of the wall time per solve, cpu_median_us / cpu_p99_us of the thread CPU
// time).
//
//   build/bin/bench_qp --benchmark_filter=ActiveSet --benchmark_min_time=2
#include <benchmark/benchmark.h>
#include <time.h>

#include <algorithm>
#include <string>
#include <vector>

#include "stride/qp/qp.hpp"

namespace {

using namespace stride::qp;

const DenseQpProblem& tscProblem() {
  static const DenseQpProblem p = toDense(
      readProblemFile(std::string(STRIDE_SOURCE_DIR) + "/tests/data/qp_tsc_double_support.json")
          .problem);
  return p;
}

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double percentile(std::vector<double>& v, std::size_t num) {
  std::sort(v.begin(), v.end());
  return 1e6 * v[std::min(v.size() - 1, v.size() * num / 100)];
}

// Solves the problem each iteration; with `perturb`, the linear term alternates by ±0.1 % from
// solve to solve, as the task references move from one 1 kHz tick to the next.
void runActiveSet(benchmark::State& state, bool warm, bool check_convexity, bool perturb) {
  DenseQpProblem p = tscProblem();
  const Eigen::VectorXd q0 = p.q;
  ActiveSetQpSolver solver(p.dimensions());
  solver.settings().check_convexity = check_convexity;
  solver.settings().warm_start = warm;
  (void)solver.solve(p);
  std::vector<double> wall, cpu;
  wall.reserve(1 << 16);
  cpu.reserve(1 << 16);
  int tick = 0;
  for (auto _ : state) {
    if (perturb) p.q = q0 * (1.0 + 1e-3 * ((tick++ % 2) ? 1.0 : -1.0));
    const double c0 = threadCpuSeconds();
    const QpStatus status = solver.solve(p);
    cpu.push_back(threadCpuSeconds() - c0);
    benchmark::DoNotOptimize(status);
    wall.push_back(solver.result().solve_time_s);
  }
  const QpResult& r = solver.result();
  state.counters["median_us"] = percentile(wall, 50);
  state.counters["p99_us"] = percentile(wall, 99);
  state.counters["cpu_median_us"] = percentile(cpu, 50);
  state.counters["cpu_p99_us"] = percentile(cpu, 99);
  state.counters["changes"] = r.iterations;
  state.counters["active"] = r.active_constraints;
  state.counters["fallbacks"] = static_cast<double>(solver.fallbacks());
  if (r.status != QpStatus::kSolved || r.algorithm != QpAlgorithm::kActiveSet)
    state.SkipWithError(("not solved by the active set: " + solver.lastFallbackReason()).c_str());
}

void BM_TscActiveSet(benchmark::State& state) {
  runActiveSet(state, false, state.range(0) != 0, false);
}
BENCHMARK(BM_TscActiveSet)
    ->Arg(1)
    ->Arg(0)
    ->ArgName("check_convexity")
    ->Unit(benchmark::kMicrosecond);

void BM_TscActiveSetTicks(benchmark::State& state) {
  runActiveSet(state, state.range(0) != 0, false, true);
}
BENCHMARK(BM_TscActiveSetTicks)->Arg(0)->Arg(1)->ArgName("warm")->Unit(benchmark::kMicrosecond);

}  // namespace
