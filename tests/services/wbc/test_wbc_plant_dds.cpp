// End-to-end over DDS: deploy/launch.sh starts stride-plant and stride-wbc as separate processes
// (lockstep, standing scenario, a few seconds of sim). Asserts from the run's JSON summary that the
// robot stands as the task-space controller holds it (standing_criterion.hpp, the criterion the
// joint-PD stand-in fails in test_wbc_closed_loop_inproc), from its log that the base drifted
// less than 2 mm after the first second (in which the standing reference moves the CoM over the
// support centre), and from stride-wbc's last line that nothing failed, was handed over, fell
// back or was rejected.
#include <gtest/gtest.h>

#include <string>

#include "closed_loop.hpp"
#include "standing_criterion.hpp"
#include "stride/bus/test_domains.hpp"
#include "stride/test_support/run_log.hpp"

namespace {

using stride::wbc::testing::maxBaseDrift;
using stride::wbc::testing::readCsv;
using stride::wbc::testing::standsLikeTheController;

// the number before the first `what` in stride-wbc's "stopped:" line, e.g. "... 0 QP failures,";
// -1 if absent
long countBefore(const std::string& log, const std::string& what) {
  const auto line_at = log.rfind("stride-wbc: stopped:");
  if (line_at == std::string::npos) return -1;
  const std::string line = log.substr(line_at, log.find('\n', line_at) - line_at);
  const auto at = line.find(" " + what);
  if (at == std::string::npos) return -1;
  const auto start = line.rfind(' ', at - 1);
  return std::stol(line.substr(start + 1, at - start - 1));
}

// fixed domains of the wbc range (stride/bus/test_domains.hpp); contract test: +0, +1
constexpr int kDomainCyclone = stride::bus::test_domains::kWbc.first + 2;
constexpr int kDomainFastCyclone = stride::bus::test_domains::kWbc.first + 3;

void standOverDds(const std::string& dds, int domain, const std::string& tag) {
  const auto run = stride::test_support::launch({.services = "wbc,plant",
                                                 .dds = dds,
                                                 .domain = domain,
                                                 .scenario = "stand_30s",
                                                 .sim_seconds = 3.0,
                                                 .tag = "wbc_" + tag,
                                                 .extra = {}});
  ASSERT_FALSE(run.summary.is_null());
  const auto& summary = run.summary;
  EXPECT_NEAR(summary["sim_time_s"].get<double>(), 3.0, 0.01);
  EXPECT_TRUE(standsLikeTheController(summary));
  const auto log = readCsv(summary["csv"].get<std::string>());
  EXPECT_LT(maxBaseDrift(log, "base_x", "base_y", 1.0), 0.002) << "base drift after 1 s (m)";
  EXPECT_EQ(summary["invalid_commands"].get<long>(), 0);
  // the controller's counters, from its last line
  const std::string wbc =
      stride::test_support::readFile((run.folder / "logs" / "wbc.log").string());
  // stride-wbc starts before the plant: its only fallback cycles are joint damping before the
  // first state and clock
  EXPECT_EQ(countBefore(wbc, "fallback cycles"),
            countBefore(wbc, "damping cycles before the first state and clock"))
      << wbc;
  for (const char* counter :
       {"QP failures", "QP hand-overs", "rejected,", "stale plans rejected", "plan-wait timeouts"})
    EXPECT_EQ(countBefore(wbc, counter), 0) << counter << "\n" << wbc;
}

TEST(WbcPlantOverDds, StandsInLockstepOnCyclone) {
  standOverDds("cyclone", kDomainCyclone, "dds_cyclone");
}
TEST(WbcPlantOverDds, StandsInLockstepFastPlantCycloneWbc) {
  standOverDds("plant=fast,wbc=cyclone", kDomainFastCyclone, "dds_fast_cyclone");
}

}  // namespace
