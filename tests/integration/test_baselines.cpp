// The paper's two baselines on the full robot (issue #13): stride-wmg (Herdt et al. 2010) and
// stride-hlip (Xiong & Ames 2022) as the planner process, tracked by the same stride-wbc with the
// same gains as the MPC, beside stride-plant, over DDS in lockstep (each run in a network namespace
// of its own when the test may make one). Each walks the paper's 0.4 m/s for 20 s; under the
// paper's push while stepping in place (Figs. 2 and 4) both fall, as the paper reports (the MPC's
// survival is walking.SurvivesThePapersPushWhileStepping).
//
// Bounds: about twice the measured values (docs/experiments.md), or the criteria.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "stride/bus/test_domains.hpp"
#include "stride/test_support/run_log.hpp"

namespace {

namespace ts = stride::test_support;
// without a network namespace of their own the runs share the planners' spare domain
constexpr int kDomain = stride::bus::test_domains::kPlanners.last;

ts::LaunchRun run(const std::string& planner, const std::string& scenario, const std::string& dds) {
  return ts::launch({.services = "plant,wbc," + planner,
                     .dds = dds,
                     .domain = kDomain,
                     .scenario = scenario,
                     .tag = "baseline_" + planner + "_" + scenario,
                     .extra = {},
                     .own_network = true});
}

// the number after a key in a service's log line, e.g. "... failed plans 0 ..."
long countAfter(const std::string& log, const std::string& what) {
  const auto at = log.rfind(what + " ");
  if (at == std::string::npos) return -1;
  return std::stol(log.substr(at + what.size() + 1));
}

// the number before a key, e.g. "... 12 QP failures ..."
long countBefore(const std::string& log, const std::string& what) {
  const auto at = log.rfind(" " + what);
  if (at == std::string::npos) return -1;
  const auto start = log.rfind(' ', at - 1);
  return std::stol(log.substr(start + 1, at - start - 1));
}

struct Expected {
  double vx_low, vx_high;  // m/s, mean over the last 10 s
  double max_tilt;         // rad, |roll| and |pitch| after 2 s
};

void expectWalksTwentySeconds(const std::string& planner, const std::string& dds,
                              const Expected& e) {
  const ts::LaunchRun r = run(planner, "walk_forward", dds);
  const auto& s = r.summary;
  ASSERT_FALSE(s.is_null());
  EXPECT_FALSE(s["fell"].get<bool>()) << s.dump(2);
  EXPECT_EQ(s["end_reason"].get<std::string>(), "duration");
  EXPECT_DOUBLE_EQ(s["sim_time_s"].get<double>(), 20.0);
  const auto v = s["velocity"]["achieved_vx_vy_yaw_rate"].get<std::vector<double>>();
  EXPECT_GE(v[0], e.vx_low) << s["velocity"].dump();
  EXPECT_LE(v[0], e.vx_high) << s["velocity"].dump();
  EXPECT_LE(std::abs(v[1]), 0.02);
  EXPECT_LE(std::abs(v[2]), 0.02);
  const ts::CsvTable log = ts::readCsv(s["csv"].get<std::string>());
  double tilt = 0.0;
  for (const char* col : {"roll", "pitch"})
    for (double x : log.values(col, 2.0)) tilt = std::max(tilt, std::abs(x));
  EXPECT_LE(tilt, e.max_tilt) << "max |roll|, |pitch| after 2 s";
  EXPECT_LE(s["touchdown_impacts"]["max_peak_force_body_weights"].get<double>(), 2.2);
  EXPECT_LE(s["max_torso_height_deviation_after_1s_m"].get<double>(), 0.015);
  EXPECT_EQ(s["slips"].get<int>(), 0);
  const auto& g = s["gait"];
  EXPECT_GE(g["steps"].get<int>(), 48) << g.dump();  // 50 measured: every 0.38 s after 0.8 s
  EXPECT_EQ(g["forced_touchdowns"].get<int>(), 0) << g.dump();
  EXPECT_EQ(g["late_touchdowns"].get<int>(), 0) << g.dump();
  EXPECT_LE(g["median_foot_placement_error_m"].get<double>(), 0.012) << g.dump();
  // every plan the controller got was solved, fresh, from this planner
  const auto& plans = s["plans"];
  EXPECT_GE(plans["count"].get<int>(), 990) << plans.dump();  // 50 Hz of sim time
  EXPECT_EQ(plans["not_solved"].get<int>(), 0) << plans.dump();
  EXPECT_EQ(plans["degraded"].get<int>(), 0) << plans.dump();
  const std::string planner_log = ts::readFile((r.folder / "logs" / (planner + ".log")).string());
  EXPECT_EQ(countAfter(planner_log, "failed plans"), 0) << planner_log;
  EXPECT_GE(countAfter(planner_log, "plans out"), 990) << planner_log;
  const std::string wbc_log = ts::readFile((r.folder / "logs" / "wbc.log").string());
  const std::string wbc_tail = wbc_log.substr(wbc_log.size() > 600 ? wbc_log.size() - 600 : 0);
  EXPECT_EQ(countBefore(wbc_log, "QP failures"), 0) << wbc_tail;
  EXPECT_EQ(countBefore(wbc_log, "QP hand-overs"), 0) << wbc_tail;
  EXPECT_EQ(countBefore(wbc_log, "plan-wait timeouts"), 0) << wbc_tail;
  EXPECT_EQ(countBefore(wbc_log, "plan losses"), 0) << wbc_tail;
  // its only fallback cycles: joint damping before its first state and clock (start-up)
  EXPECT_EQ(countBefore(wbc_log, "fallback cycles"),
            countBefore(wbc_log, "damping cycles before the first state and clock"))
      << wbc_tail;
  EXPECT_EQ(s["invalid_commands"].get<int>(), 0);
}

// measured (lockstep; the same on both vendors, and in stride-sim): WMG 0.398 m/s, tilt 0.060 rad;
// H-LIP 0.364 m/s, tilt 0.083 rad; impacts 1.59 / 1.63 body weights; height within 7 mm; foot
// placement median 6 mm; 50 on-time touchdowns each
TEST(Baselines, WmgWalksThePapersSpeedForTwentySeconds) {
  expectWalksTwentySeconds("wmg", "fast", {.vx_low = 0.38, .vx_high = 0.42, .max_tilt = 0.12});
}

TEST(Baselines, HlipWalksThePapersSpeedForTwentySeconds) {
  // H-LIP's velocity sits 9 % under the command (its deadbeat step on the pendulum's pre-impact
  // state, on a robot that is not a pendulum): within the 15 %
  expectWalksTwentySeconds("hlip", "cyclone,plant=fast",
                           {.vx_low = 0.34, .vx_high = 0.42, .max_tilt = 0.16});
}

TEST(Baselines, BothFallUnderThePapersPushWhileStepping) {
  // Fx = -50 N, tau_y = +20 N m about the whole-body CoM from 1.0 s for 2.5 s; measured: WMG falls
  // at 3.49 s with the torso pitched 1.23 rad (the paper: about 1.3 rad), H-LIP at 4.80 s, 0.98 rad
  for (const std::string planner : {"wmg", "hlip"}) {
    const ts::LaunchRun r = run(planner, "push_paper_stepping", "fast");
    const auto& s = r.summary;
    ASSERT_FALSE(s.is_null()) << planner;
    EXPECT_TRUE(s["fell"].get<bool>()) << planner << ": " << s.dump(2);
    EXPECT_GT(s["fall_time_s"].get<double>(), 1.5) << planner << ": it stepped until the push";
    EXPECT_GT(s["max_abs_pitch_rad"].get<double>(), 0.8) << planner << ": it falls pitching";
    EXPECT_GE(s["gait"]["steps"].get<int>(), 1) << planner;
  }
}

}  // namespace
