// One full MPC iteration (references, linearization, QP assembly, solve, plan extraction) on a
// mid-stance walking state with one touchdown in the horizon, on stride's robot model.
// Reports the median and p99 of the per-iteration wall time as counters (target: ≤ 1 ms median,
// ≤ 2 ms p99). The warm-started variant and the sparse-LDLᵀ QP path (qp_solver: sparse_ldl) are
// kept as the baselines the default (Riccati path, cold start) is measured against. The walking
// benchmarks replay 601 consecutive MPC ticks of a closed-loop walk (walking_sequence.hpp),
// touchdown ticks included, and report the median, p99 and worst QP solve.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "stride/model/model.hpp"
#include "stride/mpc/examples.hpp"
#include "stride/mpc/mpc.hpp"
#include "stride/mpc/warm_start.hpp"
#include "walking_sequence.hpp"

namespace {

using namespace stride::mpc;

const MpcModel& robotModel() {
  static const MpcModel model = [] {
    const auto robot = stride::model::loadRobotModel(stride::model::defaultModelPath());
    return makeMpcModel(robot);
  }();
  return model;
}

// per-thread CPU time: unlike wall time it does not count the time the shared machine spends on
// other processes, so both are reported
double threadCpuMicroseconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

void reportPercentiles(benchmark::State& state, std::vector<double>& us, const char* prefix,
                       const char* unit = "_us") {
  if (us.empty()) return;
  std::sort(us.begin(), us.end());
  const std::string p(prefix);
  state.counters[p + "median" + unit] = us[us.size() / 2];
  state.counters[p + "p99" + unit] = us[std::min(us.size() - 1, us.size() * 99 / 100)];
}

void runIterations(benchmark::State& state, MpcSettings settings) {
  const MpcModel& model = robotModel();
  MpcWorkspace ws(settings, model);
  MpcPlan plan;
  MpcInput in = midStanceInput(model);
  std::vector<double> us, cpu_us;
  us.reserve(100000);
  cpu_us.reserve(100000);
  int not_solved = 0;
  long long iterations = 0;
  for (auto _ : state) {
    const double c0 = threadCpuMicroseconds();
    const auto t0 = std::chrono::steady_clock::now();
    const MpcStatus st = runMpc(settings, model, in, ws, plan);
    const auto t1 = std::chrono::steady_clock::now();
    cpu_us.push_back(threadCpuMicroseconds() - c0);
    benchmark::DoNotOptimize(plan.u[0]);
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    if (st != MpcStatus::kSolved) ++not_solved;
    iterations += plan.iterations;
  }
  reportPercentiles(state, us, "wall_");
  reportPercentiles(state, cpu_us, "cpu_");
  state.counters["qp_iterations"] =
      static_cast<double>(iterations) / static_cast<double>(us.size());
  state.counters["not_solved"] = not_solved;
}

// the configuration the planner runs with (cold-started interior point)
void BM_MpcIteration_MidStance(benchmark::State& state) { runIterations(state, MpcSettings{}); }
BENCHMARK(BM_MpcIteration_MidStance)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

// baseline: the same with the QP's Newton systems on the sparse LDLᵀ (the earlier default)
void BM_MpcIteration_MidStance_SparseLdl(benchmark::State& state) {
  MpcSettings s;
  s.qp_solver = QpSolverKind::kSparseLdl;
  runIterations(state, s);
}
BENCHMARK(BM_MpcIteration_MidStance_SparseLdl)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

// The recorded walking QPs (601 ticks, 31 touchdowns) solved in sequence, as the MPC solves them
// (cold start), on the Riccati path (arg 0) or the sparse LDLᵀ (arg 1); one benchmark iteration is
// one QP. Reports the median, p99 and worst QP solve time over the whole run, thread CPU and wall.
void BM_MpcWalkingSequence(benchmark::State& state) {
  const MpcModel& model = robotModel();
  const stride::mpc::bench::WalkingSequence& seq = stride::mpc::bench::walkingSequence(model);
  MpcSettings s;
  s.qp_solver = state.range(0) == 0 ? QpSolverKind::kRiccati : QpSolverKind::kSparseLdl;
  MpcWorkspace ws(s, model);
  std::vector<double> us, cpu_us;
  us.reserve(100000);
  cpu_us.reserve(100000);
  std::size_t tick = 0;
  int not_solved = 0;
  long long iterations = 0;
  for (auto _ : state) {
    const stride::qp::SparseQpProblem& qp = seq.ticks[tick].qp;
    tick = (tick + 1) % seq.ticks.size();
    const double c0 = threadCpuMicroseconds();
    const auto t0 = std::chrono::steady_clock::now();
    const stride::qp::QpStatus st = ws.solver.solve(qp);
    const auto t1 = std::chrono::steady_clock::now();
    cpu_us.push_back(threadCpuMicroseconds() - c0);
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    if (st != stride::qp::QpStatus::kSolved) ++not_solved;
    iterations += ws.solver.result().iterations;
  }
  reportPercentiles(state, us, "wall_");
  reportPercentiles(state, cpu_us, "cpu_");
  if (!cpu_us.empty()) state.counters["cpu_worst_us"] = cpu_us.back();
  state.counters["qp_iterations"] =
      static_cast<double>(iterations) / static_cast<double>(us.size());
  state.counters["not_solved"] = not_solved;
}
BENCHMARK(BM_MpcWalkingSequence)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("sparse_ldl")
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(2.0);

// The same walking QPs on the Riccati path, warm-started: arg 0 from the previous answer as it is
// (the solver's own warm start), arg 1 from the previous answer moved onto the new stages
// (shiftPreviousSolution: half a knot per tick, the footsteps moved down after a touchdown); arg 2
// cold, for the iteration counts. The replay wraps around; the first tick of each pass starts
// cold. Also reports the iterations (median, p99, worst) and their mean on the touchdown ticks.
void BM_MpcWalkingSequenceWarm(benchmark::State& state) {
  const MpcModel& model = robotModel();
  const stride::mpc::bench::WalkingSequence& seq = stride::mpc::bench::walkingSequence(model);
  const bool shifted = state.range(0) == 1;
  const bool cold = state.range(0) == 2;
  MpcSettings s;
  s.warm_start = !cold;
  MpcWorkspace ws(s, model);
  WarmPoint warm;
  resizeWarmPoint(ws.layout, warm);
  std::vector<double> us, cpu_us, iters;
  us.reserve(100000);
  cpu_us.reserve(100000);
  iters.reserve(100000);
  std::size_t tick = 0;
  int not_solved = 0;
  double touchdown_iterations = 0.0;
  int touchdown_ticks = 0;
  bool previous_solved = false;
  const bool dump = std::getenv("STRIDE_BENCH_DUMP") != nullptr;
  for (auto _ : state) {
    const stride::mpc::bench::WalkingTick& wt = seq.ticks[tick];
    const double c0 = threadCpuMicroseconds();
    const auto t0 = std::chrono::steady_clock::now();
    ws.solver.settings().warm_start = !cold && tick != 0 && previous_solved;
    if (shifted && ws.solver.settings().warm_start) {
      const double dt = wt.input.time - seq.ticks[tick - 1].input.time;
      shiftPreviousSolution(ws.layout, ws.solver.result(), dt / s.T_s, wt.after_touchdown, warm);
      ws.solver.setWarmStart(warm.x, warm.y_eq, warm.z_ineq);
    }
    const stride::qp::QpStatus st = ws.solver.solve(wt.qp);
    const auto t1 = std::chrono::steady_clock::now();
    cpu_us.push_back(threadCpuMicroseconds() - c0);
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    previous_solved = st == stride::qp::QpStatus::kSolved;
    if (!previous_solved) ++not_solved;
    const int it = ws.solver.result().iterations;
    // STRIDE_BENCH_DUMP=1: one line per tick of the first pass (the figures in docs/benchmarks.md)
    if (dump && iters.size() <= seq.ticks.size())
      std::fprintf(stderr, "tick %zu t %.3f touchdown %d iterations %d\n", tick, wt.input.time,
                   wt.after_touchdown ? 1 : 0, it);
    iters.push_back(it);
    if (wt.after_touchdown) {
      touchdown_iterations += it;
      ++touchdown_ticks;
    }
    tick = (tick + 1) % seq.ticks.size();
  }
  reportPercentiles(state, us, "wall_");
  reportPercentiles(state, cpu_us, "cpu_");
  if (!cpu_us.empty()) state.counters["cpu_worst_us"] = cpu_us.back();
  double total = 0.0;
  for (const double i : iters) total += i;
  state.counters["qp_iterations"] =
      total / static_cast<double>(std::max<std::size_t>(1, iters.size()));
  reportPercentiles(state, iters, "iterations_", "");
  if (!iters.empty()) state.counters["iterations_worst"] = iters.back();
  state.counters["touchdown_iterations"] = touchdown_iterations / std::max(1, touchdown_ticks);
  state.counters["not_solved"] = not_solved;
}
BENCHMARK(BM_MpcWalkingSequenceWarm)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("shifted")
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(2.0);

// The MPC iteration itself (runMpc: references, linearization, assembly, solve, plan) over the
// recorded walking inputs, with warm_start off (arg 0, the cold start) or on (arg 1: the policy of
// runMpc, the previous answer moved onto the new stages and a cold start on the tick after a
// touchdown). Percentiles of the iteration's time and of the QP iterations over the run.
void BM_MpcWalkingIterations(benchmark::State& state) {
  const MpcModel& model = robotModel();
  const stride::mpc::bench::WalkingSequence& seq = stride::mpc::bench::walkingSequence(model);
  MpcSettings s;
  s.warm_start = state.range(0) == 1;
  MpcWorkspace ws(s, model);
  MpcPlan plan;
  std::vector<double> us, cpu_us, iters;
  us.reserve(100000);
  cpu_us.reserve(100000);
  iters.reserve(100000);
  std::size_t tick = 0;
  int not_solved = 0;
  for (auto _ : state) {
    if (tick == 0) ws = MpcWorkspace(s, model);  // each pass starts afresh (time starts again)
    const stride::mpc::bench::WalkingTick& wt = seq.ticks[tick];
    const double c0 = threadCpuMicroseconds();
    const auto t0 = std::chrono::steady_clock::now();
    const MpcStatus st = runMpc(s, model, wt.input, ws, plan);
    const auto t1 = std::chrono::steady_clock::now();
    cpu_us.push_back(threadCpuMicroseconds() - c0);
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    if (st != MpcStatus::kSolved) ++not_solved;
    iters.push_back(plan.iterations);
    tick = (tick + 1) % seq.ticks.size();
  }
  reportPercentiles(state, us, "wall_");
  reportPercentiles(state, cpu_us, "cpu_");
  if (!cpu_us.empty()) state.counters["cpu_worst_us"] = cpu_us.back();
  double total = 0.0;
  for (const double i : iters) total += i;
  state.counters["qp_iterations"] =
      total / static_cast<double>(std::max<std::size_t>(1, iters.size()));
  reportPercentiles(state, iters, "iterations_", "");
  if (!iters.empty()) state.counters["iterations_worst"] = iters.back();
  state.counters["not_solved"] = not_solved;
}
BENCHMARK(BM_MpcWalkingIterations)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("warm_start")
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(2.0);

// baseline: warm start from the previous solution (same input every time, i.e. the best case)
void BM_MpcIteration_MidStance_WarmStart(benchmark::State& state) {
  MpcSettings s;
  s.warm_start = true;
  runIterations(state, s);
}
BENCHMARK(BM_MpcIteration_MidStance_WarmStart)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

// the parts: references + linearization + assembly without the solve
void BM_MpcAssembleOnly(benchmark::State& state) {
  const MpcModel& model = robotModel();
  const MpcSettings s;
  MpcWorkspace ws(s, model);
  const MpcInput in = midStanceInput(model);
  for (auto _ : state) {
    assembleMpcQp(s, model, in, ws);
    benchmark::DoNotOptimize(ws.qp.b.data());
  }
}
BENCHMARK(BM_MpcAssembleOnly)->Unit(benchmark::kMicrosecond);

void BM_MpcLinearizeOnly(benchmark::State& state) {
  const MpcModel& model = robotModel();
  const MpcInput in = midStanceInput(model);
  LinearDynamics lin;
  for (auto _ : state) {
    linearizeDiscrete(model, in.x, in.u_applied, 0.04, lin);
    benchmark::DoNotOptimize(lin.A.data());
  }
}
BENCHMARK(BM_MpcLinearizeOnly)->Unit(benchmark::kMicrosecond);

}  // namespace
