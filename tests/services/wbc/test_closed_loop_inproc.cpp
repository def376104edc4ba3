// Closed loop inside one process over the in-process bus: the real plant service (ODE, lockstep)
// and the real stride-wbc service loop in two threads. Asserts from the run's summary and log that
// the robot stands as the task-space controller holds it (standing_criterion.hpp: pitch, roll,
// torso height, CoM and base drift), that a 20 N push at the torso for 0.2 s in x and in y is
// survived with a bounded tilt and recovered from, and the controller's counters (no QP failure,
// no hand-over, no fallback cycle, nothing rejected). A joint PD on the nominal posture, the
// plant's stand-in controller, must fail the standing criterion (the check of the check).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <thread>
#include <vector>

#include "closed_loop.hpp"
#include "run.hpp"
#include "service.hpp"  // the plant's runPlantService
#include "standing_criterion.hpp"
#include "stride/model/model.hpp"
#include "stride/plant/scenario.hpp"
#include "stride/test_support/robot.hpp"
#include "stride/wbc/settings.hpp"

namespace {

namespace fs = std::filesystem;
using stride::wbc::testing::readCsv;
using stride::wbc::testing::readJson;
using stride::wbc::testing::standsLikeTheController;

struct Outcome {
  nlohmann::json summary;
  double com_drift{1e9};  // max horizontal CoM distance from its start (m), from the summary
  stride::wbc::RunReport wbc;
};

stride::plant::Scenario standingScenario(const std::string& scenario_yaml_extra, double duration_s,
                                         const std::string& tag) {
  const std::string base = std::string(STRIDE_SOURCE_DIR) + "/deploy/scenarios/stand_flat.yaml";
  std::ifstream in(base);
  std::stringstream text;
  text << in.rdbuf();
  stride::plant::Scenario scenario =
      stride::plant::parseScenario(text.str() + scenario_yaml_extra, base);
  scenario.duration = duration_s;
  scenario.mode = stride::plant::RunMode::kLockstep;
  const fs::path folder = fs::temp_directory_path() / ("stride_wbc_closed_loop_" + tag);
  fs::remove_all(folder);
  fs::create_directories(folder);
  scenario.log.folder = folder.string();
  return scenario;
}

Outcome runClosedLoop(const std::string& scenario_yaml_extra, double duration_s,
                      const std::string& tag) {
  const stride::plant::Scenario scenario = standingScenario(scenario_yaml_extra, duration_s, tag);
  const fs::path folder = scenario.log.folder;
  Outcome out;
  const auto& robot = stride::test_support::robotModel();
  auto participant = stride::bus::makeParticipant(
      {.vendor = stride::bus::Vendor::kInproc, .domain_id = 0, .name = "closed_loop"});
  std::atomic<bool> stop_wbc{false};
  stride::wbc::RunOptions wbc_options;
  wbc_options.settings =
      stride::wbc::loadTscSettings(std::string(STRIDE_SOURCE_DIR) + "/deploy/config/tsc.yaml");
  wbc_options.settings.safety.qp_dump_dir = folder.string();
  wbc_options.stop = &stop_wbc;
  wbc_options.quiet = true;
  wbc_options.report = &out.wbc;
  std::thread wbc([&] { stride::wbc::runWbcService(wbc_options, robot, *participant); });
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // readers up before the first state
  stride::plant::ServiceOptions plant_options{.scenario = scenario, .stop = nullptr, .quiet = true};
  const int plant_exit = stride::plant::runPlantService(plant_options, robot, *participant);
  stop_wbc = true;
  wbc.join();
  EXPECT_EQ(plant_exit, 0) << "plant service exit code";

  const fs::path summary = folder / (scenario.name + "_summary.json");
  EXPECT_TRUE(fs::exists(summary)) << summary;
  if (!fs::exists(summary)) return out;
  out.summary = readJson(summary.string());
  out.com_drift = out.summary["max_com_drift_m"].get<double>();
  return out;
}

// what every closed-loop run of the controller must show: each state answered, nothing failed,
// handed over, fallen back on or rejected
void expectCleanController(const Outcome& out) {
  const auto ticks = out.summary["ticks"].get<std::uint64_t>();
  EXPECT_GE(out.wbc.messages_in, ticks) << "a state per tick";
  EXPECT_GE(out.wbc.messages_out, ticks) << "a command per state";
  EXPECT_EQ(out.wbc.qp_failures, 0u);
  EXPECT_EQ(out.wbc.qp_hand_overs, 0u) << "docs/wbc.md: 0 in every closed-loop test";
  // the only fallback cycles: joint damping while the wbc thread waited for the plant's first
  // state and clock (the wbc starts first; until the clock says lockstep, the wall clock says its
  // state is stale)
  EXPECT_EQ(out.wbc.fallback_cycles, out.wbc.start_up_damping);
  EXPECT_EQ(out.wbc.rejected_invalid, 0u);
  EXPECT_EQ(out.wbc.plan_wait_timeouts, 0u);
  // the plant's side: every command valid (its QoS deadline misses are wall-clock counts, even on
  // the in-process bus: 0 on an idle machine, 2-4 under 4 busy loops; not asserted)
  EXPECT_EQ(out.summary["invalid_commands"].get<std::uint64_t>(), 0u) << out.summary.dump(2);
}

TEST(WbcClosedLoopInproc, StandsInLockstep) {
  const Outcome out = runClosedLoop("", 3.0, "stand");
  ASSERT_FALSE(out.summary.is_null());
  EXPECT_NEAR(out.summary["sim_time_s"].get<double>(), 3.0, 0.01);
  EXPECT_TRUE(standsLikeTheController(out.summary));
  expectCleanController(out);
}

TEST(WbcClosedLoopInproc, TheStandingCriterionRefusesAJointPdStandIn) {
  // the plant's own joint PD on the nominal posture (stride-plant --joint-pd 400,8), no controller
  stride::plant::Scenario scenario = standingScenario("", 3.0, "stand_joint_pd");
  const auto& robot = stride::test_support::robotModel();
  const stride::plant::ServiceOptions options{.scenario = scenario, .stop = nullptr, .quiet = true};
  ASSERT_EQ(stride::plant::runStandaloneJointPd(options, robot, 400.0, 8.0), 0);
  const auto summary =
      readJson((fs::path(scenario.log.folder) / (scenario.name + "_summary.json")).string());
  ASSERT_FALSE(summary.is_null());
  // it stands (so the refusal is the criterion's, not a fall) and the criterion says no
  EXPECT_FALSE(summary["fell"].get<bool>()) << summary.dump(2);
  EXPECT_FALSE(standsLikeTheController(summary));
}

TEST(WbcClosedLoopInproc, SurvivesA20NPushInXAndInY) {
  const Outcome out = runClosedLoop(
      "disturbances:\n"
      "  - {start: 0.5, duration: 0.2, force: [20.0, 0.0, 0.0], torque: [0.0, 0.0, 0.0]}\n"
      "  - {start: 1.5, duration: 0.2, force: [0.0, 20.0, 0.0], torque: [0.0, 0.0, 0.0]}\n",
      3.0, "push");
  ASSERT_FALSE(out.summary.is_null());
  const auto& s = out.summary;
  EXPECT_FALSE(s["fell"].get<bool>()) << s.dump(2);
  EXPECT_EQ(s["end_reason"].get<std::string>(), "duration");
  // during the pushes: the 20 N pushes add nothing to the standing reference's own pitch
  // transient (7.2e-3 rad at 0.2 s); measured: CoM drift 0.0211 m, roll 7.4e-3 rad (the y push),
  // torso 1.4 mm below its start
  EXPECT_LT(out.com_drift, 0.03) << "CoM drift (m)";
  EXPECT_LT(s["max_abs_pitch_rad"].get<double>(), 0.015) << "max |pitch| (rad)";
  EXPECT_LT(s["max_abs_roll_rad"].get<double>(), 0.015) << "max |roll| (rad)";
  EXPECT_LT(s["initial_torso_height_m"].get<double>() - s["min_torso_height_m"].get<double>(),
            0.003)
      << "torso sink (m)";
  // recovered 0.8 s after the second push ends: still, level and at the standing height
  // (measured after 2.5 s: base within 0.85 mm, |pitch| 6.9e-3 rad, |roll| 6.4e-3 rad and
  // decaying, torso 1.3 mm below its start)
  const auto log = readCsv(s["csv"].get<std::string>());
  const int it = log.column("time"), ip = log.column("pitch"), ir = log.column("roll"),
            ih = log.column("torso_height"), ix = log.column("base_x"), iy = log.column("base_y");
  double tilt = 0.0, sink = 0.0, moved = 0.0;
  const double h0 = s["initial_torso_height_m"].get<double>();
  const std::vector<double>* at_2p5 = nullptr;
  for (const auto& row : log.rows) {
    if (row[it] < 2.5) continue;
    if (!at_2p5) at_2p5 = &row;
    tilt = std::max({tilt, std::abs(row[ip]), std::abs(row[ir])});
    sink = std::max(sink, h0 - row[ih]);
    moved = std::max(moved, std::hypot(row[ix] - (*at_2p5)[ix], row[iy] - (*at_2p5)[iy]));
  }
  ASSERT_NE(at_2p5, nullptr);
  EXPECT_LT(tilt, 0.014) << "max |pitch|, |roll| after 2.5 s (rad)";
  EXPECT_LT(sink, 0.0026) << "torso below its start after 2.5 s (m)";
  EXPECT_LT(moved, 0.002) << "base motion after 2.5 s (m)";
  expectCleanController(out);
}

}  // namespace
