// Solve times of the two committed benchmark problems (tests/data/qp_*.json), read from the files.
// Each benchmark also reports the median and the 99th percentile of the per-solve wall time
// (QpResult::solve_time_s, validation included) as counters median_us and p99_us, and
// of the thread CPU time per solve as cpu_median_us and cpu_p99_us.
//
//   build/bin/bench_qp --benchmark_min_time=2
//   build/bin/bench_qp --benchmark_filter=ActiveSet   (the task-space QP on the dense active set)
#include <benchmark/benchmark.h>
#include <stdlib.h>
#include <time.h>

#include <algorithm>
#include <string>
#include <vector>

#include "stride/qp/qp.hpp"

namespace {

using namespace stride::qp;

const ProblemFile& mpcFile() {
  static const ProblemFile f =
      readProblemFile(std::string(STRIDE_SOURCE_DIR) + "/tests/data/qp_mpc_midstance.json");
  return f;
}
const ProblemFile& plannerFile() {
  static const ProblemFile f =
      readProblemFile(std::string(STRIDE_SOURCE_DIR) + "/tests/data/qp_mpc_from_planner.json");
  return f;
}
const ProblemFile& tscFile() {
  static const ProblemFile f =
      readProblemFile(std::string(STRIDE_SOURCE_DIR) + "/tests/data/qp_tsc_double_support.json");
  return f;
}

// CPU time of this thread: unlike wall time it does not count the time the thread was preempted,
// so its percentiles show the solver's own tail on a shared machine
double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void report(benchmark::State& state, std::vector<double>& times, const QpResult& r,
            std::vector<double>* cpu_times = nullptr) {
  std::sort(times.begin(), times.end());
  if (times.empty()) return;
  const auto pct = [](const std::vector<double>& v, std::size_t num) {
    return 1e6 * v[std::min(v.size() - 1, v.size() * num / 100)];
  };
  state.counters["median_us"] = 1e6 * times[times.size() / 2];
  state.counters["p99_us"] = pct(times, 99);
  if (cpu_times != nullptr && !cpu_times->empty()) {
    std::sort(cpu_times->begin(), cpu_times->end());
    state.counters["cpu_median_us"] = pct(*cpu_times, 50);
    state.counters["cpu_p99_us"] = pct(*cpu_times, 99);
  }
  state.counters["iterations"] = r.iterations;
  if (r.status != QpStatus::kSolved) state.SkipWithError(std::string(toString(r.status)).c_str());
}

template <class Solver, class Problem>
void run(benchmark::State& state, Solver& solver, const Problem& problem) {
  std::vector<double> times, cpu;
  times.reserve(1 << 16);
  cpu.reserve(1 << 16);
  for (auto _ : state) {
    const double c0 = threadCpuSeconds();
    const QpStatus status = solver.solve(problem);
    cpu.push_back(threadCpuSeconds() - c0);
    benchmark::DoNotOptimize(status);
    times.push_back(solver.result().solve_time_s);
  }
  report(state, times, solver.result(), &cpu);
}

// The problem re-solved tick after tick with the linear term alternating by ±0.1 %, as the task
// references move from one 1 kHz tick to the next; with `warm`, each solve starts from the
// previous one (after one untimed solve).
template <class Solver, class Problem>
void runTicks(benchmark::State& state, Solver& solver, const Problem& original, bool warm) {
  Problem p = original;
  const Eigen::VectorXd q0 = p.q;
  solver.settings().check_convexity = false;
  (void)solver.solve(p);
  solver.settings().warm_start = warm;
  std::vector<double> times, cpu;
  times.reserve(1 << 16);
  cpu.reserve(1 << 16);
  int tick = 0;
  for (auto _ : state) {
    p.q = q0 * (1.0 + 1e-3 * ((tick++ % 2) ? 1.0 : -1.0));
    const double c0 = threadCpuSeconds();
    const QpStatus status = solver.solve(p);
    cpu.push_back(threadCpuSeconds() - c0);
    benchmark::DoNotOptimize(status);
    times.push_back(solver.result().solve_time_s);
  }
  report(state, times, solver.result(), &cpu);
}

// the MPC QP on the structure-exploiting path (cold start every solve, as the MPC runs it)
void BM_MpcSparse(benchmark::State& state) {
  SparseQpSolver solver(mpcFile().problem);
  run(state, solver, mpcFile().problem);
}
BENCHMARK(BM_MpcSparse)->Unit(benchmark::kMicrosecond);

// the two MPC QPs (0: qp_mpc_midstance, 1: qp_mpc_from_planner) with the KKT matrix in either
// order of the sparse LDLᵀ (0: AMD, 1: stage-wise), chosen through STRIDE_QP_KKT_ORDER at setup;
// nnz(L) and the flops per factorization are printed at setup with STRIDE_QP_TRACE=1
void BM_MpcSparseOrdering(benchmark::State& state) {
  const SparseQpProblem& problem = (state.range(0) == 0 ? mpcFile() : plannerFile()).problem;
  setenv("STRIDE_QP_KKT_ORDER", state.range(1) == 0 ? "amd" : "stagewise", 1);
  SparseQpSolver solver(problem);
  unsetenv("STRIDE_QP_KKT_ORDER");
  solver.settings().check_convexity = false;
  run(state, solver, problem);
}
BENCHMARK(BM_MpcSparseOrdering)
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->ArgNames({"planner_problem", "stagewise"})
    ->Unit(benchmark::kMicrosecond);

// the MPC's stage structure: z = [u_0, x_1, …, u_13, x_14, δc_1, δc_2]
StageStructure mpcStructure() {
  StageStructure s;
  s.nx = 15;
  s.nu = 6;
  s.np = 6;
  for (int k = 0; k < 14; ++k) {
    s.u_start.push_back(21 * k);
    s.x_start.push_back(21 * k + 6);
  }
  s.p_start = 14 * 21;
  return s;
}

// the two MPC QPs (0: qp_mpc_midstance, 1: qp_mpc_from_planner) with the Newton systems solved by
// the Riccati recursion over the stages (SparseQpSolver::setStageStructure), against
// BM_MpcSparseOrdering (the sparse LDLᵀ) as the baseline
void BM_MpcRiccati(benchmark::State& state) {
  const SparseQpProblem& problem = (state.range(0) == 0 ? mpcFile() : plannerFile()).problem;
  SparseQpSolver solver(problem);
  if (!solver.setStageStructure(mpcStructure()).empty()) state.SkipWithError("no stage structure");
  solver.settings().check_convexity = false;
  run(state, solver, problem);
}
BENCHMARK(BM_MpcRiccati)->Arg(0)->Arg(1)->ArgName("planner_problem")->Unit(benchmark::kMicrosecond);

// baseline: the same MPC QP on the dense Schur-complement path
void BM_MpcDense(benchmark::State& state) {
  const DenseQpProblem p = toDense(mpcFile().problem);
  DenseQpSolver solver(p.dimensions());
  solver.settings().dense_factorization = DenseFactorization::kSchurCholesky;
  run(state, solver, p);
}
BENCHMARK(BM_MpcDense)->Unit(benchmark::kMicrosecond);

// the task-space QP through DenseQpSolver, cold start, with and without the convexity check:
// the default route (kAuto picks the sparse LDLᵀ for this problem) and the Schur-complement
// baseline
void BM_TscDense(benchmark::State& state) {
  const DenseQpProblem p = toDense(tscFile().problem);
  DenseQpSolver solver(p.dimensions());
  solver.settings().check_convexity = state.range(0) != 0;
  run(state, solver, p);
}
BENCHMARK(BM_TscDense)->Arg(1)->Arg(0)->ArgName("check_convexity")->Unit(benchmark::kMicrosecond);
void BM_TscDenseSchur(benchmark::State& state) {
  const DenseQpProblem p = toDense(tscFile().problem);
  DenseQpSolver solver(p.dimensions());
  solver.settings().dense_factorization = DenseFactorization::kSchurCholesky;
  solver.settings().check_convexity = false;
  run(state, solver, p);
}
BENCHMARK(BM_TscDenseSchur)->Unit(benchmark::kMicrosecond);

// the task-space QP warm-started from the previous tick's answer
void BM_TscDenseWarm(benchmark::State& state) {
  const DenseQpProblem p = toDense(tscFile().problem);
  DenseQpSolver solver(p.dimensions());
  runTicks(state, solver, p, true);
}
BENCHMARK(BM_TscDenseWarm)->Unit(benchmark::kMicrosecond);

// the task-space QP on the sparse path (its KKT matrix is sparse: J_c, S_a, the cone rows)
void BM_TscSparse(benchmark::State& state) {
  SparseQpSolver solver(tscFile().problem);
  solver.settings().check_convexity = state.range(0) != 0;
  run(state, solver, tscFile().problem);
}
BENCHMARK(BM_TscSparse)->Arg(1)->Arg(0)->ArgName("check_convexity")->Unit(benchmark::kMicrosecond);

// warm-started ticks on the sparse path
template <class Problem>
void runWarmSparse(benchmark::State& state, const Problem& problem) {
  SparseQpSolver solver(problem);
  runTicks(state, solver, problem, true);
}
void BM_TscSparseWarm(benchmark::State& state) { runWarmSparse(state, tscFile().problem); }
BENCHMARK(BM_TscSparseWarm)->Unit(benchmark::kMicrosecond);
void BM_MpcSparseWarm(benchmark::State& state) { runWarmSparse(state, mpcFile().problem); }
BENCHMARK(BM_MpcSparseWarm)->Unit(benchmark::kMicrosecond);

// The task-space QP on the dense active set (the WBC's solver). The iterations counter is the
// number of active-set changes; a solve handed to the interior point fails the benchmark.
void reportActiveSet(benchmark::State& state, const ActiveSetQpSolver& solver) {
  state.counters["active"] = solver.result().active_constraints;
  state.counters["fallbacks"] = static_cast<double>(solver.fallbacks());
  if (solver.result().algorithm != QpAlgorithm::kActiveSet)
    state.SkipWithError(("handed to the interior point: " + solver.lastFallbackReason()).c_str());
}
// cold, with and without the P ⪰ 0 check
void BM_TscActiveSet(benchmark::State& state) {
  const DenseQpProblem p = toDense(tscFile().problem);
  ActiveSetQpSolver solver(p.dimensions());
  solver.settings().check_convexity = state.range(0) != 0;
  run(state, solver, p);
  reportActiveSet(state, solver);
}
BENCHMARK(BM_TscActiveSet)
    ->Arg(1)
    ->Arg(0)
    ->ArgName("check_convexity")
    ->Unit(benchmark::kMicrosecond);
// tick to tick, cold and warm (the previous active set tried first)
void BM_TscActiveSetTicks(benchmark::State& state) {
  const DenseQpProblem p = toDense(tscFile().problem);
  ActiveSetQpSolver solver(p.dimensions());
  runTicks(state, solver, p, state.range(0) != 0);
  reportActiveSet(state, solver);
}
BENCHMARK(BM_TscActiveSetTicks)->Arg(0)->Arg(1)->ArgName("warm")->Unit(benchmark::kMicrosecond);

}  // namespace
