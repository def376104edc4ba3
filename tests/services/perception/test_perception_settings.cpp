// deploy/config/perception.yaml parses to what it says, and every malformed file is one line
// naming the file, the line, the key and the value (the one reader, stride/app/config.hpp).
#include <gtest/gtest.h>

#include <string>

#include "stride/perception/settings.hpp"

namespace {

using namespace stride::perception;

TEST(PerceptionSettings, ShippedFileParses) {
  const PerceptionSettings s =
      loadPerceptionSettings(std::string(STRIDE_SOURCE_DIR) + "/deploy/config/perception.yaml");
  EXPECT_DOUBLE_EQ(s.estimator.map.resolution, 0.02);
  EXPECT_EQ(s.estimator.map.size, 128);
  EXPECT_EQ(s.estimator.map.grid_factor, 4);
  EXPECT_DOUBLE_EQ(s.estimator.map.sigma_measurement, 0.005);
  EXPECT_EQ(s.estimator.fit.model, FitModel::kQuadratic);
  EXPECT_DOUBLE_EQ(s.estimator.fit.radius, 0.10);
  EXPECT_DOUBLE_EQ(s.estimator.fit.tukey_c, 4.5);
  EXPECT_DOUBLE_EQ(s.landing.step_length, 0.15);
  EXPECT_DOUBLE_EQ(s.health.scan_stale_s, 0.25);
  EXPECT_DOUBLE_EQ(s.map_center_ahead, 0.30);
  // the file spells out every default of the code
  const PerceptionSettings d;
  EXPECT_DOUBLE_EQ(s.estimator.fit.kernel_sigma, d.estimator.fit.kernel_sigma);
  EXPECT_DOUBLE_EQ(s.estimator.fit.misfit_at_radius, d.estimator.fit.misfit_at_radius);
  EXPECT_EQ(s.estimator.fit.iterations, d.estimator.fit.iterations);
  EXPECT_DOUBLE_EQ(s.estimator.map.sigma_process, d.estimator.map.sigma_process);
  EXPECT_DOUBLE_EQ(s.landing.plan_timeout_s, d.landing.plan_timeout_s);
}

TEST(PerceptionSettings, SectionsLeftOutAreTheDefaults) {
  const PerceptionSettings s = parsePerceptionSettings("fit:\n  radius: 0.12\n", "short.yaml");
  EXPECT_EQ(s.estimator.map.size, PerceptionSettings{}.estimator.map.size);
  EXPECT_DOUBLE_EQ(s.estimator.fit.radius, 0.12);
}

void expectError(const std::string& text, const std::string& expected) {
  try {
    parsePerceptionSettings(text, "bad.yaml");
    FAIL() << "no error for:\n" << text;
  } catch (const SettingsError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(expected), std::string::npos) << "got: " << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << "one line: " << what;
  }
}

TEST(PerceptionSettings, MalformedFilesNameFileLineKeyAndValue) {
  expectError("map:\n  sigma_m: abc\n", "bad.yaml:2: map.sigma_m = 'abc': not a number");
  expectError("map:\n  resolution: 0.0001\n",
              "bad.yaml:2: map.resolution = '0.0001': out of range");
  expectError("map:\n  size: 100.5\n", "bad.yaml:2: map.size = '100.5': expected an integer");
  expectError("map:\n  size: 102\n", "bad.yaml:2: map.size = '102': must be a multiple of");
  expectError("fit:\n  model: spline\n", "bad.yaml:2: fit.model = 'spline': expected one of plane");
  expectError("fit:\n  radius: [1, 2]\n", "bad.yaml:2: fit.radius = '[1, 2]': expected a number");
  expectError("fit:\n  min_support_curved: 10\n  min_support_plane: 20\n",
              "fit.min_support_curved = '10'");
  expectError("landing:\n  step_lenght: 0.2\n",
              "bad.yaml:2: landing.step_lenght: unknown key (known: plan_timeout, step_length, "
              "step_width)");
  expectError("helth:\n  period: 1\n", "bad.yaml:1: helth: unknown key");
  expectError("map: [1, 2\n", "bad.yaml:");
  expectError("- 1\n- 2\n", "bad.yaml:1: <top level> = '- 1\\x0a- 2': expected a mapping");
}

TEST(PerceptionSettings, MissingFileIsNamed) {
  try {
    loadPerceptionSettings("/nonexistent/perception.yaml");
    FAIL();
  } catch (const SettingsError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/perception.yaml"), std::string::npos);
  }
}

}  // namespace
