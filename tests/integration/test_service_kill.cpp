// Services killed mid-walk, over DDS, in realtime as a user runs it (issue #16 §1,
// docs/reliability.md "The whole-body controller killed" and "The plant killed"): stride-plant,
// stride-mpc and stride-wbc started by deploy/launch.sh, walking at 0.4 m/s; one service gets a
// signal by the pid the launcher recorded (launch.pids) and the launcher's restart policy brings
// it back. Each case reads the plant's summary and CSV log, the services' logs, launch.log and the
// launcher's run summary (launch_summary.json).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <regex>
#include <string>

#include "stride/bus/test_domains.hpp"
#include "stride/test_support/robot.hpp"
#include "stride/test_support/run_log.hpp"

namespace {

namespace fs = std::filesystem;
namespace ts = stride::test_support;
constexpr int kWbcKillDomain = stride::bus::test_domains::kTestServiceKillFirst;
constexpr int kPlantKillDomain = kWbcKillDomain + 1;

struct KillRun {
  fs::path folder;
  int exit_status{-1};
  std::string launch_log, plant_log, wbc_log, mpc_log;
  nlohmann::json summary, launch_summary;
  ts::CsvTable csv;
};

// walk_forward (0.4 m/s, flat) for `duration` s of sim time, realtime, with the fall not ending
// the run (a robot whose controller is gone may fall; the run goes on to see what comes after)
std::string walkScenario(const std::string& tag, double duration) {
  const fs::path dir = ts::launchFolder(tag + "_scenario");
  fs::create_directories(dir);
  const fs::path out = dir / "walk_forward.yaml";
  std::string text =
      ts::readFile(std::string(STRIDE_SOURCE_DIR) + "/deploy/scenarios/walk_forward.yaml");
  text = std::regex_replace(text, std::regex("stop_on_fall: true"), "stop_on_fall: false");
  text = std::regex_replace(text, std::regex("\nduration: [0-9.]+"),
                            "\nduration: " + std::to_string(duration));
  text = std::regex_replace(text, std::regex("\nmode: lockstep"), "\nmode: realtime");
  std::ofstream(out) << text;
  return out.string();
}

// deploy/launch.sh in the background; `after_s` of wall time after the controller began tracking
// plans (the walk began), `signal` goes to the victim's pid from launch.pids; then the launcher
// is waited for.
KillRun launchAndSignal(const std::string& tag, int domain, const std::string& scenario,
                        const std::string& args, const std::string& victim,
                        const std::string& signal, double after_s) {
  KillRun r;
  r.folder = ts::launchFolder(tag);
  fs::remove_all(r.folder);
  fs::create_directories(r.folder);
  const std::string src = STRIDE_SOURCE_DIR, bin = std::string(STRIDE_BINARY_DIR) + "/bin";
  const fs::path logs = r.folder / "logs";
  const std::string launch = src + "/deploy/launch.sh --services plant,mpc,wbc --dds fast " +
                             "--domain " + std::to_string(domain) + " --bin " + bin + " --logs " +
                             logs.string() + " --scenario " + scenario +
                             " --arg plant=--log-dir=" + (r.folder / "run").string() + " " + args +
                             " > " + (r.folder / "launch.out").string() + " 2>&1";
  char kill_part[1024];
  std::snprintf(kill_part, sizeof kill_part,
                " & L=$!; for i in $(seq 1200); do grep -qs -- '-> tracking' %s && break; "
                "sleep 0.1; done; sleep %.1f; P=$(awk '$1==\"%s\" {p=$2} END {print p}' %s); "
                "[ -n \"$P\" ] && kill -%s \"$P\"; wait $L",
                (logs / "wbc.log").c_str(), after_s, victim.c_str(), (logs / "launch.pids").c_str(),
                signal.c_str());
  const std::string cmd =
      "bash -c '" + std::regex_replace(launch + kill_part, std::regex("'"), "'\\''") + "'";
  r.exit_status = std::system(cmd.c_str());
  r.launch_log = ts::readFile((logs / "launch.log").string());
  r.plant_log = ts::readFile((logs / "plant.log").string());
  r.wbc_log = ts::readFile((logs / "wbc.log").string());
  r.mpc_log = ts::readFile((logs / "mpc.log").string());
  r.launch_summary = ts::readJson((logs / "launch_summary.json").string());
  r.summary = ts::readJson((r.folder / "run" / "walk_forward_summary.json").string());
  if (!r.summary.is_null()) r.csv = ts::readCsv(r.summary["csv"].get<std::string>());
  return r;
}

// The events of one service in the launcher's run summary that are exits.
std::vector<nlohmann::json> exitsOf(const nlohmann::json& launch_summary, const std::string& svc) {
  std::vector<nlohmann::json> out;
  if (!launch_summary.contains("services") || !launch_summary["services"].contains(svc)) return out;
  for (const auto& e : launch_summary["services"][svc]["events"])
    if (e["event"] == "exit") out.push_back(e);
  return out;
}

// Realtime is judged only when the plant kept real time (test_plan_loss.cpp, docs/walking.md).
bool keptRealTime(const nlohmann::json& s) {
  const double rtf = s["real_time_factor"].get<double>();
  if (rtf >= 0.85) return true;
  std::cout << "the plant kept only " << rtf << " of real time (machine load): realtime cannot be "
            << "judged; deadline misses " << s["deadline_misses"].dump() << "\n";
  return false;
}

std::size_t after(const std::string& log, const std::string& what, std::size_t from = 0) {
  return from == std::string::npos ? std::string::npos : log.find(what, from);
}

TEST(ServiceKill, RealtimeWbcKilledMidWalkThePlantHoldsThenDampsAndTheControllerComesBack) {
  // 14 s of sim time at 0.4 m/s; SIGSEGV (a crash) to the controller 3 s of wall time into the
  // walk; the launcher restarts it after 1 s
  const double kDuration = 14.0;
  const KillRun r = launchAndSignal(
      "service_kill_wbc", kWbcKillDomain, walkScenario("service_kill_wbc", kDuration),
      "--restart wbc=on-failure:1 --restart-backoff 1:1", "wbc", "SEGV", 3.0);
  ASSERT_EQ(r.exit_status, 0) << r.launch_log;
  const auto& s = r.summary;
  ASSERT_FALSE(s.is_null()) << r.plant_log;
  EXPECT_EQ(s["mode"].get<std::string>(), "realtime");
  EXPECT_EQ(s["end_reason"].get<std::string>(), "duration");
  std::cout << "fell: " << s["fell"].dump() << " at " << s["fall_time_s"].dump()
            << " s; real-time factor " << s["real_time_factor"].dump() << "\n";

  // the launcher saw the crash, said how it ended, and restarted the controller once
  EXPECT_TRUE(std::regex_search(
      r.launch_log,
      std::regex("wbc \\(pid [0-9]+\\) exited on its own: killed by SIGSEGV after [0-9.]+ s; "
                 "restart policy on-failure: restart 1 of 1 in a row, in 1 s")))
      << r.launch_log;
  EXPECT_NE(r.launch_log.find("restarted wbc (pid"), std::string::npos) << r.launch_log;
  const auto exits = exitsOf(r.launch_summary, "wbc");
  ASSERT_EQ(exits.size(), 2u) << r.launch_summary.dump(1);
  EXPECT_EQ(exits[0]["signal"], "SIGSEGV");
  EXPECT_EQ(exits[0]["action"], "restart");
  EXPECT_EQ(exits[1]["action"], "stopped");
  EXPECT_EQ(r.launch_summary["services"]["wbc"]["starts"], 2);

  // no NaN anywhere in the plant's log, and every applied torque within its URDF limit, at every
  // tick: before the kill, on the held command, on the damping, and under the new controller
  const auto& robot = ts::robotModel();
  const auto& names = robot.jointNames();
  const Eigen::VectorXd& effort = robot.jointEffortLimits();
  ASSERT_GT(r.csv.rows.size(), static_cast<std::size_t>(0.9 * kDuration / 0.001));
  std::size_t non_finite = 0, over = 0;
  double worst = 0.0;
  for (const auto& row : r.csv.rows)
    for (double x : row) non_finite += !std::isfinite(x);
  for (std::size_t j = 0; j < names.size(); ++j) {
    for (double tau : r.csv.values("tau_" + names[j])) {
      over += std::abs(tau) > effort(static_cast<Eigen::Index>(j)) * (1.0 + 1e-9);
      worst = std::max(worst, std::abs(tau) / effort(static_cast<Eigen::Index>(j)));
    }
  }
  EXPECT_EQ(non_finite, 0u) << "non-finite cells in " << r.summary["csv"];
  EXPECT_EQ(over, 0u) << "torques over the effort limit";
  std::cout << r.csv.rows.size() << " ticks, largest |tau|/effort " << worst << "\n";

  if (!keptRealTime(s)) GTEST_SKIP();
  // the plant held the last command for at most its grace period (50 ms, deploy default), then
  // damped the joints until the restarted controller's first command; logged and in its summary
  const auto& gaps = s["realtime_command_gaps"];
  ASSERT_GE(gaps["count"].get<int>(), 1) << s.dump(1);
  nlohmann::json kill_gap;
  double longest = -1.0;
  for (const auto& g : gaps["gaps"]) {
    const double end = g["back_at_s"].is_null() ? kDuration : g["back_at_s"].get<double>();
    if (end - g["held_from_s"].get<double>() > longest) {
      longest = end - g["held_from_s"].get<double>();
      kill_gap = g;
    }
  }
  const double held =
      kill_gap["damping_from_s"].get<double>() - kill_gap["held_from_s"].get<double>();
  std::cout << "the kill's gap: " << kill_gap.dump() << "; held " << held << " s\n";
  EXPECT_GT(held, 0.0) << "the last command was held before the damping";
  EXPECT_LE(held, 0.05 + 0.003) << "held no longer than the grace period (sim time <= wall time)";
  ASSERT_FALSE(kill_gap["back_at_s"].is_null()) << "the restarted controller commanded again";
  EXPECT_GT(kill_gap["wall_s"].get<double>(), 1.0) << "at least the launcher's back-off";
  EXPECT_LT(kill_gap["back_at_s"].get<double>(), kDuration - 1.0);
  const auto hold = after(r.plant_log, "missed its deadline");
  const auto damp = after(r.plant_log, "stale beyond the grace period", hold);
  EXPECT_NE(damp, std::string::npos) << r.plant_log;
  EXPECT_NE(after(r.plant_log, "JointCommand back at t = ", damp), std::string::npos)
      << r.plant_log;
  // the controller's second life: it started, read states and commanded
  const auto second =
      after(r.wbc_log, "stride-wbc: running on", after(r.wbc_log, "running on") + 1);
  EXPECT_NE(second, std::string::npos) << r.wbc_log;
  EXPECT_NE(after(r.wbc_log, "mode starting ->", second), std::string::npos) << r.wbc_log;
}

TEST(ServiceKill, RealtimePlantKilledTheOthersDegradeStopCleanlyAndWalkAgainOnANewPlant) {
  // 10 s of sim time per plant run; SIGKILL to the plant 3 s of wall time into the walk; the
  // launcher restarts it after 2 s; the new plant runs its scenario from the start, the others
  // start over with it; its end (exit 0) stops the run: the others get SIGTERM
  const double kDuration = 10.0;
  const KillRun r = launchAndSignal(
      "service_kill_plant", kPlantKillDomain, walkScenario("service_kill_plant", kDuration),
      "--restart plant=on-failure:1 --restart-backoff 2:2 --grace 10", "plant", "KILL", 3.0);
  EXPECT_EQ(r.exit_status, 0) << r.launch_log;
  // the launcher: the kill, the restart, the new plant's clean end, the others stopped cleanly
  EXPECT_TRUE(std::regex_search(
      r.launch_log, std::regex("plant \\(pid [0-9]+\\) exited on its own: killed by SIGKILL after "
                               "[0-9.]+ s; restart policy on-failure: restart 1 of 1 in a row")))
      << r.launch_log;
  EXPECT_NE(r.launch_log.find("a clean exit is not restarted; stopping the others"),
            std::string::npos)
      << r.launch_log;
  EXPECT_EQ(r.launch_log.find("ignored SIGTERM"), std::string::npos) << r.launch_log;
  const auto plant = exitsOf(r.launch_summary, "plant");
  ASSERT_EQ(plant.size(), 2u) << r.launch_summary.dump(1);
  EXPECT_EQ(plant[0]["signal"], "SIGKILL");
  EXPECT_EQ(plant[1]["exit_status"], 0);
  EXPECT_EQ(plant[1]["action"], "stop_run");
  for (const std::string svc : {"wbc", "mpc"}) {
    // each ran through both plants (one start), and exited 0 on the launcher's SIGTERM, within
    // its grace period (no SIGKILL: "ignored SIGTERM" above)
    const auto e = exitsOf(r.launch_summary, svc);
    ASSERT_EQ(e.size(), 1u) << svc << " " << r.launch_summary.dump(1);
    EXPECT_EQ(r.launch_summary["services"][svc]["starts"], 1) << svc;
    EXPECT_EQ(e[0]["action"], "stopped") << svc;
    EXPECT_EQ(e[0]["exit_status"], 0) << svc << " " << e[0].dump();
    // (the grace is wall time: not bounded tighter than the launcher's 10 s here; measured
    // 1.7 and 3.2 s from the plant's end at a load of 19)
    const double stop_s = e[0]["at_s"].get<double>() - plant[1]["at_s"].get<double>();
    std::cout << svc << " stopped " << stop_s << " s after the plant's end\n";
  }
  // while the plant was gone: the controller damped (SAFE_STOP: damping is all it commands), the
  // MPC went DEGRADED; both kept running
  const auto stale = after(r.wbc_log, "-> state_stale at t = ");
  EXPECT_NE(stale, std::string::npos) << r.wbc_log;
  EXPECT_NE(after(r.wbc_log, "RobotState stale: joint damping", stale), std::string::npos);
  const auto mpc_stale = after(r.mpc_log, "degraded: RobotState stale");
  EXPECT_NE(mpc_stale, std::string::npos) << r.mpc_log;
  // the new plant: both started over with it and went back to OK, and the robot walked again
  // (OK: standing or tracking; at a load of 19 it tracked 0.85 s into the new run)
  const auto wbc_new = after(r.wbc_log, "a new plant run (tick ", stale);
  ASSERT_NE(wbc_new, std::string::npos) << r.wbc_log;
  EXPECT_TRUE(std::regex_search(r.wbc_log.substr(wbc_new), std::regex("-> (standing|tracking)")))
      << r.wbc_log;
  const auto mpc_new = after(r.mpc_log, "a new plant run (tick ", mpc_stale);
  ASSERT_NE(mpc_new, std::string::npos) << r.mpc_log;
  EXPECT_NE(after(r.mpc_log, "healthy", mpc_new), std::string::npos) << r.mpc_log;
  const auto& s = r.summary;  // the new plant's
  ASSERT_FALSE(s.is_null()) << r.plant_log;
  EXPECT_EQ(s["end_reason"].get<std::string>(), "duration");
  if (!keptRealTime(s)) GTEST_SKIP();
  // it walked on the new plant: steps; a fall is reported, not judged (realtime walking on this
  // shared machine falls now and then without any kill: docs/walking.md; 1 of 3 runs here, at
  // 5.2 s of the new run at 0.89 of real time)
  EXPECT_GT(s["gait"]["steps"].get<int>(), 4) << s["gait"].dump();
  std::cout << "on the new plant: fell " << s["fell"].dump() << " at " << s["fall_time_s"].dump()
            << " s, steps " << s["gait"]["steps"].dump() << "\n";
  if (s["fell"].get<bool>()) return;
  const double vx = ts::mean(r.csv.values("com_vx", 3.0, kDuration));
  EXPECT_NEAR(vx, 0.4, 0.06) << "walking on the new plant";
  std::cout << "forward speed on the new plant (3-" << kDuration << " s): " << vx
            << " m/s; real-time factor " << s["real_time_factor"].dump() << "\n";
}

}  // namespace
