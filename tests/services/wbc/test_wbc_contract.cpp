// The interface contract of stride-wbc, checked on the running binary over real DDS (Fast DDS and
// Cyclone DDS): the declared topics with the table's QoS; exactly one JointCommand per RobotState,
// answering its seq; joint damping (and HEALTH_SAFE_STOP) once the state stream goes stale; a NaN
// state, sent by a raw Cyclone writer (a stride Writer refuses to send one), never reaches the
// controller: stride-wbc's reader drops it at the bus boundary, the heartbeat counts it in
// rejected_invalid, and the answers go on.
#include <dds/dds.h>
#include <gtest/gtest.h>

#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "stride.h"  // Cyclone's generated C types: the raw writer of the NaN case
#include "stride/bus/test_domains.hpp"
#include "stride/contract/contract.hpp"
#include "stride/model/model.hpp"
#include "stride/msg/cyclone_convert.hpp"
#include "stride/test_support/robot_messages.hpp"
#include "stride/test_support/wait.hpp"

namespace sc = stride::contract;
namespace bus = stride::bus;
namespace msg = stride::msg;
using namespace std::chrono_literals;
using stride::test_support::waitUntil;

// stride-wbc's declaration. JointCommand is event-driven (one per RobotState; 100 Hz damping when
// the state is stale); the heartbeat is 1 Hz, too slow to measure in the window.
const sc::ServiceContract kWbcContract{"wbc",
                                       {{"stride/joint_command", sc::Direction::kPublishes},
                                        {"stride/service_health", sc::Direction::kPublishes},
                                        {"stride/robot_state", sc::Direction::kSubscribes},
                                        {"stride/locomotion_plan", sc::Direction::kSubscribes},
                                        {"stride/sim_clock", sc::Direction::kSubscribes}}};

namespace {

// Whether any heartbeat from index `from` on has this mode and a reason containing `text`.
bool anyHealth(const std::vector<msg::ServiceHealth>& health, std::size_t from,
               msg::HealthMode mode, const std::string& text) {
  for (std::size_t i = from; i < health.size(); ++i)
    if (health[i].mode == mode &&
        std::string(health[i].reason.view()).find(text) != std::string::npos)
      return true;
  return false;
}

msg::RobotState standingState(std::int64_t sim_time_ns) {
  msg::RobotState s = stride::test_support::nominalRobotState(sim_time_ns);
  s.header.source_id.assign("contract-test");
  return s;
}

class WbcContract : public ::testing::TestWithParam<bus::Vendor> {
 protected:
  // fixed domains of the wbc range (stride/bus/test_domains.hpp): kWbc.first + 0 and + 1
  int domain() const {
    return stride::bus::test_domains::kWbc.first + (GetParam() == bus::Vendor::kFast ? 0 : 1);
  }
  std::string logFile() const {
    return std::string(STRIDE_BINARY_DIR) + "/stride-wbc-contract-" +
           std::string(bus::toString(GetParam())) + ".log";
  }
};

TEST(WbcContractDeclaration, IsSound) { EXPECT_TRUE(sc::validate(kWbcContract).empty()); }

TEST_P(WbcContract, KeepsItsContract) {
  sc::ServiceProcess wbc(STRIDE_BINARY_DIR "/bin/stride-wbc", GetParam(), domain(), {}, logFile());
  const auto report = sc::checkContract(kWbcContract, {.vendor = GetParam(), .domain = domain()});
  EXPECT_TRUE(report.ok) << report.summary();
  EXPECT_TRUE(wbc.running()) << "stride-wbc died, see " << logFile();
}

TEST_P(WbcContract, OneCommandPerStateSafeModesAndNan) {
  sc::ServiceProcess wbc(STRIDE_BINARY_DIR "/bin/stride-wbc", GetParam(), domain(), {}, logFile());
  auto participant = bus::makeParticipant(
      {.vendor = GetParam(), .domain_id = domain(), .name = "wbc-contract-test"});
  bus::Writer<msg::RobotState> state_out(*participant, bus::topics::kRobotState);
  bus::Reader<msg::JointCommand> cmd_in(*participant, bus::topics::kJointCommand);
  bus::Reader<msg::ServiceHealth> health_in(*participant, bus::topics::kServiceHealth);
  std::mutex mutex;
  std::map<std::uint64_t, int> answers;  // state_seq -> commands seen
  int damping_commands = 0;
  cmd_in.onData([&](const msg::JointCommand& c) {
    std::lock_guard lock(mutex);
    if (c.state_seq == 0) {
      damping_commands += (c.pd_enabled && c.kd[0] > 0.0 && c.torque[0] == 0.0) ? 1 : 0;
    } else {
      ++answers[c.state_seq];
    }
  });
  std::vector<msg::ServiceHealth> health;
  health_in.onData([&](const msg::ServiceHealth& h) {
    std::lock_guard lock(mutex);
    health.push_back(h);
  });
  // wait for the service's readers and writers
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while ((state_out.status().matched < 1 || cmd_in.status().matched < 1) &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(20ms);
  ASSERT_GE(state_out.status().matched, 1) << "stride-wbc never subscribed, see " << logFile();
  ASSERT_TRUE(wbc.running());

  // the raw writer of the NaN case (2. below), matched before the exchange starts; a Cyclone bus
  // participant first, so that the raw one shares its loopback configuration
  auto cyclone = bus::makeParticipant(
      {.vendor = bus::Vendor::kCyclone, .domain_id = domain(), .name = "wbc-contract-raw"});
  const dds_entity_t raw_participant = dds_create_participant(domain(), nullptr, nullptr);
  ASSERT_GT(raw_participant, 0);
  const dds_entity_t raw_topic = dds_create_topic(raw_participant, &stride_RobotState_desc,
                                                  "stride/robot_state", nullptr, nullptr);
  ASSERT_GT(raw_topic, 0);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_deadline(qos, DDS_MSECS(20));  // the table's offer; a longer one would not match
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos, 1, &xcdr1);
  const dds_entity_t raw_writer = dds_create_writer(raw_participant, raw_topic, qos, nullptr);
  dds_delete_qos(qos);
  ASSERT_GT(raw_writer, 0);
  dds_publication_matched_status_t matched{};
  for (int i = 0; i < 500 && matched.current_count < 1; ++i) {
    (void)dds_get_publication_matched_status(raw_writer, &matched);
    if (matched.current_count < 1) std::this_thread::sleep_for(20ms);
  }
  ASSERT_GE(matched.current_count, 1u) << "the raw writer never matched stride-wbc's reader";

  // Discovery is not symmetric: our reader can have matched stride-wbc's command writer before that
  // writer has matched our reader, and an answer written then never reaches us (CI saw the first
  // of 200 answers missing). So states go out until one answer comes back, and the exchange
  // counts from the next state on.
  std::int64_t sim = 0;
  bool answering = false;
  for (int attempt = 0; attempt < 50 && !answering; ++attempt) {
    sim += 1'000'000;
    ASSERT_TRUE(state_out.write(standingState(sim)));
    const std::uint64_t seq = state_out.lastSeq();
    answering = waitUntil(
        mutex, [&] { return answers.count(seq) > 0; }, 200ms);
  }
  ASSERT_TRUE(answering) << "stride-wbc never answered a state, see " << logFile();
  std::this_thread::sleep_for(200ms);  // a late answer to an earlier warm-up state lands here
  const std::uint64_t first_seq = state_out.lastSeq() + 1;
  {
    std::lock_guard lock(mutex);
    answers.clear();
  }

  // 1. lockstep-like exchange: each state waits for its answer
  constexpr int kStates = 200;
  int unanswered = 0;
  for (int i = 0; i < kStates; ++i) {
    sim += 1'000'000;
    ASSERT_TRUE(state_out.write(standingState(sim)));
    const std::uint64_t seq = state_out.lastSeq();
    const bool answered = waitUntil(mutex, [&] { return answers.count(seq) > 0; });
    unanswered += answered ? 0 : 1;
  }
  std::this_thread::sleep_for(100ms);  // late duplicates would show up here
  {
    std::lock_guard lock(mutex);
    EXPECT_EQ(unanswered, 0);
    EXPECT_EQ(answers.size(), static_cast<std::size_t>(kStates));
    for (const auto& [seq, count] : answers) EXPECT_EQ(count, 1) << "state seq " << seq;
    EXPECT_EQ(answers.begin()->first, first_seq);
    EXPECT_EQ(answers.rbegin()->first, first_seq + kStates - 1);
  }

  std::size_t health_mark = 0;  // heartbeats before the stream first pauses
  {
    std::lock_guard lock(mutex);
    health_mark = health.size();
  }
  // 2. NaN on the wire: a raw Cyclone writer (for the Fast DDS case too: the vendors interoperate)
  // sends the IDL sample directly, past the finite check of a stride Writer. stride-wbc's reader
  // drops it and counts it (heartbeat rejected_invalid), never answers it, and answers the next
  // good state.
  std::uint64_t rejected_before = 0;  // what the heartbeats counted before the NaN
  {
    std::lock_guard lock(mutex);
    for (const auto& h : health) rejected_before = std::max(rejected_before, h.rejected_invalid);
  }
  constexpr std::uint64_t kNanSeq = 900'000;  // a seq the test's own writer never reaches
  msg::RobotState bad = standingState(sim + 1'000'000);
  bad.header.seq = kNanSeq;
  bad.header.source_id.assign("contract-raw");
  stride_RobotState raw{};
  stride::msg::cyclone::toVendor(bad, raw);
  raw.joint_velocity[2] = std::numeric_limits<double>::quiet_NaN();
  ASSERT_EQ(dds_write(raw_writer, &raw), DDS_RETCODE_OK);
  // counted by stride-wbc: a heartbeat (1 Hz, or at a mode change) reports one more rejection
  const bool counted = waitUntil(
      mutex,
      [&] { return !health.empty() && health.back().rejected_invalid >= rejected_before + 1; },
      10000ms);
  EXPECT_TRUE(counted) << "stride-wbc's heartbeat never counted the NaN state (rejected_invalid "
                       << rejected_before << " before it)";
  sim += 2'000'000;
  ASSERT_TRUE(state_out.write(standingState(sim)));
  const std::uint64_t good_seq = state_out.lastSeq();
  waitUntil(mutex, [&] { return answers.count(good_seq) > 0; });
  std::this_thread::sleep_for(100ms);  // a (wrong) answer to the NaN state would show up here
  {
    std::lock_guard lock(mutex);
    EXPECT_EQ(answers.count(kNanSeq), 0u) << "stride-wbc answered the NaN state";
    EXPECT_EQ(answers.count(good_seq), 1u) << "the state after a NaN state was not answered";
    EXPECT_EQ(answers.size(), static_cast<std::size_t>(kStates + 1));
    EXPECT_EQ(health.back().rejected_invalid, rejected_before + 1) << "one NaN state was sent";
    // standing balance while the states flowed: standing is a mode of the gait (no velocity
    // command), not a fallback, so the heartbeat is OK without a planner
    EXPECT_TRUE(anyHealth(health, 0, msg::HealthMode::HEALTH_OK, ""));
    damping_commands = 0;
  }
  dds_delete(raw_participant);

  // 3. stale state: joint damping (100 Hz) and SAFE_STOP once the stream is older than the
  // configured 50 ms; waited for with the loaded-machine limit of waitUntil, not a fixed sleep
  waitUntil(mutex, [&] {
    return damping_commands >= 10 &&
           anyHealth(health, health_mark, msg::HealthMode::HEALTH_SAFE_STOP, "stale");
  });
  {
    std::lock_guard lock(mutex);
    EXPECT_GE(damping_commands, 10) << "no joint-damping commands on a stale state stream";
    EXPECT_TRUE(anyHealth(health, health_mark, msg::HealthMode::HEALTH_SAFE_STOP, "stale"));
    health_mark = health.size();
  }
  // 4. the state comes back: answered again, and the heartbeat leaves SAFE_STOP
  sim += 1'000'000;
  ASSERT_TRUE(state_out.write(standingState(sim)));
  const std::uint64_t back_seq = state_out.lastSeq();
  waitUntil(mutex, [&] {
    return answers.count(back_seq) > 0 &&
           anyHealth(health, health_mark, msg::HealthMode::HEALTH_OK, "");
  });
  std::this_thread::sleep_for(100ms);  // a duplicate answer would show up here
  {
    std::lock_guard lock(mutex);
    EXPECT_EQ(answers.count(back_seq), 1u);
    // back to standing balance (and, 50 ms later, stale again: this test stops sending)
    EXPECT_TRUE(anyHealth(health, health_mark, msg::HealthMode::HEALTH_OK, ""));
  }
  EXPECT_TRUE(wbc.running());
}

INSTANTIATE_TEST_SUITE_P(Vendors, WbcContract,
                         ::testing::Values(bus::Vendor::kFast, bus::Vendor::kCyclone),
                         [](const auto& info) { return std::string(bus::toString(info.param)); });

}  // namespace
