// Scenario files and scenario runs: the shipped files parse to what they say; malformed files fail
// with the file, the key and the value (also through the stride-plant binary, with a non-zero
// exit); a run writes its CSV log and JSON summary, detects a fall, and repeats bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "plant_test_util.hpp"
#include "stride/model/model.hpp"
#include "stride/plant/scenario.hpp"
#include "stride/plant/scenario_run.hpp"
#include "stride/test_support/files.hpp"
#include "stride/test_support/run_log.hpp"

namespace stride::plant {
namespace {

namespace fs = std::filesystem;
using test_support::readFile;
using test_support::robotModel;

const std::string kScenarioDir = std::string(STRIDE_SOURCE_DIR) + "/deploy/scenarios/";

fs::path scratchDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("stride_plant_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(Scenario, ShippedFilesParse) {
  for (const char* name : {"default", "stand_flat", "push_paper", "wave_field", "slope",
                           "rough_patches", "drop_flat", "stand_30s", "push_xy"}) {
    SCOPED_TRACE(name);
    const Scenario sc = loadScenario(kScenarioDir + name + ".yaml");
    EXPECT_EQ(sc.name, name);
    EXPECT_DOUBLE_EQ(sc.failure.torso_height_below, 0.3);
    EXPECT_DOUBLE_EQ(sc.physics.dt, 0.001);
    const Terrain terrain(sc.terrain);  // valid terrain
  }
  const Scenario push = loadScenario(kScenarioDir + "push_paper.yaml");
  ASSERT_EQ(push.disturbances.size(), 1u);
  EXPECT_DOUBLE_EQ(push.disturbances[0].force.x(), -50.0);
  EXPECT_DOUBLE_EQ(push.disturbances[0].torque.y(), 20.0);
  EXPECT_DOUBLE_EQ(push.disturbances[0].duration, 2.5);
  const Scenario wave = loadScenario(kScenarioDir + "wave_field.yaml");
  EXPECT_EQ(wave.terrain.type, TerrainType::kWaveField);
  EXPECT_GE(Terrain(wave.terrain).maxSlope(), 25.0 * M_PI / 180.0);
  ASSERT_EQ(wave.velocity_commands.size(), 2u);
  EXPECT_DOUBLE_EQ(wave.velocity_commands[1].vx, 0.4);
  const Scenario slope = loadScenario(kScenarioDir + "slope.yaml");
  EXPECT_EQ(slope.terrain.type, TerrainType::kSlope);
  EXPECT_NEAR(slope.terrain.slope.angle, 10.0 * M_PI / 180.0, 1e-12);
}

struct Malformed {
  const char* what;
  const char* yaml;
  std::vector<std::string> message_parts;  // all must appear in the error
};

TEST(Scenario, MalformedFilesNameTheFileKeyAndValue) {
  const std::vector<Malformed> cases = {
      {"unknown top-level key",
       "name: x\nterraine: {type: flat}\n",
       {"bad.yaml:2", "terraine", "unknown key"}},
      {"not a number", "name: x\nduration: abc\n", {"bad.yaml:2", "duration", "'abc'", "number"}},
      {"out of range", "name: x\nduration: -1\n", {"duration", "'-1'", "range"}},
      {"unknown terrain type",
       "name: x\nterrain: {type: lava}\n",
       {"terrain.type", "'lava'", "flat, slope, wave_field or rough"}},
      {"unknown nested key",
       "name: x\nterrain:\n  type: wave_field\n  wave: {amplitud: 0.1}\n",
       {"bad.yaml:4", "terrain.wave.amplitud", "unknown key"}},
      {"wrong vector size",
       "name: x\ndisturbances:\n  - {start: 1, duration: 1, force: [1, 2]}\n",
       {"disturbances[0].force", "list of 3"}},
      {"bad mode", "name: x\nmode: fast\n", {"mode", "'fast'", "lockstep, realtime"}},
      {"bad bool",
       "name: x\nfailure: {stop_on_fall: maybe}\n",
       {"failure.stop_on_fall", "'maybe'", "true or false"}},
      {"missing name", "duration: 3\n", {"name", "missing"}},
      {"not yaml", "name: [unclosed\n", {"bad.yaml", "not valid YAML"}},
      {"velocity times",
       "name: x\nvelocity_commands:\n  - {time: 1}\n  - {time: 0.5}\n",
       {"velocity_commands[1].time", "increase"}},
      {"wave too steep for the grid",
       "name: x\nterrain: {type: wave_field, wave: {wavelength: 0.05}}\n",
       {"terrain", "wave.wavelength = 0.05"}},
  };
  for (const Malformed& c : cases) {
    SCOPED_TRACE(c.what);
    try {
      parseScenario(c.yaml, "bad.yaml");
      ADD_FAILURE() << "accepted: " << c.yaml;
    } catch (const ScenarioError& e) {
      const std::string msg = e.what();
      for (const std::string& part : c.message_parts)
        EXPECT_NE(msg.find(part), std::string::npos) << "'" << part << "' not in: " << msg;
    }
  }
  EXPECT_THROW(loadScenario("/nonexistent/scenario.yaml"), ScenarioError);
}

TEST(Scenario, UnknownJointInTheInitialPoseIsAnError) {
  const Scenario sc =
      parseScenario("name: x\ninitial_pose: {joints: {right_kne: 0.5}}\n", "j.yaml");
  const PlantModel pm(robotModel(), sc.physics);
  const Terrain terrain(sc.terrain);
  const Plant plant(pm, terrain);
  try {
    initialConfiguration(sc, plant);
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("initial_pose.joints.right_kne"), std::string::npos);
  }
}

TEST(Scenario, TheBinaryExitsNonZeroOnAMalformedFile) {
  const fs::path dir = scratchDir("binary");
  const fs::path file = dir / "broken.yaml";
  std::ofstream(file) << "name: broken\nterrain:\n  type: wave_field\n  wave: {amplitude: big}\n";
  const std::string bin = std::string(STRIDE_BINARY_DIR) + "/bin/stride-plant";
  if (!fs::exists(bin)) GTEST_SKIP() << bin << " is not built (stride::bus missing)";
  const std::string err = (dir / "stderr.txt").string();
  const int status =
      std::system((bin + " --dds inproc --scenario " + file.string() + " 2> " + err).c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  const std::string text = readFile(err);
  EXPECT_NE(text.find("broken.yaml:4"), std::string::npos) << text;
  EXPECT_NE(text.find("terrain.wave.amplitude = 'big'"), std::string::npos) << text;
  fs::remove_all(dir);
}

Scenario shortScenario(const std::string& name, const fs::path& dir, double duration) {
  Scenario sc = loadScenario(kScenarioDir + "push_paper.yaml");
  sc.name = name;
  sc.duration = duration;
  sc.log.folder = dir.string();
  return sc;
}

TEST(ScenarioRun, WritesTheLogAndSummaryAndAppliesThePush) {
  const fs::path dir = scratchDir("run");
  const Scenario sc = shortScenario("push", dir, 1.5);
  const PlantModel pm(robotModel(), sc.physics);
  ScenarioRun run(sc, pm);
  const PlantCommand pd = test_support::nominalJointPd(run.plant());
  int pushed = 0;
  while (!run.finished()) {
    const PlantState& s = run.step(pd);
    // the force goes to the torso body as it is; the torque applied there is the scenario's plus
    // the moment that moves the wrench from the whole-body CoM to the torso's CoM
    if (s.disturbance.force.x() == -50.0) ++pushed;
  }
  EXPECT_EQ(pushed, 500);  // from 1.0 s to 1.5 s
  EXPECT_DOUBLE_EQ(run.disturbanceAt(2.0).force.x(), -50.0);
  EXPECT_DOUBLE_EQ(run.disturbanceAt(3.5).force.x(), 0.0);
  const std::string summary_path = run.writeSummary(run.summary(1.0, "duration"));
  const nlohmann::json j = nlohmann::json::parse(readFile(summary_path));
  for (const char* key : {"fell", "fall_time_s", "min_torso_height_m", "max_abs_pitch_rad",
                          "deadline_misses", "real_time_factor", "torque_saturation"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_FALSE(j["fell"].get<bool>());
  EXPECT_GT(j["min_torso_height_m"].get<double>(), 0.55);
  // CSV: a header and one row per tick (decimation 1), with the push columns
  const test_support::CsvTable csv = test_support::readCsv(run.csvPath());
  const auto has = [&](const std::string& name) {
    return std::find(csv.columns.begin(), csv.columns.end(), name) != csv.columns.end();
  };
  EXPECT_TRUE(has("dist_fx"));
  EXPECT_TRUE(has("tau_left_knee"));
  // the base drift of the summary is the one the log shows: horizontal distance from row 0
  ASSERT_TRUE(has("base_x") && has("base_y"));
  const auto ix = static_cast<std::size_t>(csv.column("base_x")),
             iy = static_cast<std::size_t>(csv.column("base_y"));
  const auto rows = static_cast<int>(csv.rows.size());
  ASSERT_GT(rows, 0);
  const double x0 = csv.rows[0][ix], y0 = csv.rows[0][iy];
  double max_drift = 0.0, last_drift = 0.0;
  for (const std::vector<double>& cells : csv.rows) {
    last_drift = std::hypot(cells[ix] - x0, cells[iy] - y0);
    max_drift = std::max(max_drift, last_drift);
  }
  EXPECT_EQ(rows, 1501);
  EXPECT_NEAR(j["max_base_drift_m"].get<double>(), max_drift, 1e-8);  // the log has 9 digits
  EXPECT_NEAR(j["final_base_drift_m"].get<double>(), last_drift, 1e-8);
  // the push (-50 N for 0.5 s) moves the robot: the drift is real, and the final is within the max
  EXPECT_GT(j["max_com_drift_m"].get<double>(), 1e-3);
  EXPECT_GE(j["max_com_drift_m"].get<double>(), j["final_com_drift_m"].get<double>());
  EXPECT_GE(j["max_base_drift_m"].get<double>(), j["final_base_drift_m"].get<double>());
  fs::remove_all(dir);
}

TEST(ScenarioRun, CenterOfMassMatchesTheModel) {
  // the summary's CoM drift uses ODE's bodies; they must agree with common/model's CoM of q
  const fs::path dir = scratchDir("com");
  Scenario sc = shortScenario("com", dir, 0.2);
  sc.log.enabled = false;
  const PlantModel pm(robotModel(), sc.physics);
  ScenarioRun run(sc, pm);
  const PlantCommand pd = test_support::nominalJointPd(run.plant());
  model::RobotData data(robotModel());
  for (int k = 0; k < 3; ++k) {
    // exact where the bodies were placed from q; afterwards ODE's joints carry a small
    // constraint error (soft, ERP-corrected), measured ~2e-5 m, so q no longer places the bodies
    // exactly: 0.1 mm is two orders below the drifts the summary is for (mm to cm)
    const double tolerance = k == 0 ? 1e-9 : 1e-4;
    const Eigen::Vector3d expected = model::centerOfMass(robotModel(), data, run.state().q);
    EXPECT_LT((run.centerOfMass() - expected).norm(), tolerance) << "tick " << run.state().tick;
    for (int i = 0; i < 50; ++i) run.step(pd);
  }
  fs::remove_all(dir);
}

TEST(ScenarioRun, ALimpRobotFallsAndTheFallIsTimed) {
  const fs::path dir = scratchDir("fall");
  Scenario sc = shortScenario("fall", dir, 5.0);
  sc.log.enabled = false;
  const PlantModel pm(robotModel(), sc.physics);
  ScenarioRun run(sc, pm);
  const PlantCommand zero = run.plant().makeCommand();
  while (!run.finished()) run.step(zero);
  EXPECT_TRUE(run.fell());
  const RunSummary r = run.summary(1.0, "fell");
  EXPECT_GT(r.fall_time, 0.1);
  EXPECT_LT(r.fall_time, 2.0);
  EXPECT_LT(r.min_torso_height, 0.3);
  EXPECT_NEAR(r.sim_time, r.fall_time, 1e-9) << "stop_on_fall ends the run at the fall";
  fs::remove_all(dir);
}

TEST(ScenarioRun, AStiffJointPdStandsThePapersPush) {
  // docs/plant.md: the tests' joint-PD stand-in (kp 400, kd 8, as `--joint-pd 400,8`) stands the
  // paper's push of push_paper.yaml (-50 N, 20 N m about the whole-body CoM for 2.5 s). Measured
  // 2026-12-18 (deterministic): max |pitch| 0.0535 rad and CoM drift 3.0 cm, against 0.0325 rad and
  // 0.9 cm without the push; bounded at about 2x, and the push must show in both.
  double pitch[2] = {0.0, 0.0}, drift[2] = {0.0, 0.0};
  for (const bool pushed : {true, false}) {
    SCOPED_TRACE(pushed ? "pushed" : "no push");
    Scenario sc = loadScenario(kScenarioDir + "push_paper.yaml");
    sc.log.enabled = false;
    if (!pushed) sc.disturbances.clear();
    const PlantModel pm(robotModel(), sc.physics);
    ScenarioRun run(sc, pm);
    const PlantCommand pd = test_support::nominalJointPd(run.plant());
    while (!run.finished()) run.step(pd);
    const RunSummary r = run.summary(1.0, run.fell() ? "fell" : "duration");
    EXPECT_FALSE(run.fell());
    pitch[pushed ? 0 : 1] = r.max_abs_pitch;
    drift[pushed ? 0 : 1] = r.max_com_drift;
    std::printf(
        "joint PD on push_paper (%s): max |pitch| %.4f rad, max CoM drift %.4f m, min torso "
        "height %.3f m\n",
        pushed ? "pushed" : "no push", r.max_abs_pitch, r.max_com_drift, r.min_torso_height);
  }
  EXPECT_LT(pitch[0], 0.11);
  EXPECT_LT(drift[0], 0.06);
  EXPECT_GT(pitch[0], 1.3 * pitch[1]) << "the push must show (measured 1.65x)";
  EXPECT_GT(drift[0], 2.0 * drift[1]) << "the push must show (measured 3.2x)";
}

TEST(ScenarioRun, LockstepRunsRepeatBitForBit) {
  // the same scenario and the same (in-process) controller: byte-identical CSV logs (9 digits;
  // PlantDeterminism compares the state bits)
  const fs::path dir = scratchDir("repeat");
  std::string csv[2];
  for (int run_index = 0; run_index < 2; ++run_index) {
    const Scenario sc = shortScenario("repeat" + std::to_string(run_index), dir, 2.0);
    const PlantModel pm(robotModel(), sc.physics);
    ScenarioRun run(sc, pm);
    PlantCommand cmd = test_support::nominalJointPd(run.plant());
    while (!run.finished()) {
      const PlantState& s = run.step(cmd);
      // a state-feedback controller: torso pitch feedback on the hips, from the measured state
      const double pitch = test::rpyOf(s.q).y();
      cmd.torque(2) = cmd.torque(7) = -30.0 * pitch;
    }
    run.writeSummary(run.summary(1.0, "duration"));
    csv[run_index] = readFile(run.csvPath());
  }
  ASSERT_GT(csv[0].size(), 100000u);
  EXPECT_TRUE(csv[0] == csv[1]) << "the two runs differ";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace stride::plant
