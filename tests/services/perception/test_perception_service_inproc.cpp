// The stride-perception loop (runPerceptionService) in a thread over the in-process bus, fed with
// a standing plant's RobotState and HeightScan by the test: one TerrainEstimate per scan, then
// DEGRADED with a reason in ServiceHealth when the scans stop, and OK again when they return.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

#include "node_fixture.hpp"
#include "run.hpp"
#include "stride/bus/bus.hpp"

namespace {

using namespace stride;
using namespace stride::perception;
using namespace stride::perception::testing;
using namespace std::chrono_literals;

TEST(PerceptionServiceInproc, EstimatesPerScanDegradedWithoutScansAndRecovers) {
  auto participant = bus::makeParticipant({.vendor = bus::Vendor::kInproc, .name = "inproc"});
  bus::Writer<msg::RobotState> state_out(*participant, bus::topics::kRobotState);
  bus::Writer<msg::HeightScan> scan_out(*participant, bus::topics::kHeightScan);
  bus::Reader<msg::TerrainEstimate> estimate_in(*participant, bus::topics::kTerrainEstimate);
  bus::Reader<msg::ServiceHealth> health_in(*participant, bus::topics::kServiceHealth);
  std::atomic<int> estimates{0};
  std::atomic<std::uint64_t> last_scan_seq{0};
  estimate_in.onData([&](const msg::TerrainEstimate& e) {
    ++estimates;
    last_scan_seq = e.scan_seq;
  });
  std::mutex mutex;
  std::vector<msg::ServiceHealth> health;
  health_in.onData([&](const msg::ServiceHealth& h) {
    std::lock_guard lock(mutex);
    health.push_back(h);
  });

  RunOptions options;
  std::atomic<bool> stop{false};
  options.stop = &stop;
  options.quiet = true;
  std::thread service([&] { runPerceptionService(options, robotModel(), *participant); });
  // the plant's SimClock (realtime): perception fuses no scan before it knows the time mode
  bus::Writer<msg::SimClock> clock_out(*participant, bus::topics::kSimClock);
  msg::SimClock clock{};
  clock.step_s = 0.001;
  clock_out.write(clock);
  std::this_thread::sleep_for(100ms);
  clock_out.write(clock);  // again, once the service's reader surely exists

  StandingPlant stand(wave22(), 1.2);
  auto feed = [&](int scans) {
    for (int k = 0; k < scans; ++k) {
      stand.next();
      state_out.write(stand.state());
      scan_out.write(stand.scan());
      std::this_thread::sleep_for(40ms);
    }
  };
  auto lastHealth = [&] {
    std::lock_guard lock(mutex);
    return health.empty() ? msg::ServiceHealth{} : health.back();
  };
  feed(10);
  EXPECT_GE(estimates.load(), 9);
  EXPECT_EQ(last_scan_seq.load(), scan_out.lastSeq());
  EXPECT_EQ(lastHealth().mode, msg::HealthMode::HEALTH_OK) << lastHealth().reason.view();
  // no scans (the states go on): DEGRADED after health.scan_stale = 0.25 s, at once (mode change)
  const auto t0 = std::chrono::steady_clock::now();
  while (lastHealth().mode == msg::HealthMode::HEALTH_OK &&
         std::chrono::steady_clock::now() - t0 < 2s) {
    state_out.write(stand.state());
    std::this_thread::sleep_for(10ms);
  }
  const double to_degraded =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const msg::ServiceHealth degraded = lastHealth();
  EXPECT_EQ(degraded.mode, msg::HealthMode::HEALTH_DEGRADED);
  EXPECT_NE(std::string(degraded.reason.view()).find("HeightScan stale"), std::string::npos)
      << degraded.reason.view();
  EXPECT_EQ(std::string(degraded.service.view()), "perception");
  EXPECT_GT(to_degraded, 0.2);
  EXPECT_LT(to_degraded, 0.6);  // 0.25 s plus the loop's 5 ms wait, on a loaded machine
  feed(3);
  EXPECT_EQ(lastHealth().mode, msg::HealthMode::HEALTH_OK) << lastHealth().reason.view();
  stop = true;
  service.join();
}

}  // namespace
