// stride::bus on each backend (inproc, Fast DDS, Cyclone DDS) inside one process: round trips of
// every topic type, keep-last-1 semantics, callbacks, transient-local late joiners, QoS events.
// Same-vendor pairs take the vendor's in-process path; the Fast DDS <-> Cyclone DDS cases go over
// UDP loopback (the wire), with the default loopback profiles.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <thread>

#include "stride/bus/bus.hpp"
#include "stride/bus/test_domains.hpp"
#include "stride/msg/test_pattern.hpp"
#include "stride/test_support/wait.hpp"

namespace {

using namespace std::chrono_literals;
using stride::bus::Vendor;
namespace bus = stride::bus;
namespace msg = stride::msg;
using stride::test_support::waitUntil;

// A domain of its own per test process, so parallel ctest runs (conformance, other engineers)
// on this host do not cross-talk.
// fixed (stride/bus/test_domains.hpp): 100, and 101 for the isolation test
int testDomain() { return bus::test_domains::kTestBus; }

// The fields the bus stamps, copied so that a received sample can be compared field-wise.
template <class T>
T withStamps(T expected, const T& received) {
  expected.header.seq = received.header.seq;
  expected.header.wall_time_ns = received.header.wall_time_ns;
  return expected;
}

// Each test gets a fresh topic name, so leftovers of a previous test cannot match.
std::string_view freshName(const char* base) {
  static std::atomic<int> counter{0};
  static std::vector<std::unique_ptr<std::string>> names;
  names.push_back(
      std::make_unique<std::string>(std::string("test/") + base + "_" + std::to_string(counter++)));
  return *names.back();
}

class BusVendorTest : public ::testing::TestWithParam<Vendor> {
 protected:
  std::unique_ptr<bus::Participant> participant(const char* name) {
    return bus::makeParticipant({.vendor = GetParam(), .domain_id = testDomain(), .name = name});
  }
};

// Writes sample every few ms until the reader has one; returns it.
template <class T>
bool writeUntilReceived(bus::Writer<T>& writer, bus::Reader<T>& reader, const T& sample, T& got) {
  for (int i = 0; i < 2500; ++i) {
    EXPECT_TRUE(writer.write(sample));
    if (reader.waitFor(got, 2ms)) return true;
  }
  return false;
}

template <class T>
void expectRoundTrip(bus::Participant& a, bus::Participant& b, std::uint32_t seed) {
  const auto topic = bus::makeTopic<T>(freshName("roundtrip"), bus::qos::kStateStream);
  bus::Reader<T> reader(b, topic);
  bus::Writer<T> writer(a, topic);
  const T sample = msg::makePattern<T>(seed);
  T got{};
  ASSERT_TRUE(writeUntilReceived(writer, reader, sample, got)) << msg::TypeInfo<T>::kName;
  EXPECT_EQ(got, withStamps(sample, got)) << msg::TypeInfo<T>::kName;
  EXPECT_GE(got.header.seq, 1u);
  EXPECT_LE(got.header.seq, writer.lastSeq());
  EXPECT_GT(got.header.wall_time_ns, 0);
}

TEST_P(BusVendorTest, EveryTopicTypeRoundTripsEveryField) {
  auto pub = participant("pub");
  auto sub = participant("sub");
#define STRIDE_ROUND_TRIP(Type) expectRoundTrip<msg::Type>(*pub, *sub, __LINE__);
  STRIDE_MSG_FOR_EACH_TOPIC_TYPE(STRIDE_ROUND_TRIP)
#undef STRIDE_ROUND_TRIP
}

TEST_P(BusVendorTest, ClosedLoopStateToCommandInOneProcess) {
  // plant -> controller -> plant, with the controller answering in its onData callback
  auto plant = participant("plant");
  auto controller = participant("wbc");
  const auto state_topic =
      bus::makeTopic<msg::RobotState>(freshName("state"), bus::qos::kStateStream);
  const auto cmd_topic =
      bus::makeTopic<msg::JointCommand>(freshName("cmd"), bus::qos::kStateStream);
  bus::Writer<msg::RobotState> state_out(*plant, state_topic);
  bus::Reader<msg::JointCommand> cmd_in(*plant, cmd_topic);
  bus::Reader<msg::RobotState> state_in(*controller, state_topic);
  bus::Writer<msg::JointCommand> cmd_out(*controller, cmd_topic);
  state_in.onData([&](const msg::RobotState& s) {
    msg::JointCommand cmd;
    cmd.state_seq = s.header.seq;
    cmd.torque[0] = s.joint_position[0] * 2.0;
    cmd_out.write(cmd);
  });
  ASSERT_TRUE(
      waitUntil([&] { return state_out.status().matched >= 1 && cmd_in.status().matched >= 1; }));
  msg::RobotState state;
  int answered = 0;
  for (int tick = 1; tick <= 200 && answered < 20; ++tick) {
    state.tick = static_cast<std::uint64_t>(tick);
    state.joint_position[0] = 0.5 * tick;
    ASSERT_TRUE(state_out.write(state));
    msg::JointCommand cmd;
    if (!cmd_in.waitFor(cmd, 200ms)) continue;  // reliable, but the first ticks may race discovery
    // keep-last-1 may skip an answer, never reorder or invent one
    EXPECT_LE(cmd.state_seq, state_out.lastSeq());
    EXPECT_DOUBLE_EQ(cmd.torque[0], static_cast<double>(cmd.state_seq));
    ++answered;
  }
  EXPECT_EQ(answered, 20);
}

TEST_P(BusVendorTest, TakeLatestKeepsOnlyTheNewestSample) {
  auto p = participant("p");
  const auto topic =
      bus::makeTopic<msg::VelocityCommand>(freshName("latest"), bus::qos::kStateStream);
  bus::Reader<msg::VelocityCommand> reader(*p, topic);
  bus::Writer<msg::VelocityCommand> writer(*p, topic);
  ASSERT_TRUE(waitUntil([&] { return writer.status().matched == 1; }));
  msg::VelocityCommand cmd;
  EXPECT_FALSE(reader.takeLatest(cmd));
  EXPECT_FALSE(reader.waitFor(cmd, 20ms));  // times out, nothing sent yet
  for (int i = 1; i <= 5; ++i) {
    cmd.vx = i;
    ASSERT_TRUE(writer.write(cmd));
  }
  ASSERT_TRUE(waitUntil([&] { return reader.status().samples >= 5; }));
  msg::VelocityCommand got;
  ASSERT_TRUE(reader.takeLatest(got));
  EXPECT_EQ(got.vx, 5.0);
  EXPECT_EQ(got.header.seq, 5u);
  EXPECT_FALSE(reader.takeLatest(got));  // taken: nothing new
}

TEST_P(BusVendorTest, TransientLocalLateJoinerGetsTheLastSample) {
  auto p = participant("p");
  auto late = participant("late");
  const auto topic = bus::makeTopic<msg::SimClock>(freshName("config"), bus::qos::kConfiguration);
  bus::Writer<msg::SimClock> writer(*p, topic);
  msg::SimClock clock;
  for (int i = 1; i <= 3; ++i) {
    clock.tick = static_cast<std::uint64_t>(i);
    ASSERT_TRUE(writer.write(clock));
  }
  bus::Reader<msg::SimClock> reader(*late, topic);
  msg::SimClock got;
  ASSERT_TRUE(reader.waitFor(got, 5s));
  EXPECT_EQ(got.tick, 3u);
}

TEST_P(BusVendorTest, OnDataReplaysWhatArrivedBeforeItWasSet) {
  // a transient-local history may arrive while the Reader is being constructed (inproc: always)
  auto p = participant("p");
  auto late = participant("late");
  const auto topic = bus::makeTopic<msg::LockstepAck>(
      freshName("replay"),
      bus::QosProfile{bus::Reliability::kReliable, bus::Durability::kTransientLocal, 4, 0ms});
  bus::Writer<msg::LockstepAck> writer(*p, topic);
  for (int i = 1; i <= 6; ++i) {
    msg::LockstepAck ack;
    ack.tick = static_cast<std::uint64_t>(i);
    ASSERT_TRUE(writer.write(ack));
  }
  std::vector<std::uint64_t> ticks;  // before the reader: its callback may run until it is gone
  bus::Reader<msg::LockstepAck> reader(*late, topic);
  ASSERT_TRUE(waitUntil([&] { return reader.status().samples >= 4; }));
  reader.onData([&](const msg::LockstepAck& a) { ticks.push_back(a.tick); });
  // the writer keeps the last 4; all 4 reach the callback, oldest first
  EXPECT_EQ(ticks, (std::vector<std::uint64_t>{3, 4, 5, 6}));
}

TEST_P(BusVendorTest, OnDataNullWaitsForACallbackInProgress) {
  // the way to let go of what a callback uses before the Reader goes (stride-topic hz used its
  // window after freeing it, issue #16): after onData(nullptr) no callback runs any more
  auto p = participant("p");
  auto q = participant("q");
  const auto topic = bus::makeTopic<msg::LockstepAck>(freshName("detach"), bus::qos::kEvents);
  bus::Writer<msg::LockstepAck> writer(*p, topic);
  bus::Reader<msg::LockstepAck> reader(*q, topic);
  ASSERT_TRUE(waitUntil([&] { return writer.status().matched >= 1; }));
  std::atomic<bool> inside{false}, finished{false};
  std::atomic<int> calls_after_detach{0};
  std::atomic<bool> detached{false};
  reader.onData([&](const msg::LockstepAck&) {
    if (detached.load()) ++calls_after_detach;
    inside.store(true);
    std::this_thread::sleep_for(100ms);
    finished.store(true);
  });
  // inproc delivers in the writer's thread, so write from another one
  std::thread writing([&] {
    msg::LockstepAck ack;
    for (int i = 0; i < 20 && !detached.load(); ++i) {
      (void)writer.write(ack);
      std::this_thread::sleep_for(5ms);
    }
  });
  ASSERT_TRUE(waitUntil([&] { return inside.load(); }));
  reader.onData(nullptr);
  detached.store(true);
  EXPECT_TRUE(finished.load()) << "onData(nullptr) returned while a callback was still running";
  writing.join();
  (void)writer.write(msg::LockstepAck{});
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(calls_after_detach.load(), 0);
}

TEST_P(BusVendorTest, IncompatibleDeadlineGivesEventsOnBothSides) {
  auto p = participant("p");
  auto q = participant("q");
  const auto topic =
      bus::makeTopic<msg::RobotState>(freshName("deadline_incompat"), bus::qos::kStateStream);
  // the writer offers 100 ms, the reader requests 10 ms: offered > requested cannot match
  bus::Writer<msg::RobotState> writer(*p, topic, {.deadline = 100ms});
  std::atomic<int> reader_events{0};
  bus::Reader<msg::RobotState> reader(*q, topic, {.deadline = 10ms});
  reader.onEvent([&](const bus::BusEvent& e) {
    if (e.kind == bus::EventKind::kIncompatibleQos) ++reader_events;
  });
  EXPECT_TRUE(waitUntil([&] {
    return writer.status().incompatible_qos >= 1 && reader.status().incompatible_qos >= 1;
  }));
  EXPECT_EQ(writer.status().matched, 0);
  EXPECT_EQ(reader.status().matched, 0);
  msg::RobotState got;
  writer.write(msg::RobotState{});
  EXPECT_FALSE(reader.waitFor(got, 100ms));
}

TEST_P(BusVendorTest, DeadlineMissedFiresOnBothSidesAfterTheWriterStops) {
  auto p = participant("p");
  auto q = participant("q");
  const auto topic = bus::makeTopic<msg::RobotState>(freshName("deadline"), bus::qos::kStateStream);
  bus::Writer<msg::RobotState> writer(*p, topic, {.deadline = 20ms});
  bus::Reader<msg::RobotState> reader(*q, topic, {.deadline = 20ms});
  msg::RobotState got;
  ASSERT_TRUE(writeUntilReceived(writer, reader, msg::RobotState{}, got));
  for (int i = 0; i < 10; ++i) {  // on time: no misses expected while writing every 2 ms
    writer.write(msg::RobotState{});
    std::this_thread::sleep_for(2ms);
  }
  const auto before_w = writer.status().deadline_missed;
  const auto before_r = reader.status().deadline_missed;
  // stop writing: 200 ms of silence is about 10 missed periods of 20 ms
  EXPECT_TRUE(waitUntil(
      [&] {
        return writer.status().deadline_missed >= before_w + 3 &&
               reader.status().deadline_missed >= before_r + 3;
      },
      2000ms));
}

TEST_P(BusVendorTest, DeletingTheWriterUnmatchesTheReader) {
  auto p = participant("p");
  auto q = participant("q");
  const auto topic = bus::makeTopic<msg::RobotState>(freshName("unmatch"), bus::qos::kStateStream);
  bus::Reader<msg::RobotState> reader(*q, topic);
  std::atomic<int> unmatched{0};
  reader.onEvent([&](const bus::BusEvent& e) {
    if (e.kind == bus::EventKind::kUnmatched) ++unmatched;
  });
  {
    bus::Writer<msg::RobotState> writer(*p, topic);
    ASSERT_TRUE(waitUntil([&] { return reader.status().matched == 1; }));
  }
  EXPECT_TRUE(waitUntil([&] { return reader.status().matched == 0; }));
  EXPECT_GE(reader.status().unmatched_total, 1u);
  EXPECT_GE(unmatched.load(), 1);
}

TEST_P(BusVendorTest, NonFiniteMessageIsRejectedOnWriteAndCounted) {
  auto p = participant("p");
  const auto topic = bus::makeTopic<msg::RobotState>(freshName("nan"), bus::qos::kStateStream);
  bus::Writer<msg::RobotState> writer(*p, topic);
  bus::Reader<msg::RobotState> reader(*p, topic);
  msg::RobotState bad;
  bad.joint_velocity[4] = std::nan("");
  EXPECT_FALSE(writer.write(bad));
  bad.joint_velocity[4] = 0.0;
  bad.base_position[0] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(writer.write(bad));
  EXPECT_EQ(writer.status().rejected_invalid, 2u);
  EXPECT_EQ(writer.status().samples, 0u);
  EXPECT_EQ(writer.lastSeq(), 0u);  // rejected messages take no sequence number
  msg::RobotState got;
  EXPECT_FALSE(reader.waitFor(got, 50ms));
}

TEST_P(BusVendorTest, DomainsAreIsolated) {
  auto a = bus::makeParticipant({.vendor = GetParam(), .domain_id = testDomain(), .name = "a"});
  auto b = bus::makeParticipant({.vendor = GetParam(), .domain_id = testDomain() + 1, .name = "b"});
  const auto topic = bus::makeTopic<msg::RobotState>(freshName("domains"), bus::qos::kStateStream);
  bus::Writer<msg::RobotState> writer(*a, topic);
  bus::Reader<msg::RobotState> reader(*b, topic);
  msg::RobotState got;
  for (int i = 0; i < 20; ++i) {
    writer.write(msg::RobotState{});
    EXPECT_FALSE(reader.waitFor(got, 10ms));
  }
  EXPECT_EQ(reader.status().matched, 0);
}

TEST_P(BusVendorTest, DiscoveryListsOtherParticipantsEndpointsWithTheirTypes) {
  auto p = participant("p");
  auto q = participant("q");
  const auto name = freshName("discovery");
  // a type outside the table's pairing for this name is still listed, with its type
  bus::Writer<msg::JointCommand> writer(
      *p, bus::makeTopic<msg::JointCommand>(name, bus::qos::kStateStream));
  bus::Reader<msg::RobotState> own_reader(*q, bus::topics::kRobotState);
  auto has = [&](bus::Participant& who, std::string_view topic, std::string_view type,
                 bool is_writer) {
    for (const auto& e : who.discoveredEndpoints()) {
      if (e.topic == topic && e.type == type && e.is_writer == is_writer) return true;
    }
    return false;
  };
  EXPECT_TRUE(waitUntil([&] { return has(*q, name, "stride::JointCommand", true); }));
  EXPECT_TRUE(
      waitUntil([&] { return has(*p, "stride/robot_state", "stride::RobotState", false); }));
  // a participant does not list its own endpoints
  EXPECT_FALSE(has(*p, name, "stride::JointCommand", true));
}

INSTANTIATE_TEST_SUITE_P(AllVendors, BusVendorTest,
                         ::testing::Values(Vendor::kInproc, Vendor::kFast, Vendor::kCyclone),
                         [](const auto& info) { return std::string(bus::toString(info.param)); });

// Fast DDS and Cyclone DDS in one process still meet only on the wire (UDP loopback).
class CrossVendorTest : public ::testing::TestWithParam<std::pair<Vendor, Vendor>> {};

TEST_P(CrossVendorTest, LargeAndSmallTypesCrossVendorsIntact) {
  auto [writer_vendor, reader_vendor] = GetParam();
  auto w = bus::makeParticipant({.vendor = writer_vendor, .domain_id = testDomain(), .name = "w"});
  auto r = bus::makeParticipant({.vendor = reader_vendor, .domain_id = testDomain(), .name = "r"});
  expectRoundTrip<msg::RobotState>(*w, *r, 11);
  expectRoundTrip<msg::LocomotionPlan>(*w, *r, 12);
  expectRoundTrip<msg::TerrainEstimate>(*w, *r, 13);
  expectRoundTrip<msg::ServiceHealth>(*w, *r, 14);
  expectRoundTrip<msg::HeightScan>(*w, *r, 15);  // ~16 kB: Cyclone fragments it (DATA_FRAG)
}

TEST_P(CrossVendorTest, DeletingTheWriterUnmatchesTheOtherVendorsReader) {
  // Cyclone writer -> Fast DDS reader needs GenerateKeyhash in the Cyclone profile
  auto [writer_vendor, reader_vendor] = GetParam();
  auto w = bus::makeParticipant({.vendor = writer_vendor, .domain_id = testDomain(), .name = "w"});
  auto r = bus::makeParticipant({.vendor = reader_vendor, .domain_id = testDomain(), .name = "r"});
  const auto topic = bus::makeTopic<msg::RobotState>(freshName("xunmatch"), bus::qos::kStateStream);
  bus::Reader<msg::RobotState> reader(*r, topic);
  {
    bus::Writer<msg::RobotState> writer(*w, topic);
    msg::RobotState got;
    ASSERT_TRUE(writeUntilReceived(writer, reader, msg::RobotState{}, got));
    // the matched callback may run just after the first data callback
    EXPECT_TRUE(waitUntil([&] { return reader.status().matched == 1; }, 1000ms));
  }
  EXPECT_TRUE(waitUntil([&] { return reader.status().matched == 0; }, 3000ms));
  EXPECT_GE(reader.status().unmatched_total, 1u);
}

INSTANTIATE_TEST_SUITE_P(Pairs, CrossVendorTest,
                         ::testing::Values(std::pair{Vendor::kFast, Vendor::kCyclone},
                                           std::pair{Vendor::kCyclone, Vendor::kFast}),
                         [](const auto& info) {
                           return std::string(bus::toString(info.param.first)) + "_to_" +
                                  std::string(bus::toString(info.param.second));
                         });

TEST(BusTopics, TableIsConsistent) {
  for (const auto& spec : bus::topics::kAll) {
    EXPECT_EQ(bus::topics::find(spec.name), &spec);
    EXPECT_EQ(spec.type_name, msg::typeName(spec.type_id));
    EXPECT_GE(spec.qos.history_depth, 1);
  }
  // state and plan streams: keep-last-1; configuration: reliable + transient-local
  EXPECT_EQ(bus::topics::kRobotState.spec.qos.history_depth, 1);
  EXPECT_EQ(bus::topics::kLocomotionPlan.spec.qos.history_depth, 1);
  EXPECT_EQ(bus::topics::kVelocityCommand.spec.qos.durability, bus::Durability::kTransientLocal);
  EXPECT_EQ(bus::topics::kVelocityCommand.spec.qos.reliability, bus::Reliability::kReliable);
  EXPECT_GT(bus::topics::kRobotState.spec.qos.deadline.count(), 0);
  // a Writer<T> on a Topic<U> does not even compile
  static_assert(!std::is_constructible_v<bus::Writer<msg::RobotState>, bus::Participant&,
                                         const bus::Topic<msg::JointCommand>&>);
  static_assert(std::is_constructible_v<bus::Writer<msg::RobotState>, bus::Participant&,
                                        const bus::Topic<msg::RobotState>&>);
}

}  // namespace
