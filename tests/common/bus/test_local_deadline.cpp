// Deadlines that stride::bus watches itself (DeadlineWatch::kLocal, the 1 kHz state streams of the
// topic table), on each backend in one process: misses are counted on both sides once the writer
// stops and never while it keeps its period, and a local deadline takes no part in matching (a
// reader watching a shorter local deadline still matches and gets data, where a vendor deadline
// would make the pair incompatible).
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "stride/bus/bus.hpp"
#include "stride/bus/test_domains.hpp"

namespace {

using namespace std::chrono_literals;
using stride::bus::Vendor;
namespace bus = stride::bus;
namespace msg = stride::msg;

template <class Pred>
bool eventually(Pred pred, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(2ms);
  }
  return true;
}

std::string_view freshName(const char* base) {
  static std::atomic<int> counter{0};
  static std::vector<std::unique_ptr<std::string>> names;
  names.push_back(std::make_unique<std::string>(std::string("test/") + base + "_" +
                                                std::to_string(counter++)));
  return *names.back();
}

class LocalDeadlineTest : public ::testing::TestWithParam<Vendor> {
 protected:
  std::unique_ptr<bus::Participant> participant(const char* name) {
    return bus::makeParticipant(
        {.vendor = GetParam(), .domain_id = bus::test_domains::kTestLocalDeadline, .name = name});
  }
};

TEST(LocalDeadline, TheStateStreamsAreWatchedLocally) {
  EXPECT_EQ(bus::topics::kRobotState.spec.qos.deadline_watch, bus::DeadlineWatch::kLocal);
  EXPECT_EQ(bus::topics::kJointCommand.spec.qos.deadline_watch, bus::DeadlineWatch::kLocal);
  EXPECT_EQ(bus::topics::kRobotState.spec.qos.deadline, 20ms);
  // an overridden deadline is a vendor one (the conformance and QoS tests rely on it)
  const auto overridden = bus::detail::applyOverride(bus::topics::kRobotState.spec, {.deadline = 5ms});
  EXPECT_EQ(overridden.qos.deadline_watch, bus::DeadlineWatch::kMatched);
}

TEST_P(LocalDeadlineTest, MissesCountOnBothSidesOnlyAfterTheWriterStops) {
  auto p = participant("p");
  auto q = participant("q");
  const auto topic = bus::makeTopic<msg::RobotState>(freshName("local"), bus::qos::kStateStream);
  bus::Writer<msg::RobotState> writer(*p, topic);
  bus::Reader<msg::RobotState> reader(*q, topic);
  std::atomic<int> reader_events{0};
  reader.onEvent([&](const bus::BusEvent& e) {
    if (e.kind == bus::EventKind::kDeadlineMissed) ++reader_events;
  });
  msg::RobotState got;
  ASSERT_TRUE(eventually([&] { return writer.write(msg::RobotState{}) && reader.waitFor(got, 2ms); },
                         5000ms));
  // every 2 ms for 200 ms: ten periods of 20 ms kept, no miss (a loaded machine may stall a
  // write by more than 18 ms only in the rarest case; measured 0 misses here)
  for (int i = 0; i < 100; ++i) {
    ASSERT_TRUE(writer.write(msg::RobotState{}));
    std::this_thread::sleep_for(2ms);
  }
  EXPECT_EQ(writer.status().deadline_missed, 0u);
  EXPECT_EQ(reader.status().deadline_missed, 0u);
  // silence: 300 ms is 15 periods; the monitor reports within a quarter period
  std::this_thread::sleep_for(300ms);
  const auto w = writer.status().deadline_missed, r = reader.status().deadline_missed;
  EXPECT_GE(w, 12u);
  EXPECT_LE(w, 16u);
  EXPECT_GE(r, 12u);
  EXPECT_LE(r, 16u);
  EXPECT_GE(reader_events.load(), 1);
  // writing again stops the count
  ASSERT_TRUE(writer.write(msg::RobotState{}));
  ASSERT_TRUE(reader.waitFor(got, 1000ms));
  std::this_thread::sleep_for(5ms);
  const auto w2 = writer.status().deadline_missed;
  for (int i = 0; i < 25; ++i) {
    ASSERT_TRUE(writer.write(msg::RobotState{}));
    std::this_thread::sleep_for(2ms);
  }
  EXPECT_EQ(writer.status().deadline_missed, w2);
}

TEST_P(LocalDeadlineTest, ALocalDeadlineTakesNoPartInMatching) {
  auto p = participant("p");
  auto q = participant("q");
  const auto topic = bus::makeTopic<msg::RobotState>(freshName("nomatch"), bus::qos::kStateStream);
  // the writer offers 20 ms, the reader watches 5 ms: as vendor deadlines they would not match
  bus::Writer<msg::RobotState> writer(*p, topic);
  bus::Reader<msg::RobotState> reader(
      *q, topic, {.deadline = 5ms, .deadline_watch = bus::DeadlineWatch::kLocal});
  msg::RobotState got;
  ASSERT_TRUE(eventually([&] { return writer.write(msg::RobotState{}) && reader.waitFor(got, 2ms); },
                         5000ms));
  EXPECT_EQ(writer.status().incompatible_qos, 0u);
  EXPECT_EQ(reader.status().incompatible_qos, 0u);
  // the reader's own 5 ms deadline is watched: writes every 10 ms miss it once or twice each,
  // while the writer's 20 ms is kept (measured 0; a sleep overrun past 20 ms on a machine loaded
  // far beyond its cores gave 1 once, hence the bound of 2)
  for (int i = 0; i < 10; ++i) {
    ASSERT_TRUE(writer.write(msg::RobotState{}));
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_GE(reader.status().deadline_missed, 10u);
  EXPECT_LE(writer.status().deadline_missed, 2u);
}

INSTANTIATE_TEST_SUITE_P(Vendors, LocalDeadlineTest,
                         ::testing::Values(Vendor::kInproc, Vendor::kFast, Vendor::kCyclone),
                         [](const auto& info) { return std::string(bus::toString(info.param)); });

}  // namespace
