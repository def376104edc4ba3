// The walking criteria of the closed-loop tests over DDS (docs/walking.md): what a locomotion
// engineer checks on a run of plant, MPC and whole-body controller started by launch() (no fall,
// velocity tracking, a level torso, soft touchdowns, foot placement, and the services' failure
// counters from their last lines). The one-host walks (tests/integration/test_walking.cpp), the
// walk with the MPC on another host and the secure walk (test_remote_walking.cpp) use the same.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "stride/test_support/files.hpp"
#include "stride/test_support/run_log.hpp"

namespace stride::test_support {

struct WalkChecks {
  double vx{0.0}, vy{0.0}, yaw_rate{0.0};
  double velocity_tolerance{0.05};  // relative, on the commanded components (1.5 %)
  // the defaults are the forward walk's: about twice its measured values (docs/walking.md)
  double max_tilt{0.08};               // rad, |roll| and |pitch| after 2 s (0.048-0.056)
  double max_pitch{0.07};              // rad, |pitch| after 2 s (0.033)
  double max_height_deviation{0.012};  // m, torso after 1 s (5-6 mm)
  double max_placement{0.012};         // m, median foot placement error (6.0 mm)
  bool check_placement{true};
};

// the number before the first `what` in a service's "stopped:" line; -1 if absent
inline long stoppedCount(const std::string& log, const std::string& service,
                         const std::string& what) {
  const auto line_at = log.rfind(service + ": stopped:");
  if (line_at == std::string::npos) return -1;
  const std::string line = log.substr(line_at, log.find('\n', line_at) - line_at);
  const auto at = line.find(" " + what);
  if (at == std::string::npos) return -1;
  const auto start = line.rfind(' ', at - 1);
  return std::stol(line.substr(start + 1, at - start - 1));
}

inline void expectNoControllerFailures(const LaunchRun& run) {
  const std::string wbc = readFile((run.folder / "logs" / "wbc.log").string());
  const std::string mpc = readFile((run.folder / "logs" / "mpc.log").string());
  const std::string wbc_tail = wbc.substr(wbc.size() > 600 ? wbc.size() - 600 : 0);
  for (const char* counter : {"QP failures", "QP hand-overs", "rejected,", "stale plans rejected",
                              "plan-wait timeouts", "plan losses"})
    EXPECT_EQ(stoppedCount(wbc, "stride-wbc", counter), 0) << counter << "\n" << wbc_tail;
  // stride-wbc starts before the plant: its only fallback cycles are damping before its first
  // state and clock
  EXPECT_EQ(stoppedCount(wbc, "stride-wbc", "fallback cycles"),
            stoppedCount(wbc, "stride-wbc", "damping cycles before the first state and clock"))
      << wbc_tail;
  const std::string mpc_tail = mpc.substr(mpc.size() > 600 ? mpc.size() - 600 : 0);
  // (its "fallbacks" are not asserted: over DDS they depend on the wall clock, 0-53 per run)
  for (const char* counter : {"solver failures", "rejected"})
    EXPECT_EQ(stoppedCount(mpc, "stride-mpc", counter), 0) << counter << "\n" << mpc_tail;
  EXPECT_EQ(run.summary["invalid_commands"].get<int>(), 0);
  const auto& plans = run.summary["plans"];
  EXPECT_GT(plans["count"].get<int>(), 0);
  EXPECT_EQ(plans["not_solved"].get<int>(), 0) << plans.dump();
  EXPECT_EQ(plans["degraded"].get<int>(), 0) << plans.dump();
}

inline void expectWalks(const LaunchRun& run, const WalkChecks& c) {
  const auto& s = run.summary;
  ASSERT_FALSE(s.is_null());
  EXPECT_FALSE(s["fell"].get<bool>()) << s.dump(2);
  EXPECT_EQ(s["end_reason"].get<std::string>(), "duration");
  // velocity over the summary's window (the last 10 s, after the first second)
  const auto& v = s["velocity"];
  const auto achieved = v["achieved_vx_vy_yaw_rate"].get<std::vector<double>>();
  const double cmd[3] = {c.vx, c.vy, c.yaw_rate};
  for (int i = 0; i < 3; ++i) {
    if (std::abs(cmd[i]) > 0.0) {
      EXPECT_NEAR(achieved[static_cast<std::size_t>(i)], cmd[i],
                  c.velocity_tolerance * std::abs(cmd[i]))
          << "component " << i << " of " << v.dump();
    }
  }
  // a level torso after the first 2 s (from the log: the summary's maxima start at 1 s)
  const CsvTable log = readCsv(s["csv"].get<std::string>());
  double tilt = 0.0;
  for (const char* col : {"roll", "pitch"})
    for (double x : log.values(col, 2.0)) tilt = std::max(tilt, std::abs(x));
  EXPECT_LE(tilt, c.max_tilt) << "max |roll|, |pitch| after 2 s";
  double pitch = 0.0;
  for (double x : log.values("pitch", 2.0)) pitch = std::max(pitch, std::abs(x));
  EXPECT_LE(pitch, c.max_pitch) << "max |pitch| after 2 s";
  // soft touchdowns and a held torso height
  const double weight_multiple =
      s["touchdown_impacts"]["max_peak_force_body_weights"].get<double>();
  EXPECT_LE(weight_multiple, 2.5) << s["touchdown_impacts"].dump();
  EXPECT_LE(s["max_torso_height_deviation_after_1s_m"].get<double>(), c.max_height_deviation);
  EXPECT_EQ(s["slips"].get<int>(), 0);
  const auto& g = s["gait"];
  EXPECT_GT(g["steps"].get<int>(), 0);
  EXPECT_EQ(g["forced_touchdowns"].get<int>(), 0) << g.dump();
  if (c.check_placement) {
    EXPECT_LE(g["median_foot_placement_error_m"].get<double>(), c.max_placement) << g.dump();
  }
  expectNoControllerFailures(run);
}

}  // namespace stride::test_support
