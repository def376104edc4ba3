// Delay compensation over DDS (issue #14 §3 and §5): stride-plant, stride-mpc and stride-wbc as
// processes started by deploy/launch.sh in lockstep, the MPC's plans held DELAY_MS of sim time by
// the fault layer on the controller's plan reader (deterministic whatever the machine's load), and
// the controller's safety.plan_stale_s raised above that delay (a copy of deploy/config/tsc.yaml),
// so that the walk is judged on what the delay does to it, not on the plan timeout. With
// `--delay-compensation` the MPC solves from the state predicted over the delay, and the robot
// walks; without it, behind the same link, it does not (docs/reliability.md "The plan link").
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <regex>
#include <string>

#include "stride/bus/test_domains.hpp"
#include "stride/test_support/run_log.hpp"

namespace {

namespace fs = std::filesystem;
namespace ts = stride::test_support;

// test_domains.hpp kRemote: 148 with compensation, 149 without
constexpr int kDomainWith = 148, kDomainWithout = 149;
static_assert(stride::bus::test_domains::kRemote.contains(kDomainWith));
static_assert(stride::bus::test_domains::kRemote.contains(kDomainWithout));

// measured (docs/reliability.md "Delay compensation"): with plan_stale_s at 0.5 s the walk
// without compensation survives 200 ms (torso down to 0.35 m, 14 off-time touchdowns) and falls
// at 250 ms (at 4.2 s); with it, 250 ms walks (v_x 0.363 m/s, torso >= 0.633 m) and 300 ms falls
constexpr int kDelayMs = 250;
constexpr double kPlanStaleS = 0.5;  // above the delay: the plan timeout is not what is tested
constexpr double kSimSeconds = 8.0;

struct WalkRun {
  ts::LaunchRun launch;
  std::string wbc_log, mpc_log;
  ts::CsvTable csv;
};

WalkRun walkBehindTheDelay(const std::string& tag, int domain, bool compensation) {
  WalkRun r;
  r.launch.scenario = "walk_forward";
  r.launch.folder = ts::launchFolder(tag);
  fs::remove_all(r.launch.folder);
  fs::create_directories(r.launch.folder);
  const std::string src = STRIDE_SOURCE_DIR, bin = std::string(STRIDE_BINARY_DIR) + "/bin";
  // the scenario with a 10 s lockstep bound (at a load of 26 a first answer took over 5 s)
  const fs::path scenario = r.launch.folder / "walk_forward.yaml";
  std::ofstream(scenario) << ts::readFile(src + "/deploy/scenarios/walk_forward.yaml")
                          << "lockstep:\n  timeout_s: 10\n";
  // the controller's settings with plan_stale_s raised
  const std::string tsc = ts::readFile(src + "/deploy/config/tsc.yaml");
  const std::string raised = std::regex_replace(tsc, std::regex("plan_stale_s: [0-9.]+"),
                                                "plan_stale_s: " + std::to_string(kPlanStaleS));
  EXPECT_NE(raised, tsc) << "deploy/config/tsc.yaml has no safety.plan_stale_s";
  const fs::path tsc_path = r.launch.folder / "tsc.yaml";
  std::ofstream(tsc_path) << raised;
  const fs::path logs = r.launch.folder / "logs";
  char delay[64];
  std::snprintf(delay, sizeof delay, "%.3f", kDelayMs * 1e-3);
  std::string cmd =
      src + "/deploy/launch.sh --services plant,mpc,wbc --dds fast --domain " +
      std::to_string(domain) + " --bin " + bin + " --logs " + logs.string() + " --scenario " +
      scenario.string() + " --arg plant=--log-dir=" + (r.launch.folder / "run").string() +
      " --arg plant=--duration=" + std::to_string(kSimSeconds) +
      " --arg wbc=--config=" + tsc_path.string() +
      " --faults 'stride/locomotion_plan: {delay_ms: " + std::to_string(kDelayMs) + "}'";
  if (compensation) cmd += std::string(" --arg mpc=--delay-compensation=") + delay;
  cmd += " > " + (r.launch.folder / "launch.out").string() + " 2>&1";
  r.launch.exit_status = std::system(cmd.c_str());
  EXPECT_EQ(r.launch.exit_status, 0) << cmd << "\n" << ts::readFile((logs / "launch.log").string());
  r.wbc_log = ts::readFile((logs / "wbc.log").string());
  r.mpc_log = ts::readFile((logs / "mpc.log").string());
  const fs::path summary = r.launch.runFile("_summary.json");
  EXPECT_TRUE(fs::exists(summary)) << summary;
  r.launch.summary = ts::readJson(summary.string());
  if (!r.launch.summary.is_null()) r.csv = ts::readCsv(r.launch.summary["csv"].get<std::string>());
  // the layer held every plan by the delay (sim clock) and dropped none: at 50 Hz, the plans of
  // the sim time run (a fall ends the run early), less the last delay's worth still held
  const auto report = ts::readJson((logs / "faults-wbc.json").string());
  EXPECT_FALSE(report.is_null()) << "no fault report from the controller";
  if (!report.is_null() && !r.launch.summary.is_null()) {
    const auto& c = report["links"][0]["counters"];
    const double sim_s = r.launch.summary["sim_time_s"].get<double>();
    EXPECT_GT(c["offered"].get<double>(), 0.9 * 50.0 * sim_s) << c.dump();
    EXPECT_EQ(c["dropped_loss"].get<double>(), 0.0) << c.dump();
    EXPECT_EQ(c["delay_max_ms"].get<double>(), kDelayMs) << c.dump();
  }
  return r;
}

}  // namespace

TEST(DelayCompensation, WithItTheRobotWalksBehindTheDelay) {
  const WalkRun r = walkBehindTheDelay("delay_compensation_on", kDomainWith, true);
  const auto& s = r.launch.summary;
  ASSERT_FALSE(s.is_null());
  EXPECT_NE(r.mpc_log.find("delay compensation: planning from the state predicted"),
            std::string::npos)
      << r.mpc_log;
  EXPECT_FALSE(s["fell"].get<bool>()) << s.dump(2);
  EXPECT_EQ(s["end_reason"].get<std::string>(), "duration");
  EXPECT_NE(r.wbc_log.find(" 0 plan losses"), std::string::npos) << r.wbc_log;
  const double vx = ts::mean(r.csv.values("com_vx", 3.0, kSimSeconds));
  const double foot = s["gait"]["median_foot_placement_error_m"].get<double>();
  std::cout << "behind " << kDelayMs << " ms with compensation: v_x " << vx
            << " m/s, median foot placement error " << foot << " m, min torso height "
            << s["min_torso_height_m"].get<double>() << " m\n";
  // measured: v_x 0.363 m/s (3-8 s), median foot placement error 6.1 mm, max |pitch| after 1 s
  // 0.126 rad, min torso height 0.633 m; bounds about twice the distance from the ideal
  EXPECT_NEAR(vx, 0.4, 0.075) << "forward speed";
  EXPECT_LT(foot, 0.012) << s["gait"].dump();
  EXPECT_LT(s["max_abs_pitch_after_1s_rad"].get<double>(), 0.25);
  EXPECT_GT(s["min_torso_height_m"].get<double>(), 0.55);
}

TEST(DelayCompensation, WithoutItTheWalkBehindTheSameDelayFails) {
  const WalkRun r = walkBehindTheDelay("delay_compensation_off", kDomainWithout, false);
  const auto& s = r.launch.summary;
  ASSERT_FALSE(s.is_null());
  EXPECT_EQ(r.mpc_log.find("delay compensation"), std::string::npos) << r.mpc_log;
  const double vx = ts::mean(r.csv.values("com_vx", 3.0, kSimSeconds));
  std::cout << "behind " << kDelayMs << " ms without compensation: fell " << s["fell"].get<bool>()
            << " at " << s["fall_time_s"].dump() << " s, v_x " << vx << " m/s, min torso height "
            << s["min_torso_height_m"].get<double>() << " m\n";
  // measured: it falls at 4.196 s (the torso below 0.3 m; lockstep with sim-time delays is
  // deterministic); the same stack at 200 ms survives only just (torso down to 0.350 m)
  EXPECT_TRUE(s["fell"].get<bool>()) << s.dump(2);
}
