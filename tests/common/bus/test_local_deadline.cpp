// Deadlines that stride::bus watches itself (DeadlineWatch::kLocal, the 1 kHz state streams of the
// topic table), on each backend in one process: misses are counted on both sides once the writer
// stops (one per elapsed period) and not while it keeps its period, and a local deadline takes no
// part in matching (a reader watching a shorter local deadline still matches and gets data, where a
// vendor deadline would make the pair incompatible).
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "stride/bus/bus.hpp"
#include "stride/bus/test_domains.hpp"
#include "stride/test_support/wait.hpp"

namespace {

using namespace std::chrono_literals;
using stride::bus::Vendor;
namespace bus = stride::bus;
namespace msg = stride::msg;
using stride::test_support::waitUntil;

std::string_view freshName(const char* base) {
  static std::atomic<int> counter{0};
  static std::vector<std::unique_ptr<std::string>> names;
  names.push_back(
      std::make_unique<std::string>(std::string("test/") + base + "_" + std::to_string(counter++)));
  return *names.back();
}

// Writes count samples, pause apart, and returns how many deadline periods the writing itself
// left without a sample: the sum over the gaps between consecutive writes of floor(gap / period).
// 0 when the thread kept its pace; on a machine loaded far beyond its cores a write can wait
// longer than the period for the CPU, and those misses are real.
std::uint64_t writeEvery(bus::Writer<msg::RobotState>& writer, int count,
                         std::chrono::milliseconds pause, std::chrono::milliseconds period) {
  std::uint64_t allowed = 0;
  auto last = std::chrono::steady_clock::now();
  for (int i = 0; i < count; ++i) {
    EXPECT_TRUE(writer.write(msg::RobotState{}));
    const auto now = std::chrono::steady_clock::now();
    allowed += static_cast<std::uint64_t>((now - last) / period);
    last = now;
    std::this_thread::sleep_for(pause);
  }
  return allowed;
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
  const auto overridden =
      bus::detail::applyOverride(bus::topics::kRobotState.spec, {.deadline = 5ms});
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
  ASSERT_TRUE(waitUntil([&] { return writer.write(msg::RobotState{}) && reader.waitFor(got, 2ms); },
                        5000ms));
  // Writes every 2 ms keep the 20 ms deadline: no miss (measured 0), except where a write itself
  // came more than a period after the one before (+1: the delivery of the sample after such a gap
  // may be later still on the reader's side).
  const std::uint64_t stalls = writeEvery(writer, 100, 2ms, 20ms);
  const auto w0 = writer.status().deadline_missed, r0 = reader.status().deadline_missed;
  EXPECT_LE(w0, stalls);
  EXPECT_LE(r0, stalls + 1);
  // silence: every 20 ms that pass count one miss on each side, reported within a quarter period
  const auto silence_start = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(300ms);
  const auto periods = static_cast<std::uint64_t>(
      (std::chrono::steady_clock::now() - silence_start) / 20ms);  // 15 when the sleep is on time
  const auto w = writer.status().deadline_missed - w0, r = reader.status().deadline_missed - r0;
  EXPECT_GE(w + 3, periods);  // the last period may not be reported yet, the first began early
  EXPECT_LE(w, periods + 1);
  EXPECT_GE(r + 3, periods);
  EXPECT_LE(r, periods + 1);
  EXPECT_GE(w, 10u);
  EXPECT_GE(r, 10u);
  EXPECT_GE(reader_events.load(), 1);
  // writing again stops the count
  ASSERT_TRUE(writer.write(msg::RobotState{}));
  ASSERT_TRUE(reader.waitFor(got, 1000ms));
  std::this_thread::sleep_for(10ms);  // a miss collected just before the write is reported by now
  const auto w2 = writer.status().deadline_missed;
  const std::uint64_t stalls2 = writeEvery(writer, 25, 2ms, 20ms);
  EXPECT_LE(writer.status().deadline_missed, w2 + stalls2);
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
  ASSERT_TRUE(waitUntil([&] { return writer.write(msg::RobotState{}) && reader.waitFor(got, 2ms); },
                        5000ms));
  EXPECT_EQ(writer.status().incompatible_qos, 0u);
  EXPECT_EQ(reader.status().incompatible_qos, 0u);
  // the reader's own 5 ms deadline is watched: writes every 10 ms miss it once or twice each,
  // while the writer's 20 ms is kept, but for writes that themselves came late
  const auto w_before = writer.status().deadline_missed;
  const std::uint64_t stalls = writeEvery(writer, 10, 10ms, 20ms);
  EXPECT_GE(reader.status().deadline_missed, 10u);
  EXPECT_LE(writer.status().deadline_missed - w_before, stalls);
}

INSTANTIATE_TEST_SUITE_P(Vendors, LocalDeadlineTest,
                         ::testing::Values(Vendor::kInproc, Vendor::kFast, Vendor::kCyclone),
                         [](const auto& info) { return std::string(bus::toString(info.param)); });

}  // namespace
