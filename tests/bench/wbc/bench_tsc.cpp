// The TSC tick: model update (computeAllTerms, foot and torso Jacobians, J̇v) plus QP build and
// solve, on the real MIT Humanoid model. Targets (issue 6): median ≤ 150 µs, p99 ≤ 400 µs.
//
//   build/bin/bench_wbc_tsc --benchmark_repetitions=1
//
// Each benchmark times every tick on its own and reports the median and the 99th percentile of the
// wall time (median_us, p99_us) and of the thread's CPU time (cpu_median_us, cpu_p99_us) as
// counters next to Google Benchmark's mean. On a loaded machine the wall-time tail is preemption.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <string>
#include <vector>

#include "perturbed_ticks.hpp"
#include "stride/model/model.hpp"
#include "stride/test_support/robot.hpp"
#include "stride/wbc/tsc.hpp"

namespace {

using namespace stride::wbc;
namespace model = stride::model;
using stride::test_support::robotModel;

double threadCpuUs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e6 + ts.tv_nsec * 1e-3;
}

void reportPercentiles(benchmark::State& state, std::vector<double>& samples_us,
                       const std::string& prefix = "") {
  if (samples_us.empty()) return;
  std::sort(samples_us.begin(), samples_us.end());
  const auto at = [&](double p) {
    return samples_us[std::min(samples_us.size() - 1,
                               static_cast<std::size_t>(p * (samples_us.size() - 1)))];
  };
  state.counters[prefix + "median_us"] = at(0.5);
  state.counters[prefix + "p99_us"] = at(0.99);
  state.counters[prefix + "max_us"] = samples_us.back();
}

// A slightly disturbed standing state (joint and base velocities), so that the velocity terms and
// the solver work as in the loop.
void standingState(Eigen::VectorXd& q, Eigen::VectorXd& v) {
  q = robotModel().nominalConfiguration();
  v = Eigen::VectorXd::Zero(robotModel().nv());
  for (int i = 0; i < v.size(); ++i) v(i) = 0.05 * std::sin(1.7 * i);
}

// The settings the service runs with (deploy/config/tsc.yaml: Table II, QP tolerance 1e-6).
TscSettings deployedSettings() {
  return loadTscSettings(std::string(STRIDE_SOURCE_DIR) + "/deploy/config/tsc.yaml");
}

// state.range(0): 0 = the deployed solver (the active set), 1 = the interior point
void tick(benchmark::State& state, ContactState contact) {
  TscSettings settings = deployedSettings();
  settings.safety.qp_dump_dir.clear();
  if (state.range(0) == 1) settings.qp_solver = TscSettings::QpSolver::kInteriorPoint;
  const TaskSpaceController tsc(robotModel(), settings);
  TscWorkspace ws(robotModel(), tsc.settings());
  Eigen::VectorXd q, v;
  standingState(q, v);
  if (!tsc.updateState(q, v, ws)) state.SkipWithError("bad state");
  const double height =
      ws.data.com.z() - 0.5 * (ws.X_WF[0].translation.z() + ws.X_WF[1].translation.z());
  TscReference ref = tsc.standingReference(ws, height);
  ref.contact = contact;
  const int sw = swingFoot(contact);
  if (sw >= 0) {
    const int stance = 1 - sw;
    ref.com_position.head<2>() = ws.X_WF[stance].translation.head<2>();
    ref.foot_wrench[stance] = ref.foot_wrench[0] + ref.foot_wrench[1];
    ref.swing.position = ws.X_WF[sw].translation + Eigen::Vector3d(0.02, 0, 0.04);
    ref.swing.velocity = Eigen::Vector3d(0.3, 0, 0.2);
  }
  std::vector<double> samples_us, cpu_us;
  samples_us.reserve(1 << 20);
  cpu_us.reserve(1 << 20);
  int failures = 0;
  for (auto _ : state) {
    const double c0 = threadCpuUs();
    const auto t0 = std::chrono::steady_clock::now();
    const bool ok = tsc.updateState(q, v, ws);
    const TscStatus status = tsc.solve(ref, ws);
    const auto t1 = std::chrono::steady_clock::now();
    const double c1 = threadCpuUs();
    benchmark::DoNotOptimize(ws.solution.tau.data());
    failures += (!ok || status != TscStatus::kSolved);
    if (samples_us.size() < samples_us.capacity()) {
      samples_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      cpu_us.push_back(c1 - c0);
    }
  }
  state.counters["qp_iterations"] = ws.solution.qp_iterations;
  state.counters["failures"] = failures;
  state.counters["qp_fallbacks"] = static_cast<double>(ws.qp_fallbacks);
  reportPercentiles(state, samples_us);
  reportPercentiles(state, cpu_us, "cpu_");  // thread CPU time: what the tick costs without
                                             // preemption by other processes
}

void BM_TscTickStanding(benchmark::State& state) { tick(state, ContactState::kDoubleSupport); }
void BM_TscTickSingleSupport(benchmark::State& state) { tick(state, ContactState::kLeftStance); }

// The QP alone over the 1000 perturbed ticks of perturbed_ticks.hpp (the sweep of
// TscSolvers.ActiveSetAnswersAThousandPerturbedTicks), so that the figure covers many active sets,
// not one. state.range(0): 0 = active set, 1 = interior point.
void BM_TscQpSweep(benchmark::State& state) {
  TscSettings settings = deployedSettings();
  settings.safety.qp_dump_dir.clear();
  if (state.range(0) == 1) settings.qp_solver = TscSettings::QpSolver::kInteriorPoint;
  const TaskSpaceController tsc(robotModel(), settings);
  TscWorkspace ws(robotModel(), tsc.settings());
  const std::vector<stride::wbc::testing::PerturbedTick> ticks =
      stride::wbc::testing::perturbedTicks(tsc, ws, robotModel(), 1000);
  std::vector<double> qp_us;
  qp_us.reserve(1 << 20);
  std::size_t k = 0;
  int failures = 0;
  long active = 0, solves = 0;
  for (auto _ : state) {
    const stride::wbc::testing::PerturbedTick& t = ticks[k++ % ticks.size()];
    (void)tsc.updateState(t.q, t.v, ws);
    failures += tsc.solve(t.ref, ws) != TscStatus::kSolved;
    active += ws.solution.qp_active_constraints;
    ++solves;
    if (qp_us.size() < qp_us.capacity()) qp_us.push_back(1e6 * ws.solution.qp_solve_time_s);
  }
  state.counters["failures"] = failures;
  state.counters["qp_fallbacks"] = static_cast<double>(ws.qp_fallbacks);
  state.counters["mean_active"] = solves > 0 ? static_cast<double>(active) / solves : 0.0;
  reportPercentiles(state, qp_us, "qp_");  // QpResult::solve_time_s: the solve alone
}
BENCHMARK(BM_TscQpSweep)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("interior_point")
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(2.0);

// The model update alone, for the split of the tick.
void BM_TscModelUpdate(benchmark::State& state) {
  const TaskSpaceController tsc(robotModel(), deployedSettings());
  TscWorkspace ws(robotModel(), tsc.settings());
  Eigen::VectorXd q, v;
  standingState(q, v);
  for (auto _ : state) benchmark::DoNotOptimize(tsc.updateState(q, v, ws));
}

BENCHMARK(BM_TscTickStanding)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("interior_point")
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(2.0);
BENCHMARK(BM_TscTickSingleSupport)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("interior_point")
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(2.0);
BENCHMARK(BM_TscModelUpdate)->Unit(benchmark::kMicrosecond);

}  // namespace
