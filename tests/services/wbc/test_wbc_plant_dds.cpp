// End-to-end over DDS: deploy/launch.sh starts stride-plant and stride-wbc as separate processes
// (lockstep, standing scenario, a few seconds of sim). Asserts from the run's JSON summary that the
// robot did not fall, reached the end, and that its CoM and base drifted little; and from its log
// that the base drifted less than 5 mm after the first second (in which the standing reference
// moves the CoM over the support centre).
#include <gtest/gtest.h>

#include "closed_loop.hpp"
#include "stride/bus/test_domains.hpp"
#include "stride/test_support/run_log.hpp"

namespace {

using stride::wbc::testing::maxBaseDrift;
using stride::wbc::testing::readCsv;

// fixed domains of the wbc range (stride/bus/test_domains.hpp); contract test: +0, +1
constexpr int kDomainCyclone = stride::bus::test_domains::kWbc.first + 2;
constexpr int kDomainFastCyclone = stride::bus::test_domains::kWbc.first + 3;

void standOverDds(const std::string& dds, int domain, const std::string& tag) {
  const auto run = stride::test_support::launch({.services = "wbc,plant",
                                                 .dds = dds,
                                                 .domain = domain,
                                                 .scenario = "stand_30s",
                                                 .sim_seconds = 3.0,
                                                 .tag = "wbc_" + tag});
  ASSERT_FALSE(run.summary.is_null());
  const auto& summary = run.summary;
  EXPECT_FALSE(summary["fell"].get<bool>()) << summary.dump(2);
  EXPECT_EQ(summary["end_reason"].get<std::string>(), "duration") << summary.dump(2);
  EXPECT_NEAR(summary["sim_time_s"].get<double>(), 3.0, 0.01);
  EXPECT_GT(summary["min_torso_height_m"].get<double>(), 0.55);
  // the standing reference moves the CoM about 2.5 cm over the centre of the heel/toe points
  EXPECT_LT(summary["max_com_drift_m"].get<double>(), 0.03) << "CoM motion (m)";
  EXPECT_LT(summary["max_base_drift_m"].get<double>(), 0.04) << "base motion (m)";
  const auto log = readCsv(summary["csv"].get<std::string>());
  EXPECT_LT(maxBaseDrift(log, "base_x", "base_y", 1.0), 0.005) << "base drift after 1 s (m)";
}

TEST(WbcPlantOverDds, StandsInLockstepOnCyclone) {
  standOverDds("cyclone", kDomainCyclone, "dds_cyclone");
}
TEST(WbcPlantOverDds, StandsInLockstepFastPlantCycloneWbc) {
  standOverDds("plant=fast,wbc=cyclone", kDomainFastCyclone, "dds_fast_cyclone");
}

}  // namespace
