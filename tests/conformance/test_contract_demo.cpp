// The contract harness on a real process over real DDS: stride-demo-talker (the stand-in plant of
// deploy/run.sh) keeps its declared contract on Fast DDS and on Cyclone DDS. This is also the
// worked example of docs/conformance.md.
#include <gtest/gtest.h>

#include "stride/bus/test_domains.hpp"
#include "stride/contract/contract.hpp"

namespace sc = stride::contract;
namespace bus = stride::bus;
using namespace std::chrono_literals;

// The talker's declaration: RobotState at its --rate, a heartbeat (event-driven here: 1 Hz is too
// slow to measure in a one-second window).
const sc::ServiceContract kDemoTalker{
    "demo-talker",
    {{"stride/robot_state", sc::Direction::kPublishes, 200.0, 0.15},
     {"stride/service_health", sc::Direction::kPublishes}}};

class DemoTalkerContract : public ::testing::TestWithParam<bus::Vendor> {};

TEST_P(DemoTalkerContract, KeepsItsContract) {
  const int domain = GetParam() == bus::Vendor::kFast ? bus::test_domains::kTestContractDemoFast
                                                      : bus::test_domains::kTestContractDemoCyclone;
  sc::ServiceProcess talker(STRIDE_BINARY_DIR "/bin/stride-demo-talker", GetParam(), domain,
                            {"--rate", "200"});
  const auto report = sc::checkContract(
      kDemoTalker,
      {.vendor = GetParam(), .domain = domain, .rate_window = 1000ms, .check_undeclared = true});
  EXPECT_TRUE(report.ok) << report.summary();
  EXPECT_TRUE(talker.running()) << "the talker died during the check";
}

INSTANTIATE_TEST_SUITE_P(Vendors, DemoTalkerContract,
                         ::testing::Values(bus::Vendor::kFast, bus::Vendor::kCyclone),
                         [](const auto& info) { return std::string(bus::toString(info.param)); });
