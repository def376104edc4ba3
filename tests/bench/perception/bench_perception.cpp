// Perception benchmarks.
//   BM_EstimatorUpdate     one update as the service runs it per HeightScan: fuse the scan into
//                          the map, fit the four regions, fill the 32 x 32 grid (goal <= 1 ms)
//   BM_Fuse, BM_FitRegion/<model>, BM_FillGrid   its parts; the plane and cubic models next to
//                          the quadratic default
//   BM_NodeUpdate          PerceptionNode::onRobotState + onHeightScan: the above plus the message
//                          conversion, forward kinematics and the estimate message
//   BM_ScanToEstimate/<vendor>  across processes: this process writes RobotState and HeightScan,
//                          a stride-perception child process fuses and answers; time from the
//                          scan's write to the arrival of the TerrainEstimate whose scan_seq is
//                          that scan (manual time; domain 224 of the bench range)
// The scans are the plant's own HeightScanner along a walking path over the ±22° wave field.
//
//   build/bin/bench_perception --benchmark_min_time=1 --benchmark_repetitions=3
//       --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include "stride/bus/bus.hpp"
#include "stride/bus/test_domains.hpp"
#include "stride/perception/messages.hpp"
#include "stride/perception/node.hpp"
#include "stride/plant/node.hpp"
#include "walk_scan.hpp"  // services/perception/tools

extern char** environ;

namespace {

using namespace stride;
using namespace stride::perception;
using namespace stride::perception::walk;

plant::TerrainSpec wave22() {
  plant::TerrainSpec s;
  s.type = plant::TerrainType::kWaveField;
  s.wave = {0.0386, 0.6, 0.6, 5};
  s.x_min = -2.0;
  s.x_max = 6.0;
  s.y_min = -2.0;
  s.y_max = 2.0;
  return s;
}

// 3 m of walking: ~190 scans with their regions (stance sole, next foothold)
struct RecordedWalk {
  struct Frame {
    std::vector<ScanSample> samples;
    ScanView view;
    Eigen::Vector2d map_center;
    std::array<Region, kMaxRegions> regions;
    plant::HeightScanData raw;
    Eigen::VectorXd q;
  };
  std::vector<Frame> frames;
  RecordedWalk() {
    const plant::Terrain terrain(wave22());
    WalkSettings w;
    w.x_start = 0.0;
    w.x_end = 3.0;
    WalkingScanner scanner(robotModel(), terrain, w);
    while (scanner.advance()) {
      Frame f;
      const ScanView& v = scanner.scan();
      f.samples.assign(v.samples, v.samples + v.count);
      f.view = v;
      f.map_center = scanner.basePosition().head<2>() + Eigen::Vector2d(0.3, 0.0);
      const int st = scanner.stanceFoot(), sw = scanner.swingFoot();
      f.regions = {Region{st, RegionRole::kStance, RegionSource::kKinematics, scanner.soleXY(st)},
                   Region{sw, RegionRole::kStance, RegionSource::kKinematics, scanner.soleXY(sw)},
                   Region{sw, RegionRole::kLanding, RegionSource::kPlan, scanner.nextFoothold()},
                   Region{st, RegionRole::kLanding, RegionSource::kPlan,
                          scanner.foothold(scanner.step() + 2)}};
      f.raw = scanner.rawScan();
      f.raw.sim_time = 1e-9 * static_cast<double>(v.sim_time_ns);
      f.q = scanner.plant().state().q;
      frames.push_back(std::move(f));
    }
    for (Frame& f : frames) f.view.samples = f.samples.data();
  }
  static const RecordedWalk& get() {
    static const RecordedWalk walk;
    return walk;
  }
};

void BM_EstimatorUpdate(benchmark::State& state) {
  const RecordedWalk& walk = RecordedWalk::get();
  TerrainEstimator estimator{EstimatorSettings{}};
  std::array<RegionPlane, kMaxRegions> planes;
  auto grid = std::make_unique<HeightGrid>();
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& f = walk.frames[k];
    estimator.fuse(f.view, f.map_center);
    estimator.fitRegions(f.regions.data(), kMaxRegions, f.view.sim_time_ns, planes.data());
    estimator.fillGrid(*grid);
    benchmark::DoNotOptimize(planes);
    if (++k == walk.frames.size()) {
      k = 0;
      estimator.map().clear();
    }
  }
  state.counters["samples_per_scan"] = static_cast<double>(walk.frames[0].view.count);
}
BENCHMARK(BM_EstimatorUpdate)->Unit(benchmark::kMicrosecond);

void BM_Fuse(benchmark::State& state) {
  const RecordedWalk& walk = RecordedWalk::get();
  TerrainEstimator estimator{EstimatorSettings{}};
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& f = walk.frames[k];
    benchmark::DoNotOptimize(estimator.fuse(f.view, f.map_center));
    if (++k == walk.frames.size()) {
      k = 0;
      estimator.map().clear();
    }
  }
}
BENCHMARK(BM_Fuse)->Unit(benchmark::kMicrosecond);

// one region's fit on the map as it is after the whole walk, at each frame's landing foothold
void BM_FitRegion(benchmark::State& state) {
  const auto model = static_cast<FitModel>(state.range(0));
  const RecordedWalk& walk = RecordedWalk::get();
  TerrainEstimator estimator{EstimatorSettings{}};
  std::vector<Region> regions;
  for (const auto& f : walk.frames) {
    estimator.fuse(f.view, f.map_center);
    regions.push_back(f.regions[0]);
  }
  // the map window follows the last frames: fit the regions still inside it
  std::vector<Region> inside;
  for (const Region& r : regions)
    if (estimator.map().cellAt(r.center.x(), r.center.y()) != nullptr) inside.push_back(r);
  std::size_t k = 0;
  int support = 0;
  for (auto _ : state) {
    const RegionPlane p =
        estimator.fitRegion(inside[k], walk.frames.back().view.sim_time_ns, model);
    support = p.fit.support;
    benchmark::DoNotOptimize(p);
    if (++k == inside.size()) k = 0;
  }
  state.SetLabel(toString(model));
  state.counters["support"] = support;
}
BENCHMARK(BM_FitRegion)
    ->Arg(static_cast<int>(FitModel::kPlane))
    ->Arg(static_cast<int>(FitModel::kQuadratic))
    ->Arg(static_cast<int>(FitModel::kCubic))
    ->Unit(benchmark::kMicrosecond);

void BM_FillGrid(benchmark::State& state) {
  const RecordedWalk& walk = RecordedWalk::get();
  TerrainEstimator estimator{EstimatorSettings{}};
  for (const auto& f : walk.frames) estimator.fuse(f.view, f.map_center);
  auto grid = std::make_unique<HeightGrid>();
  for (auto _ : state) {
    estimator.fillGrid(*grid);
    benchmark::DoNotOptimize(grid->height.data());
  }
}
BENCHMARK(BM_FillGrid)->Unit(benchmark::kMicrosecond);

// the node as the service runs it: RobotState and HeightScan messages in, the estimate out
void BM_NodeUpdate(benchmark::State& state) {
  const RecordedWalk& walk = RecordedWalk::get();
  std::vector<msg::RobotState> states(walk.frames.size());
  std::vector<std::unique_ptr<msg::HeightScan>> scans;
  plant::PlantState ps;
  ps.v = Eigen::VectorXd::Zero(robotModel().nv());
  for (std::size_t k = 0; k < walk.frames.size(); ++k) {
    ps.q = walk.frames[k].q;
    ps.time = walk.frames[k].raw.sim_time;
    ps.feet[0].in_contact = ps.feet[1].in_contact = true;
    plant::writeRobotState(ps, states[k]);
    scans.push_back(std::make_unique<msg::HeightScan>());
    plant::writeHeightScan(walk.frames[k].raw, *scans.back());
    scans.back()->header.seq = k + 1;
  }
  auto node = std::make_unique<PerceptionNode>(robotModel(), PerceptionSettings{});
  std::size_t k = 0;
  std::int64_t now = 0;
  for (auto _ : state) {
    node->onRobotState(states[k], now);
    benchmark::DoNotOptimize(node->onHeightScan(*scans[k], now));
    now += 40'000'000;
    if (++k == states.size()) {
      k = 0;
      state.PauseTiming();
      node = std::make_unique<PerceptionNode>(robotModel(), PerceptionSettings{});
      state.ResumeTiming();
    }
  }
}
BENCHMARK(BM_NodeUpdate)->Unit(benchmark::kMicrosecond);

// --- across processes ----------------------------------------------------------------------
std::int64_t monotonicNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void BM_ScanToEstimate(benchmark::State& state) {
  const char* vendor = state.range(0) == 0 ? "fast" : "cyclone";
  const int domain = bus::test_domains::kBench.first + 1;
  const RecordedWalk& walk = RecordedWalk::get();
  // the service as a child process
  const std::string bin = std::string(STRIDE_BINARY_DIR) + "/bin/stride-perception";
  const std::string domain_text = std::to_string(domain);
  std::vector<std::string> argv_text = {bin, "--dds", vendor, "--domain", domain_text, "--quiet"};
  std::vector<char*> argv;
  for (auto& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  if (posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ) != 0) {
    posix_spawn_file_actions_destroy(&actions);
    state.SkipWithError("cannot start stride-perception");
    return;
  }
  posix_spawn_file_actions_destroy(&actions);
  {
    auto participant = bus::makeParticipant(
        {.vendor = bus::parseVendor(vendor), .domain_id = domain, .name = "bench"});
    bus::Writer<msg::RobotState> state_out(*participant, bus::topics::kRobotState);
    bus::Writer<msg::HeightScan> scan_out(*participant, bus::topics::kHeightScan);
    bus::Reader<msg::TerrainEstimate> estimate_in(*participant, bus::topics::kTerrainEstimate);
    std::vector<msg::RobotState> states(walk.frames.size());
    std::vector<std::unique_ptr<msg::HeightScan>> scans;
    plant::PlantState ps;
    ps.v = Eigen::VectorXd::Zero(robotModel().nv());
    for (std::size_t k = 0; k < walk.frames.size(); ++k) {
      ps.q = walk.frames[k].q;
      ps.time = walk.frames[k].raw.sim_time;
      plant::writeRobotState(ps, states[k]);
      scans.push_back(std::make_unique<msg::HeightScan>());
      plant::writeHeightScan(walk.frames[k].raw, *scans.back());
    }
    auto estimate = std::make_unique<msg::TerrainEstimate>();
    // discovery: until the service answers a scan
    bool up = false;
    for (int attempt = 0; attempt < 200 && !up; ++attempt) {
      state_out.write(states[0]);
      scan_out.write(*scans[0]);
      up = estimate_in.waitFor(*estimate, std::chrono::milliseconds(100));
    }
    if (!up) state.SkipWithError("stride-perception did not answer");
    std::size_t k = 1;
    std::uint64_t lost = 0;
    while (up && state.KeepRunning()) {
      state_out.write(states[k]);
      std::this_thread::sleep_for(std::chrono::microseconds(200));  // the state first, as the plant
      scan_out.write(*scans[k]);
      const std::int64_t written = monotonicNs();
      const std::uint64_t seq = scan_out.lastSeq();
      bool answered = false;
      while (!answered && estimate_in.waitFor(*estimate, std::chrono::milliseconds(200)))
        answered = estimate->scan_seq == seq;
      if (!answered) ++lost;
      state.SetIterationTime(1e-9 * static_cast<double>(monotonicNs() - written));
      if (++k == walk.frames.size()) k = 1;
    }
    state.counters["lost"] = static_cast<double>(lost);
    state.SetLabel(vendor);
  }
  ::kill(pid, SIGTERM);
  ::waitpid(pid, nullptr, 0);
}
BENCHMARK(BM_ScanToEstimate)->Arg(0)->Arg(1)->UseManualTime()->Unit(benchmark::kMicrosecond);

}  // namespace
