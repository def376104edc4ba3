// Helper of the DDS end-to-end tests: one lockstep run of stride-plant and stride-wbc as separate
// processes, started by deploy/launch.sh (the way users run them).
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "closed_loop.hpp"

namespace stride::wbc::testing {

struct LaunchRun {
  int exit_status{-1};
  std::filesystem::path folder;  // launch.out, logs/ (one log per service), run/ (CSV + summary)
  nlohmann::json summary;        // null when the plant wrote none
};

/// Runs deploy/scenarios/<scenario>.yaml for `sim_seconds` of sim time with the plant and the
/// wbc on `dds` (launch.sh's --dds spec) on `domain`, logs under $TMPDIR/stride_wbc_<tag>.
inline LaunchRun launchPlantAndWbc(const std::string& dds, int domain, const std::string& scenario,
                                   double sim_seconds, const std::string& tag) {
  namespace fs = std::filesystem;
  LaunchRun run;
  run.folder = fs::temp_directory_path() / ("stride_wbc_" + tag);
  fs::remove_all(run.folder);
  fs::create_directories(run.folder);
  const std::string src = STRIDE_SOURCE_DIR, bin = std::string(STRIDE_BINARY_DIR) + "/bin";
  const std::string cmd = src + "/deploy/launch.sh --services wbc,plant --dds " + dds +
                          " --domain " + std::to_string(domain) + " --bin " + bin + " --logs " +
                          (run.folder / "logs").string() + " --scenario " + src +
                          "/deploy/scenarios/" + scenario +
                          ".yaml --arg plant=--duration=" + std::to_string(sim_seconds) +
                          " --arg plant=--log-dir=" + (run.folder / "run").string() + " > " +
                          (run.folder / "launch.out").string() + " 2>&1";
  run.exit_status = std::system(cmd.c_str());
  EXPECT_EQ(run.exit_status, 0) << cmd << "\nsee " << run.folder.string();
  const fs::path summary_path = run.folder / "run" / (scenario + "_summary.json");
  EXPECT_TRUE(fs::exists(summary_path)) << summary_path;
  if (fs::exists(summary_path)) run.summary = readJson(summary_path.string());
  return run;
}

}  // namespace stride::wbc::testing
