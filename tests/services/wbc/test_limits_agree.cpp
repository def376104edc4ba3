// docs/wbc.md and docs/mpc.md: the friction and normal-force limits of the deployed files nest, so
// that the planner never plans a force the controller refuses, nor the controller one the ground
// refuses: μ of the MPC (mpc.yaml) < μ of the controller (tsc.yaml) < μ of the plant in every
// shipped scenario, and F_z^max is the same in both controllers.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "stride/mpc/settings.hpp"
#include "stride/plant/scenario.hpp"
#include "stride/wbc/settings.hpp"

namespace {

const std::string kSource = STRIDE_SOURCE_DIR;

TEST(DeployedLimits, FrictionNestsAndTheNormalForceLimitIsShared) {
  const stride::mpc::MpcSettings mpc =
      stride::mpc::loadMpcSettings(kSource + "/deploy/config/mpc.yaml");
  const stride::wbc::TscSettings tsc =
      stride::wbc::loadTscSettings(kSource + "/deploy/config/tsc.yaml");
  EXPECT_DOUBLE_EQ(mpc.mu, 0.5);
  EXPECT_DOUBLE_EQ(tsc.contact.mu, 0.6);
  EXPECT_LT(mpc.mu, tsc.contact.mu);
  EXPECT_DOUBLE_EQ(mpc.F_z_max, 500.0);
  EXPECT_DOUBLE_EQ(tsc.contact.F_z_max, mpc.F_z_max);
  EXPECT_DOUBLE_EQ(stride::plant::PlantSettings{}.contact.mu, 1.0);
  int scenarios = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kSource + "/deploy/scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().filename().string());
    const stride::plant::Scenario sc = stride::plant::loadScenario(entry.path().string());
    EXPECT_GT(sc.physics.contact.mu, tsc.contact.mu);
    ++scenarios;
  }
  EXPECT_GE(scenarios, 10);
}

}  // namespace
