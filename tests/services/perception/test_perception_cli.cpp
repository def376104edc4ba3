// stride-perception's command line: bad input is one line naming the culprit and exit status 2;
// a good command line runs (inproc, for a fraction of a second) and exits 0, also in the
// ground-truth mode.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

struct CliRun {
  int status{-1};
  std::string output;
};

CliRun run(const std::string& args) {
  const std::string cmd =
      std::string(STRIDE_BINARY_DIR) + "/bin/stride-perception " + args + " 2>&1";
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 512> buf{};
  while (fgets(buf.data(), buf.size(), p)) r.output += buf.data();
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

const std::string kSrc = STRIDE_SOURCE_DIR;

TEST(PerceptionCli, BadInputExitsTwoWithOneLineNamingIt) {
  const auto dir = std::filesystem::temp_directory_path() / "stride_perception_cli";
  std::filesystem::create_directories(dir);
  const auto bad = dir / "bad.yaml";
  std::ofstream(bad) << "fit:\n  radius: wide\n";
  CliRun r = run("--dds inproc --config " + bad.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(bad.string() + ":2: fit.radius = 'wide': not a number"),
            std::string::npos)
      << r.output;
  r = run("--dds inproc --bogus");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("unknown argument '--bogus'"), std::string::npos) << r.output;
  r = run("--dds inproc --duration soon");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("stride-perception: --duration = 'soon': not a number"),
            std::string::npos)
      << r.output;
  r = run("--dds carrier-pigeon");
  EXPECT_EQ(r.status, 2) << r.output;
  r = run("--dds inproc --ground-truth");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--ground-truth needs --scenario"), std::string::npos) << r.output;
  r = run("--dds inproc --ground-truth --scenario /nonexistent.yaml");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("/nonexistent.yaml"), std::string::npos) << r.output;
}

TEST(PerceptionCli, RunsAndStops) {
  CliRun r = run("--dds inproc --duration 0.3 --config " + kSrc + "/deploy/config/perception.yaml");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("stride-perception: stopped"), std::string::npos) << r.output;
  r = run("--dds inproc --duration 0.3 --ground-truth --scenario " + kSrc +
          "/deploy/scenarios/wave_field_22.yaml");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("GROUND-TRUTH terrain"), std::string::npos) << r.output;
}

}  // namespace
