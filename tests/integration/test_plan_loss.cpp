// Plans lost mid-walk, over DDS (issues #14 §4 and #16 §1): stride-plant, stride-mpc and
// stride-wbc as processes started by deploy/launch.sh, the MPC killed with SIGKILL mid-walk at
// 0.4 m/s and restarted by the launcher's restart policy after a back-off; and the walk with the
// MPC's plans behind a faulty link (the fault layer on the controller's plan reader, wall clock).
// Each case reads the plant's summary and CSV log and the services' logs (docs/reliability.md).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <regex>
#include <string>
#include <thread>

#include "stride/bus/test_domains.hpp"
#include "stride/test_support/run_log.hpp"

namespace {

namespace fs = std::filesystem;
namespace ts = stride::test_support;
constexpr auto kDomains = stride::bus::test_domains::kRemote;

struct LaunchResult {
  ts::LaunchRun launch;
  std::string command, wbc_log, plant_log, launch_log;
  ts::CsvTable csv;
};

// The launcher ended cleanly (asserted by each test where it judges the run: a realtime run that
// fell before the kill, or ran too slowly, is made again or skipped, and its exit says nothing).
void expectCleanExit(const LaunchResult& r) {
  EXPECT_EQ(r.launch.exit_status, 0) << r.command << "\n" << r.launch_log;
}

// deploy/launch.sh with the given arguments in the background; kill_after_s of wall time after the
// controller started tracking plans (the walk began; 0: never) the MPC's process gets SIGKILL.
LaunchResult launchAndKill(const std::string& tag, int domain, const std::string& scenario_path,
                           const std::string& args, double kill_after_s) {
  LaunchResult r;
  r.launch.scenario = fs::path(scenario_path).stem().string();
  r.launch.folder = fs::temp_directory_path() / ("stride_" + tag);
  fs::remove_all(r.launch.folder);
  fs::create_directories(r.launch.folder);
  const std::string src = STRIDE_SOURCE_DIR, bin = std::string(STRIDE_BINARY_DIR) + "/bin";
  const fs::path logs = r.launch.folder / "logs";
  std::string cmd = src + "/deploy/launch.sh --services plant,mpc,wbc --dds fast --domain " +
                    std::to_string(domain) + " --bin " + bin + " --logs " + logs.string() +
                    " --scenario " + scenario_path +
                    " --arg plant=--log-dir=" + (r.launch.folder / "run").string() + " " + args +
                    " > " + (r.launch.folder / "launch.out").string() + " 2>&1";
  if (kill_after_s > 0.0) {
    // the launcher in the background, the kill by the pid it recorded, then wait for the launcher
    char kill_part[1024];
    std::snprintf(kill_part, sizeof kill_part,
                  " & L=$!; for i in $(seq 1200); do grep -qs -- '-> tracking' %s && break; "
                  "sleep 0.1; done; sleep %.1f; P=$(awk '$1==\"mpc\" {p=$2} END {print p}' %s); "
                  "[ -n \"$P\" ] && kill -KILL \"$P\"; wait $L",
                  (logs / "wbc.log").c_str(), kill_after_s, (logs / "launch.pids").c_str());
    cmd = "bash -c '" + std::regex_replace(cmd + kill_part, std::regex("'"), "'\\''") + "'";
  }
  r.launch.exit_status = std::system(cmd.c_str());
  r.launch_log = ts::readFile((logs / "launch.log").string());
  r.command = cmd;
  r.wbc_log = ts::readFile((logs / "wbc.log").string());
  r.plant_log = ts::readFile((logs / "plant.log").string());
  const fs::path summary = r.launch.runFile("_summary.json");
  EXPECT_TRUE(fs::exists(summary)) << summary;
  r.launch.summary = ts::readJson(summary.string());
  if (!r.launch.summary.is_null()) r.csv = ts::readCsv(r.launch.summary["csv"].get<std::string>());
  return r;
}

// The sim time (s) in the first line of `log` that matches `pattern` with one captured number.
double timeOf(const std::string& log, const std::string& pattern) {
  std::smatch m;
  if (!std::regex_search(log, m, std::regex(pattern))) return -1.0;
  return std::stod(m[1].str());
}

// The first number captured by `pattern` in `log` that is greater than `after` (-1: none).
double timeAfter(const std::string& log, const std::string& pattern, double after) {
  const std::regex re(pattern);
  for (auto it = std::sregex_iterator(log.begin(), log.end(), re); it != std::sregex_iterator();
       ++it) {
    const double t = std::stod((*it)[1].str());
    if (t > after) return t;
  }
  return -1.0;
}

int countOf(const std::string& log, const std::string& what) {
  int n = 0;
  for (auto at = log.find(what); at != std::string::npos; at = log.find(what, at + 1)) ++n;
  return n;
}

// Standing in [t0, t1]: both feet loaded at every tick, the CoM at rest on average.
void expectStanding(const ts::CsvTable& csv, double t0, double t1) {
  const auto r = csv.values("right_fn", t0, t1), l = csv.values("left_fn", t0, t1);
  ASSERT_FALSE(r.empty()) << "no rows in [" << t0 << ", " << t1 << "]";
  int unloaded = 0;
  for (std::size_t i = 0; i < r.size(); ++i) unloaded += r[i] < 30.0 || l[i] < 30.0;
  EXPECT_EQ(unloaded, 0) << "ticks with a foot under 30 N in [" << t0 << ", " << t1 << "]";
  EXPECT_LT(std::abs(ts::mean(csv.values("com_vx", t0, t1))), 0.03) << "at rest";
}

std::string scenarioWithLockstepTimeout(const std::string& tag, double timeout_s) {
  const fs::path dir = fs::temp_directory_path() / ("stride_" + tag + "_scenario");
  fs::create_directories(dir);
  const fs::path out = dir / "walk_forward.yaml";
  std::ofstream(out) << ts::readFile(std::string(STRIDE_SOURCE_DIR) +
                                     "/deploy/scenarios/walk_forward.yaml")
                     << "lockstep:\n  timeout_s: " << timeout_s << "\n";
  return out.string();
}

TEST(PlanLoss, RealtimeMpcKilledMidWalkTheRobotStandsAndWalksAgainAfterItsRestart) {
  // realtime, 24 s of sim time at 0.4 m/s; SIGKILL to the MPC 4 s of wall time into the walk
  // (at about 4.8 s of sim time); the launcher restarts it after 6 s
  const std::string scenario =
      std::string(STRIDE_SOURCE_DIR) + "/deploy/scenarios/walk_forward.yaml";
  const auto attempt = [&] {
    return launchAndKill("plan_loss_realtime", kDomains.first, scenario,
                         "--arg plant=--mode=realtime --arg plant=--duration=24 "
                         "--restart mpc=on-failure:1 --restart-backoff 6:6",
                         4.0);
  };
  LaunchResult r = attempt();
  ASSERT_FALSE(r.launch.summary.is_null());
  // a realtime walk can fall before any kill when the shared machine makes the controller late
  // (docs/walking.md: 1 run in 6 at load; here at 2.5 s with 63 late commands): that says nothing
  // of the fallback, so such a run is reported and made once more
  if (r.launch.summary["fell"].get<bool>() && r.launch.summary["fall_time_s"].get<double>() < 4.0) {
    std::cout << "realtime run 1 fell at " << r.launch.summary["fall_time_s"].dump()
              << " s, before the kill; deadline misses "
              << r.launch.summary["deadline_misses"].dump() << "; running it once more\n";
    r = attempt();
  }
  const auto& s = r.launch.summary;
  ASSERT_FALSE(s.is_null());
  EXPECT_EQ(s["mode"].get<std::string>(), "realtime");
  // realtime is judged only when the plant kept real time: on this shared machine at a load of 13
  // it ran at 0.32 (436 late ticks in 2.8 s) and the stack fell before the kill, with or without it
  const double rtf = s["real_time_factor"].get<double>();
  if (rtf < 0.85)
    GTEST_SKIP() << "the plant kept only " << rtf << " of real time (machine load): realtime "
                 << "cannot be judged; deadline misses " << s["deadline_misses"].dump();
  expectCleanExit(r);
  EXPECT_FALSE(s["fell"].get<bool>()) << s.dump(2);
  EXPECT_EQ(s["end_reason"].get<std::string>(), "duration");
  // the launcher saw the kill and restarted the MPC once
  EXPECT_NE(r.launch_log.find("killed by SIGKILL"), std::string::npos) << r.launch_log;
  EXPECT_NE(r.launch_log.find("restarted mpc"), std::string::npos) << r.launch_log;
  // the controller: the loss while walking, logged with its sim time, and the plans back after it
  const double lost = timeOf(r.wbc_log, "tracking -> no_plan at t = ([0-9.]+) s: plans lost");
  const double back = timeAfter(r.wbc_log, "plans back at t = ([0-9.]+) s", lost);
  std::cout << "plans lost at " << lost << " s, back at " << back << " s (sim)\n";
  ASSERT_GT(lost, 2.0) << "it walked before the kill\n" << r.wbc_log;
  ASSERT_GT(back, lost + 3.0) << r.wbc_log;
  ASSERT_LT(back, 24.0 - 6.0) << "the restart came too late to see the walk again";
  // standing within 2 s of the loss (in-process: 1.1-1.4 s, one fallback step), until the plans
  // come back
  expectStanding(r.csv, lost + 2.0, back);
  // walking again, at the command within 15 %, from 3 s after the plans came back
  const double vx = ts::mean(r.csv.values("com_vx", back + 3.0, 24.0));
  EXPECT_NEAR(vx, 0.4, 0.06) << "forward speed after the restart";
  std::cout << "forward speed after the restart: " << vx << " m/s; real-time factor " << rtf
            << "\n";
}

TEST(PlanLoss, LockstepMpcKilledThePlantStepsOnWithoutItsAckAndTheRobotStands) {
  // lockstep: the plant waits for the MPC's ack every 20 ticks. With the MPC dead it waits its
  // lockstep.timeout_s (here 4 s), then steps on without it (logged, counted); the controller
  // waits its plan-wait bound (1 s, below the plant's) for the plan announced, then stops waiting;
  // the fallback stepper stands the robot. The restarted MPC acks again and the plant waits for it
  // again.
  const std::string scenario = scenarioWithLockstepTimeout("plan_loss_lockstep", 4.0);
  const LaunchResult r = launchAndKill("plan_loss_lockstep", kDomains.first + 1, scenario,
                                       "--arg plant=--duration=16 --arg wbc=--plan-wait-timeout=1 "
                                       "--restart mpc=on-failure:1 --restart-backoff 8:8",
                                       2.0);
  expectCleanExit(r);
  const auto& s = r.launch.summary;
  ASSERT_FALSE(s.is_null());
  EXPECT_FALSE(s["fell"].get<bool>()) << s.dump(2);
  EXPECT_EQ(s["end_reason"].get<std::string>(), "duration");
  EXPECT_EQ(s["lockstep_acks_dropped"].get<int>(), 1) << r.plant_log;
  EXPECT_EQ(countOf(r.plant_log, "no LockstepAck from 'mpc'"), 1) << r.plant_log;
  EXPECT_NE(r.wbc_log.find(" 1 plan losses"), std::string::npos) << r.wbc_log;
  const double lost = timeOf(r.wbc_log, "tracking -> no_plan at t = ([0-9.]+) s: plans lost");
  const double back = timeAfter(r.wbc_log, "plans back at t = ([0-9.]+) s", lost);
  std::cout << "plans lost at " << lost << " s, back at " << back << " s (sim)\n";
  ASSERT_GT(lost, 1.0) << r.wbc_log;
  // the restart's back-off is wall time: where it lands in sim time depends on the machine
  // (at a load of 26 the plant ran at 0.15 of real time and the plans were back 1 s after the loss)
  if (back < 0) {
    expectStanding(r.csv, lost + 2.0, 16.0);  // the restart came after the run's end
  } else {
    EXPECT_NE(r.plant_log.find("'mpc' acks again"), std::string::npos) << r.plant_log;
    if (back > lost + 2.5) expectStanding(r.csv, lost + 2.0, back);
    if (back < 16.0 - 4.0) {
      EXPECT_GT(ts::mean(r.csv.values("com_vx", back + 3.0, 16.0)), 0.3) << "walking again";
    }
  }
}

TEST(PlanLink, WalksWithTheMpcBehindTwentyMillisecondsAndTenPercentLoss) {
  // issue #14's goal point, inside the measured tolerance (docs/reliability.md "The plan link"):
  // the fault layer on the controller's plan reader, in lockstep (sim-clock delays: the same
  // plans are lost and delayed whatever the machine's load)
  // (a 10 s lockstep bound: at a load of 26 the first RobotState took over 5 s to be answered)
  const std::string scenario = scenarioWithLockstepTimeout("plan_link_inside", 10.0);
  const LaunchResult r = launchAndKill(
      "plan_link_inside", kDomains.first + 2, scenario,
      "--arg plant=--duration=8 --faults 'stride/locomotion_plan: {delay_ms: 20, loss: 0.1, "
      "seed: 1}'",
      0.0);
  expectCleanExit(r);
  const auto& s = r.launch.summary;
  ASSERT_FALSE(s.is_null());
  EXPECT_FALSE(s["fell"].get<bool>()) << s.dump(2);
  EXPECT_EQ(s["end_reason"].get<std::string>(), "duration");
  // the layer did its work: about a tenth of the plans dropped
  const auto report = ts::readJson((r.launch.folder / "logs" / "faults-wbc.json").string());
  ASSERT_FALSE(report.is_null()) << "no fault report from the controller";
  const auto& c = report["links"][0]["counters"];
  const double offered = c["offered"].get<double>(), dropped = c["dropped_loss"].get<double>();
  EXPECT_GT(offered, 300.0) << c.dump();
  EXPECT_NEAR(dropped / offered, 0.1, 0.05) << c.dump();
  // it walked: no plan loss, the command's speed within 10 % from 3 s on (measured: see the doc)
  EXPECT_NE(r.wbc_log.find(" 0 plan losses"), std::string::npos) << r.wbc_log;
  const double vx = ts::mean(r.csv.values("com_vx", 3.0, 8.0));
  EXPECT_NEAR(vx, 0.4, 0.04) << "forward speed behind the faulty link";
  std::cout << "forward speed behind 20 ms and 10 % loss: " << vx << " m/s; dropped " << dropped
            << " of " << offered << " plans\n";
}

TEST(PlanLink, BeyondThePlanTimeoutTheRobotStandsAndSaysWhy) {
  // outside the tolerance: every plan arrives 200 ms old, past safety.plan_stale_s (0.15 s), so no
  // plan is ever fresh: the walk never starts, the controller stands and reports the loss
  const std::string scenario = scenarioWithLockstepTimeout("plan_link_outside", 10.0);
  const LaunchResult r = launchAndKill(
      "plan_link_outside", kDomains.first + 3, scenario,
      "--arg plant=--duration=8 --faults 'stride/locomotion_plan: {delay_ms: 200}'", 0.0);
  expectCleanExit(r);
  const auto& s = r.launch.summary;
  ASSERT_FALSE(s.is_null());
  EXPECT_FALSE(s["fell"].get<bool>()) << s.dump(2);
  EXPECT_EQ(s["end_reason"].get<std::string>(), "duration");
  EXPECT_NE(r.wbc_log.find("plans lost (none fresh within safety.plan_stale_s): standing until "
                           "they return"),
            std::string::npos)
      << r.wbc_log;
  EXPECT_EQ(s["gait"]["steps"].get<int>(), 0) << s["gait"].dump();
  expectStanding(r.csv, 1.0, 8.0);
}

}  // namespace
