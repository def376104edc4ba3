// Closed loop inside one process over the in-process bus: the real plant service (ODE, lockstep)
// and the real stride-wbc service loop in two threads. Asserts from the run's summary and log that
// the robot stands (no fall, torso height kept) with a small CoM drift, and that a 20 N push at the
// torso for 0.2 s in x and in y is survived.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <thread>

#include "closed_loop.hpp"
#include "run.hpp"
#include "service.hpp"  // the plant's runPlantService
#include "stride/model/model.hpp"
#include "stride/plant/scenario.hpp"
#include "stride/test_support/robot.hpp"
#include "stride/wbc/settings.hpp"

namespace {

namespace fs = std::filesystem;
using stride::wbc::testing::readJson;

struct Outcome {
  nlohmann::json summary;
  double com_drift{1e9};  // max horizontal CoM distance from its start (m), from the summary
};

Outcome runClosedLoop(const std::string& scenario_yaml_extra, double duration_s,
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
  std::thread wbc([&] { stride::wbc::runWbcService(wbc_options, robot, *participant); });
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // readers up before the first state
  stride::plant::ServiceOptions plant_options{.scenario = scenario, .stop = nullptr, .quiet = true};
  const int plant_exit = stride::plant::runPlantService(plant_options, robot, *participant);
  stop_wbc = true;
  wbc.join();
  EXPECT_EQ(plant_exit, 0) << "plant service exit code";

  Outcome out;
  const fs::path summary = folder / (scenario.name + "_summary.json");
  EXPECT_TRUE(fs::exists(summary)) << summary;
  if (!fs::exists(summary)) return out;
  out.summary = readJson(summary.string());
  out.com_drift = out.summary["max_com_drift_m"].get<double>();
  return out;
}

TEST(WbcClosedLoopInproc, StandsInLockstep) {
  const Outcome out = runClosedLoop("", 3.0, "stand");
  ASSERT_FALSE(out.summary.is_null());
  EXPECT_FALSE(out.summary["fell"].get<bool>()) << out.summary.dump(2);
  EXPECT_NEAR(out.summary["sim_time_s"].get<double>(), 3.0, 0.01);
  EXPECT_EQ(out.summary["end_reason"].get<std::string>(), "duration");
  // the standing reference moves the CoM over the centre of the heel/toe points, about 2 cm
  // behind where the nominal posture puts it; beyond that it must not wander
  EXPECT_LT(out.com_drift, 0.03) << "CoM drift (m)";
  EXPECT_GT(out.summary["min_torso_height_m"].get<double>(), 0.55);
  EXPECT_LT(out.summary["max_abs_pitch_rad"].get<double>(), 0.05);
  EXPECT_LT(out.summary["max_abs_roll_rad"].get<double>(), 0.05);
}

TEST(WbcClosedLoopInproc, SurvivesA20NPushInXAndInY) {
  const Outcome out = runClosedLoop(
      "disturbances:\n"
      "  - {start: 0.5, duration: 0.2, force: [20.0, 0.0, 0.0], torque: [0.0, 0.0, 0.0]}\n"
      "  - {start: 1.5, duration: 0.2, force: [0.0, 20.0, 0.0], torque: [0.0, 0.0, 0.0]}\n",
      3.0, "push");
  ASSERT_FALSE(out.summary.is_null());
  EXPECT_FALSE(out.summary["fell"].get<bool>()) << out.summary.dump(2);
  EXPECT_EQ(out.summary["end_reason"].get<std::string>(), "duration");
  EXPECT_LT(out.com_drift, 0.10) << "CoM drift (m)";
}

}  // namespace
