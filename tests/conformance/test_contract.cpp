// The interface-contract harness (stride::contract) on the in-process backend: a stand-in service
// loop in a thread is checked against declarations that hold and declarations that do not.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <thread>

#include "stride/contract/contract.hpp"

namespace sc = stride::contract;
namespace bus = stride::bus;
using namespace std::chrono_literals;

namespace {

// A stand-in service: publishes RobotState at 200 Hz (optionally best effort, against the table)
// and subscribes to JointCommand.
class FakeService {
 public:
  FakeService(int domain, bool best_effort_state, bool extra_topic = false) {
    thread_ = std::thread([this, domain, best_effort_state, extra_topic] {
      auto p = bus::makeParticipant({.vendor = bus::Vendor::kInproc, .domain_id = domain});
      bus::QosOverride qos;
      if (best_effort_state) qos.reliability = bus::Reliability::kBestEffort;
      bus::Writer<stride::msg::RobotState> out(*p, bus::topics::kRobotState, qos);
      bus::Reader<stride::msg::JointCommand> in(*p, bus::topics::kJointCommand);
      std::unique_ptr<bus::Writer<stride::msg::ContactWrenches>> extra;
      if (extra_topic) {
        extra = std::make_unique<bus::Writer<stride::msg::ContactWrenches>>(
            *p, bus::topics::kContactWrenches);
      }
      stride::msg::RobotState state{};
      state.base_orientation[0] = 1.0;
      auto next = std::chrono::steady_clock::now();
      while (!stop_.load()) {
        (void)out.write(state);
        next += 5ms;
        std::this_thread::sleep_until(next);
      }
    });
  }
  ~FakeService() {
    stop_.store(true);
    thread_.join();
  }

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

sc::CheckOptions inproc(int domain) {
  return {.vendor = bus::Vendor::kInproc,
          .domain = domain,
          .discovery_timeout = 2000ms,
          .rate_window = 500ms};
}

const sc::ServiceContract kGood{"fake",
                                {{"stride/robot_state", sc::Direction::kPublishes, 200.0},
                                 {"stride/joint_command", sc::Direction::kSubscribes}}};

}  // namespace

TEST(Contract, AServiceThatKeepsItsContractPasses) {
  FakeService service(1, false);
  const auto report = sc::checkContract(kGood, inproc(1));
  EXPECT_TRUE(report.ok) << report.summary();
  ASSERT_EQ(report.topics.size(), 2u);
  EXPECT_NEAR(report.topics[0].measured_rate_hz, 200.0, 40.0) << report.summary();
}

TEST(Contract, AWrongRateFails) {
  FakeService service(2, false);
  sc::ServiceContract contract = kGood;
  contract.topics[0].rate_hz = 1000.0;
  const auto report = sc::checkContract(contract, inproc(2));
  EXPECT_FALSE(report.ok) << report.summary();
  EXPECT_FALSE(report.topics[0].ok);
  EXPECT_NE(report.topics[0].detail.find("declared 1000.0 Hz"), std::string::npos);
}

TEST(Contract, AMissingPublicationAndSubscriptionFail) {
  FakeService service(3, false);
  const sc::ServiceContract contract{"fake",
                                     {{"stride/locomotion_plan", sc::Direction::kPublishes, 50.0},
                                      {"stride/terrain_estimate", sc::Direction::kSubscribes}}};
  const auto report = sc::checkContract(contract, inproc(3));
  EXPECT_FALSE(report.ok);
  EXPECT_EQ(report.topics[0].detail, "not published (nothing matched)") << report.summary();
  EXPECT_FALSE(report.topics[1].ok) << report.summary();
}

TEST(Contract, AServiceOfferingLessThanTheTableFails) {
  FakeService service(4, /*best_effort_state=*/true);
  const auto report = sc::checkContract(kGood, inproc(4));
  EXPECT_FALSE(report.ok);
  EXPECT_NE(report.topics[0].detail.find("QoS incompatible"), std::string::npos)
      << report.summary();
}

TEST(Contract, UndeclaredEndpointsFailWhenAsked) {
  FakeService service(6, false, /*extra_topic=*/true);
  auto options = inproc(6);
  EXPECT_TRUE(sc::checkContract(kGood, options).ok)
      << "undeclared endpoints are not checked by default";
  options.check_undeclared = true;
  const auto report = sc::checkContract(kGood, options);
  EXPECT_FALSE(report.ok);
  ASSERT_EQ(report.endpoint_problems.size(), 1u) << report.summary();
  EXPECT_NE(report.endpoint_problems[0].find("undeclared writer on stride/contact_wrenches"),
            std::string::npos)
      << report.summary();
  options.ignore_topics = {"stride/contact_wrenches"};
  EXPECT_TRUE(sc::checkContract(kGood, options).ok);
}

TEST(Contract, BadDeclarationsAreNamed) {
  sc::ServiceContract contract{"bad",
                               {{"stride/no_such_topic", sc::Direction::kPublishes, 10.0},
                                {"stride/robot_state", sc::Direction::kSubscribes, 100.0},
                                {"stride/joint_command", sc::Direction::kPublishes, 0.0}}};
  contract.topics[2].qos = bus::qos::kDiagnostics;
  const auto problems = sc::validate(contract);
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_NE(problems[0].find("not a topic of the topic table"), std::string::npos);
  EXPECT_NE(problems[1].find("a rate applies to publications only"), std::string::npos);
  EXPECT_NE(problems[2].find("differs from the topic table"), std::string::npos);
  EXPECT_FALSE(sc::checkContract(contract, inproc(5)).ok);
}
