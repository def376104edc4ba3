// End-to-end over DDS: deploy/launch.sh starts stride-plant and stride-wbc as separate processes
// (lockstep, standing scenario, a few seconds of sim). Asserts from the run's JSON summary that the
// robot did not fall and reached the end, and from its log that the base drifted less than 5 mm
// after the first second (in which the standing reference moves the CoM over the support centre).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "closed_loop.hpp"

namespace {

namespace fs = std::filesystem;
using stride::wbc::testing::maxBaseDrift;
using stride::wbc::testing::readCsv;
using stride::wbc::testing::readJson;

void standOverDds(const std::string& dds, int domain) {
  const fs::path out = fs::temp_directory_path() / ("stride_wbc_dds_" + std::to_string(domain));
  fs::remove_all(out);
  const std::string src = STRIDE_SOURCE_DIR, bin = std::string(STRIDE_BINARY_DIR) + "/bin";
  const std::string cmd = src + "/deploy/launch.sh --services wbc,plant --dds " + dds +
                          " --domain " + std::to_string(domain) + " --bin " + bin + " --logs " +
                          (out / "logs").string() + " --scenario " + src +
                          "/tests/services/wbc/scenarios/stand_30s.yaml --arg plant=--duration=3"
                          " --arg plant=--log-dir=" +
                          (out / "run").string() + " > " + (out / "launch.out").string() + " 2>&1";
  fs::create_directories(out);
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(status, 0) << cmd << "\nsee " << (out / "logs").string();
  const fs::path summary_path = out / "run" / "wbc_stand_30s_summary.json";
  ASSERT_TRUE(fs::exists(summary_path)) << summary_path;
  const auto summary = readJson(summary_path.string());
  EXPECT_FALSE(summary["fell"].get<bool>()) << summary.dump(2);
  EXPECT_EQ(summary["end_reason"].get<std::string>(), "duration") << summary.dump(2);
  EXPECT_NEAR(summary["sim_time_s"].get<double>(), 3.0, 0.01);
  EXPECT_GT(summary["min_torso_height_m"].get<double>(), 0.55);
  const auto log = readCsv(summary["csv"].get<std::string>());
  EXPECT_LT(maxBaseDrift(log, "base_x", "base_y"), 0.04) << "base motion (m)";
  EXPECT_LT(maxBaseDrift(log, "base_x", "base_y", 1.0), 0.005) << "base drift after 1 s (m)";
}

TEST(WbcPlantOverDds, StandsInLockstepOnCyclone) { standOverDds("cyclone", 226); }
TEST(WbcPlantOverDds, StandsInLockstepFastPlantCycloneWbc) {
  standOverDds("plant=fast,wbc=cyclone", 227);
}

}  // namespace
