// Test support shared by the closed-loop and integration tests: a plant run's CSV log and JSON
// summary, and a run of services as processes through deploy/launch.sh (the way users run them).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "stride/test_support/files.hpp"

namespace stride::test_support {

/// A CSV file read whole: named columns of numbers (non-numeric cells read as NaN).
struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;

  [[nodiscard]] int column(const std::string& name) const {
    for (std::size_t i = 0; i < columns.size(); ++i)
      if (columns[i] == name) return static_cast<int>(i);
    ADD_FAILURE() << "no column '" << name << "'";
    return 0;
  }
  /// The values of a column for rows with `time` in [t0, t1].
  [[nodiscard]] std::vector<double> values(const std::string& name, double t0 = -1e300,
                                           double t1 = 1e300) const {
    const int c = column(name), ct = column("time");
    std::vector<double> out;
    for (const auto& r : rows)
      if (r[static_cast<std::size_t>(ct)] >= t0 && r[static_cast<std::size_t>(ct)] <= t1)
        out.push_back(r[static_cast<std::size_t>(c)]);
    return out;
  }
};

inline CsvTable readCsv(const std::string& path) {
  CsvTable t;
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return t;
  std::stringstream header(line);
  for (std::string c; std::getline(header, c, ',');) t.columns.push_back(c);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) {
      char* end = nullptr;
      const double v = std::strtod(c.c_str(), &end);
      row.push_back(end == c.c_str() ? std::nan("") : v);
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

inline nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) return nlohmann::json();
  return nlohmann::json::parse(in, nullptr, false);
}

inline double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? std::nan("") : s / static_cast<double>(v.size());
}

inline double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// One run of services through deploy/launch.sh.
struct LaunchRun {
  int exit_status{-1};
  std::filesystem::path folder;  // launch.out, logs/ (one log per service), run/ (the plant's)
  nlohmann::json summary;        // null when the plant wrote none
  std::string scenario;
  [[nodiscard]] std::filesystem::path runFile(const std::string& suffix) const {
    return folder / "run" / (scenario + suffix);
  }
};

struct LaunchOptions {
  std::string services{"plant,mpc,wbc"};
  std::string dds{"fast"};  // launch.sh's --dds spec
  int domain{0};
  std::string scenario;            // deploy/scenarios/<scenario>.yaml
  double sim_seconds{0.0};         // 0: the scenario's duration
  std::string tag;                 // folder under $TMPDIR: stride_<tag>_<build tree hash>
  std::vector<std::string> extra;  // further launch.sh arguments
  // run launch.sh in a network namespace of its own (unshare -n, root only; otherwise on
  // `domain`): for tests beyond the fixed domains of their range
  bool own_network{false};
  // a command that runs the launcher, `RUNNER launch.sh ARGS...` (e.g. a packet capture around
  // it: tests/integration/capture_host.sh); empty: launch.sh itself
  std::string runner{};
};

/// Whether this process may make network namespaces (root and unshare -n work).
inline bool canMakeNetworkNamespace() {
  return std::system("unshare --net true > /dev/null 2>&1") == 0;
}

/// The folder launch() uses for `tag`: one per build tree, so that two trees' tests (or agents)
/// running at once never share it.
inline std::filesystem::path launchFolder(const std::string& tag) {
  const std::size_t tree = std::hash<std::string>{}(STRIDE_BINARY_DIR) % 1000000;
  return std::filesystem::temp_directory_path() / ("stride_" + tag + "_" + std::to_string(tree));
}

inline LaunchRun launch(const LaunchOptions& o) {
  namespace fs = std::filesystem;
  LaunchRun run;
  run.scenario = o.scenario;
  run.folder = launchFolder(o.tag);
  fs::remove_all(run.folder);
  fs::create_directories(run.folder);
  const std::string src = STRIDE_SOURCE_DIR, bin = std::string(STRIDE_BINARY_DIR) + "/bin";
  std::string cmd = src + "/deploy/launch.sh --services " + o.services + " --dds " + o.dds +
                    " --domain " + std::to_string(o.domain) + " --bin " + bin + " --logs " +
                    (run.folder / "logs").string() + " --scenario " + src + "/deploy/scenarios/" +
                    o.scenario + ".yaml --arg plant=--log-dir=" + (run.folder / "run").string();
  if (o.sim_seconds > 0.0) cmd += " --arg plant=--duration=" + std::to_string(o.sim_seconds);
  for (const std::string& e : o.extra) cmd += " " + e;
  if (!o.runner.empty()) cmd = o.runner + " " + cmd;
  if (o.own_network && canMakeNetworkNamespace())
    cmd = "unshare --net sh -c 'ip link set lo up && exec \"$0\" \"$@\"' " + cmd;
  cmd += " > " + (run.folder / "launch.out").string() + " 2>&1";
  run.exit_status = std::system(cmd.c_str());
  EXPECT_EQ(run.exit_status, 0) << cmd << "\nsee " << run.folder.string() << "\n"
                                << readFile((run.folder / "launch.out").string());
  const fs::path summary_path = run.runFile("_summary.json");
  EXPECT_TRUE(fs::exists(summary_path)) << summary_path;
  if (fs::exists(summary_path)) run.summary = readJson(summary_path.string());
  return run;
}

}  // namespace stride::test_support
