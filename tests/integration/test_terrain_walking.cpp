// Walking on what perception senses (issue #12): stride-plant, stride-mpc, stride-wbc and
// stride-perception as four processes over DDS, started by deploy/launch.sh, in lockstep (the plant
// waits for the MPC and for perception, whose TerrainEstimate of each scan the MPC waits for; docs/
// gait.md "Perception in the handshake"). The MPC takes the next foothold's plane from perception
// (--terrain-source estimate).
//
//  - the paper's wave field (Fig. 3, ±22°, 0.4 m/s), 20 s: no fall, velocity within 15 %, and the
//    tracking figures near what was measured (docs/perception.md "Walking on it");
//  - two 5 s runs of it, one per vendor, give byte-identical logs;
//  - perception frozen mid-walk on flat ground (SIGSTOP: no estimates, the process alive, so the
//    supervisor does not stop the run), then resumed: the MPC falls back to the stance foot's
//    plane, says DEGRADED and counts it, the robot walks on, and the MPC is healthy again once the
//    estimates return.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <iostream>
#include <string>
#include <thread>

#include "stride/bus/bus.hpp"
#include "stride/bus/test_domains.hpp"
#include "stride/bus/topics.hpp"
#include "stride/test_support/run_log.hpp"

namespace {

namespace ts = stride::test_support;
constexpr auto kDomains = stride::bus::test_domains::kPerception;  // 203, 204 here

// the number before `what` in the last line that has it, e.g. "... 6 terrain fallbacks"
long countBefore(const std::string& log, const std::string& what) {
  const auto at = log.rfind(" " + what);
  if (at == std::string::npos) return -1;
  const auto start = log.rfind(' ', at - 1);
  return std::stol(log.substr(start + 1, at - start - 1));
}

std::string tail(const std::string& text, std::size_t n = 800) {
  return text.substr(text.size() > n ? text.size() - n : 0);
}

double maxAbs(const ts::CsvTable& log, const char* column, double t0) {
  double m = 0.0;
  for (double x : log.values(column, t0)) m = std::max(m, std::abs(x));
  return m;
}

TEST(TerrainWalking, ThePapersWaveFieldOnPerception) {
  // perception is in the lockstep handshake, so this run is deterministic (the next test checks
  // it): its figures are bounded near their measured values
  const ts::LaunchRun run = ts::launch({.services = "plant,mpc,wbc,perception",
                                        .domain = kDomains.first + 3,
                                        .scenario = "wave_field_22",
                                        .sim_seconds = 20.0,
                                        .tag = "terrain_wave22",
                                        .extra = {"--arg", "mpc=--terrain-source=estimate"}});
  ASSERT_FALSE(run.summary.is_null());
  const auto& s = run.summary;
  EXPECT_FALSE(s["fell"].get<bool>()) << s.dump(2);
  EXPECT_EQ(s["end_reason"].get<std::string>(), "duration");
  EXPECT_NEAR(s["terrain_max_slope_deg"].get<double>(), 22.0, 0.1);
  // over the summary's window (the last 10 s: on the waves from x ≈ 1.9 m to 5.9 m); measured
  // 0.399 m/s
  const auto& v = s["velocity"];
  EXPECT_NEAR(v["achieved_vx_vy_yaw_rate"][0].get<double>(), 0.4, 0.05 * 0.4) << v.dump();
  // measured (2026-12-18, docs/perception.md): |roll| 0.117 rad and |pitch| 0.032 rad after 2 s,
  // torso height within 6.5 cm, 48 steps, median placement 7.9 mm, no forced touchdown, 8 wbc QP
  // failures at early touchdowns, 3 terrain fallbacks (the first plans, standing), no MPC solver
  // failure; bounds about 2x
  const ts::CsvTable log = ts::readCsv(s["csv"].get<std::string>());
  EXPECT_LE(maxAbs(log, "roll", 2.0), 0.25);
  EXPECT_LE(maxAbs(log, "pitch", 2.0), 0.07);
  EXPECT_LE(s["max_torso_height_deviation_after_1s_m"].get<double>(), 0.10);
  const auto& g = s["gait"];
  EXPECT_GE(g["steps"].get<int>(), 46) << g.dump();
  EXPECT_EQ(g["forced_touchdowns"].get<int>(), 0) << g.dump();
  EXPECT_LE(g["median_foot_placement_error_m"].get<double>(), 0.015) << g.dump();
  EXPECT_EQ(s["plans"]["not_solved"].get<int>(), 0) << s["plans"].dump();
  const std::string mpc = ts::readFile((run.folder / "logs" / "mpc.log").string());
  const std::string wbc = ts::readFile((run.folder / "logs" / "wbc.log").string());
  const std::string perception = ts::readFile((run.folder / "logs" / "perception.log").string());
  const std::string plant = ts::readFile((run.folder / "logs" / "plant.log").string());
  EXPECT_EQ(countBefore(mpc, "solver failures"), 0) << tail(mpc);
  EXPECT_LE(countBefore(wbc, "QP failures"), 16) << tail(wbc);
  const long fallbacks = countBefore(mpc, "terrain fallbacks");
  EXPECT_GE(fallbacks, 0) << tail(mpc);
  EXPECT_LE(fallbacks, 6) << tail(mpc);
  // one estimate per scan at 25 Hz (and the one of tick 0), none lost, none waited out
  EXPECT_EQ(countBefore(perception, "estimates,"), 501) << tail(perception);
  EXPECT_EQ(countBefore(perception, "regions without a plane"), 0) << tail(perception);
  EXPECT_EQ(mpc.find("no TerrainEstimate for the scan"), std::string::npos) << tail(mpc);
  EXPECT_EQ(plant.find("no LockstepAck from"), std::string::npos) << tail(plant);
}

// Perception is in the lockstep handshake (docs/gait.md "Perception in the handshake"): two runs
// of the same scenario on perception's terrain, one on each vendor, give byte-identical logs.
TEST(TerrainWalking, TwoLockstepRunsOnPerceptionAreByteIdentical) {
  if (!ts::canMakeNetworkNamespace()) GTEST_SKIP() << "needs unshare -n (root): no netns here";
  auto run = [](const std::string& dds) {
    return ts::launch({.services = "plant,mpc,wbc,perception",
                       .dds = dds,
                       .scenario = "wave_field_22",
                       .sim_seconds = 5.0,
                       .tag = "terrain_twice_" + dds,
                       .extra = {"--arg", "mpc=--terrain-source=estimate"},
                       .own_network = true});
  };
  const ts::LaunchRun a = run("fast"), b = run("cyclone");
  ASSERT_FALSE(a.summary.is_null());
  ASSERT_FALSE(b.summary.is_null());
  const std::string la = ts::readFile(a.summary["csv"].get<std::string>());
  const std::string lb = ts::readFile(b.summary["csv"].get<std::string>());
  EXPECT_GT(la.size(), 100000u);
  EXPECT_TRUE(la == lb) << "the CSV logs of two lockstep runs on perception differ";
  EXPECT_EQ(ts::readFile(a.runFile("_touchdowns.csv").string()),
            ts::readFile(b.runFile("_touchdowns.csv").string()));
  // perception took part: the plant waited for its acks and never dropped it
  const std::string plant = ts::readFile((a.folder / "logs" / "plant.log").string());
  EXPECT_EQ(plant.find("no LockstepAck from 'perception'"), std::string::npos) << tail(plant);
  EXPECT_NE(ts::readFile((a.folder / "launch.out").string()).find("--ack-from mpc,perception"),
            std::string::npos);
}

TEST(TerrainWalking, AFrozenPerceptionFallsBackAndTheWalkGoesOn) {
  namespace fs = std::filesystem;
  const fs::path folder = ts::launchFolder("terrain_frozen");
  fs::remove_all(folder);  // no log of an earlier run may be read for this one's
  ts::LaunchRun run;
  std::thread launcher([&] {
    run = ts::launch({.services = "plant,mpc,wbc,perception",
                      .domain = kDomains.first + 4,
                      .scenario = "walk_forward_scanned",
                      .sim_seconds = 16.0,
                      .tag = "terrain_frozen",
                      .extra = {"--arg", "mpc=--terrain-source=estimate"}});
  });
  // the wall-clock waits below are generous bounds; the phases are the services' own log lines
  auto waitFor = [&](const fs::path& file, const std::string& text, double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      if (ts::readFile(file.string()).find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return false;
  };
  const fs::path out = folder / "launch.out", logs = folder / "logs";
  // the test on the bus too: the plans' sim time paces the freeze, and the MPC's ServiceHealth
  auto participant = stride::bus::makeParticipant(
      {.vendor = stride::bus::Vendor::kFast, .domain_id = kDomains.first + 4, .name = "test"});
  namespace topics = stride::bus::topics;
  stride::bus::Reader<stride::msg::LocomotionPlan> plan_in(*participant, topics::kLocomotionPlan);
  stride::bus::Reader<stride::msg::ServiceHealth> health_in(*participant, topics::kServiceHealth);
  std::atomic<bool> health_said_terrain{false};
  health_in.onData([&](const stride::msg::ServiceHealth& h) {
    if (h.service.view() == "mpc" && h.mode == stride::msg::HealthMode::HEALTH_DEGRADED &&
        h.reason.view().find("terrain") != std::string_view::npos)
      health_said_terrain = true;
  });
  double last_plan_t = 0.0;
  auto planSimTime = [&] {
    stride::msg::LocomotionPlan p;
    if (plan_in.takeLatest(p)) last_plan_t = static_cast<double>(p.header.sim_time_ns) * 1e-9;
    return last_plan_t;
  };
  pid_t pid = -1;
  bool stopped = false, degraded = false;
  double frozen_sim_s = 0.0;
  std::size_t mpc_log_at_stop = 0;  // the MPC's lines from here on are the frozen phase's
  if (waitFor(out, "started perception (pid ", 60.0)) {
    const std::string text = ts::readFile(out.string());
    pid = static_cast<pid_t>(std::stol(text.substr(text.find("started perception (pid ") + 24)));
  }
  // perception serves estimates and the MPC uses them; then freeze it for 3.5 s of sim time (the
  // issue's "at least 3 s on the fallback" after the MPC's 0.5 s terrain_timeout_s)
  if (pid > 0 && waitFor(logs / "perception.log", "stride-perception: ok", 60.0)) {
    std::this_thread::sleep_for(std::chrono::seconds(2));
    mpc_log_at_stop = ts::readFile((logs / "mpc.log").string()).size();
    const double t_stop = planSimTime();
    stopped = ::kill(pid, SIGSTOP) == 0;
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (std::chrono::steady_clock::now() < end && planSimTime() < t_stop + 3.5)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    frozen_sim_s = planSimTime() - t_stop;
    const std::string mpc = ts::readFile((logs / "mpc.log").string());
    degraded = mpc.find("terrain: perception's estimate missing or stale", mpc_log_at_stop) !=
               std::string::npos;
  }
  if (pid > 0) ::kill(pid, SIGCONT);  // always, before the run ends
  launcher.join();
  ASSERT_TRUE(stopped) << "perception never started or served (see " << folder << ")";
  EXPECT_TRUE(degraded);
  EXPECT_GE(frozen_sim_s, 3.5) << "the run ended before perception was resumed";
  EXPECT_TRUE(health_said_terrain) << "no DEGRADED ServiceHealth of the MPC naming the terrain";
  const auto& s = run.summary;
  ASSERT_FALSE(s.is_null());
  EXPECT_FALSE(s["fell"].get<bool>()) << s.dump(2);
  EXPECT_EQ(s["end_reason"].get<std::string>(), "duration") << "perception resumed too late";
  EXPECT_NEAR(s["velocity"]["achieved_vx_vy_yaw_rate"][0].get<double>(), 0.4, 0.15 * 0.4);
  EXPECT_EQ(s["gait"]["forced_touchdowns"].get<int>(), 0);
  // the MPC said so (its ServiceHealth is DEGRADED with that reason while it lasts, and counts the
  // plans in `fallbacks`), and it took perception's planes again once they were fresh
  const std::string mpc = ts::readFile((logs / "mpc.log").string());
  const auto fell_back =
      mpc.find("terrain: perception's estimate missing or stale", mpc_log_at_stop);
  ASSERT_NE(fell_back, std::string::npos) << tail(mpc);
  EXPECT_NE(mpc.find("terrain: on perception's planes", fell_back), std::string::npos) << tail(mpc);
  // 3 s of the freeze on the fallback: 150 plans at 50 Hz
  EXPECT_GE(countBefore(mpc, "terrain fallbacks"), 140) << tail(mpc);
}

}  // namespace
