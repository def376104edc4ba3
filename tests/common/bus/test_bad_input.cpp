// Bad input at the bus boundary (issue 2, section 8): every case gives a BusError with a one-line
// message naming the culprit, or, in the hot path, a rejected and counted message.
#include <dds/dds.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <thread>

#include "stride.h"  // Cyclone's generated C types, to inject what a stride Writer refuses to send
#include "stride/bus/bus.hpp"
#include "stride/bus/test_domains.hpp"
#include "stride/msg/cyclone_convert.hpp"

namespace {

using namespace std::chrono_literals;
namespace bus = stride::bus;
namespace msg = stride::msg;
using bus::Vendor;

// fixed (stride/bus/test_domains.hpp): 110..112
int testDomain() { return bus::test_domains::kTestBadInput; }

// Runs f, expects a BusError whose one-line message contains every needle.
template <class F>
void expectBusError(F&& f, std::initializer_list<std::string> needles) {
  try {
    f();
    ADD_FAILURE() << "no BusError thrown";
  } catch (const bus::BusError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    for (const auto& needle : needles) EXPECT_NE(what.find(needle), std::string::npos) << what;
  }
}

std::string writeTempFile(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name + "_" + std::to_string(getpid());
  std::ofstream(path) << text;
  return path;
}

TEST(BadInput, UnknownVendorNamesTheVendor) {
  expectBusError([] { bus::parseVendor("rti"); }, {"unknown DDS vendor", "'rti'"});
  const char* argv[] = {"svc", "--dds", "opensplice"};
  expectBusError([&] { bus::vendorFromArgs(3, argv); }, {"'opensplice'"});
  const char* argv_eq[] = {"svc", "--dds=zenoh"};
  expectBusError([&] { bus::vendorFromArgs(2, argv_eq); }, {"'zenoh'"});
  const char* argv_missing[] = {"svc", "--dds"};
  expectBusError([&] { bus::vendorFromArgs(2, argv_missing); }, {"--dds"});
  setenv("STRIDE_DDS", "bogus", 1);
  const char* argv_none[] = {"svc"};
  expectBusError([&] { bus::vendorFromArgs(1, argv_none); }, {"'bogus'", "STRIDE_DDS"});
  unsetenv("STRIDE_DDS");
  EXPECT_EQ(bus::vendorFromArgs(1, argv_none), Vendor::kFast);
  const char* argv_ok[] = {"svc", "--dds", "cyclone"};
  EXPECT_EQ(bus::vendorFromArgs(3, argv_ok), Vendor::kCyclone);
}

TEST(BadInput, DomainOutOfRangeNamesTheValue) {
  for (Vendor v : {Vendor::kInproc, Vendor::kFast, Vendor::kCyclone}) {
    expectBusError([&] { bus::makeParticipant({.vendor = v, .domain_id = 233}); },
                   {"domain id 233", "[0, 232]"});
    expectBusError([&] { bus::makeParticipant({.vendor = v, .domain_id = -1}); }, {"domain id -1"});
  }
  const char* argv[] = {"svc", "--domain", "12a"};
  expectBusError([&] { bus::domainFromArgs(3, argv); }, {"'12a'", "--domain"});
  const char* argv_big[] = {"svc", "--domain=500"};
  expectBusError([&] { bus::domainFromArgs(2, argv_big); }, {"'500'"});
  const char* argv_ok[] = {"svc", "--domain", "7"};
  EXPECT_EQ(bus::domainFromArgs(3, argv_ok), 7);
}

TEST(BadInput, UnreadableProfileFileNamesTheFile) {
  for (Vendor v : {Vendor::kFast, Vendor::kCyclone}) {
    expectBusError(
        [&] {
          bus::makeParticipant(
              {.vendor = v, .domain_id = testDomain(), .profile_file = "/nonexistent/profile.xml"});
        },
        {"cannot read", "'/nonexistent/profile.xml'"});
  }
}

TEST(BadInput, InvalidFastDdsProfileNamesTheFile) {
  const auto garbage = writeTempFile(
      "fast_garbage.xml", "<dds><profiles><participant profile_name=\"stride_participant\"><rtps>");
  expectBusError(
      [&] {
        bus::makeParticipant(
            {.vendor = Vendor::kFast, .domain_id = testDomain(), .profile_file = garbage});
      },
      {"invalid Fast DDS profile", garbage});
}

TEST(BadInput, FastDdsProfileWithoutStrideParticipantNamesTheProfile) {
  const auto other = writeTempFile(
      "fast_other.xml",
      "<?xml version=\"1.0\"?><dds xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\">"
      "<profiles><participant "
      "profile_name=\"someone_else\"><rtps/></participant></profiles></dds>");
  expectBusError(
      [&] {
        bus::makeParticipant(
            {.vendor = Vendor::kFast, .domain_id = testDomain(), .profile_file = other});
      },
      {other, "stride_participant"});
}

TEST(BadInput, InvalidCycloneProfileNamesTheFile) {
  const auto garbage = writeTempFile(
      "cyclone_garbage.xml", "<CycloneDDS><Domain><General><NoSuchSetting>1</NoSuchSetting>");
  expectBusError(
      [&] {
        bus::makeParticipant(
            {.vendor = Vendor::kCyclone, .domain_id = testDomain() + 1, .profile_file = garbage});
      },
      {"invalid Cyclone DDS profile", garbage});
}

TEST(BadInput, TopicTypeMismatchNamesTopicAndTypes) {
  for (Vendor v : {Vendor::kInproc, Vendor::kFast, Vendor::kCyclone}) {
    auto p = bus::makeParticipant({.vendor = v, .domain_id = testDomain()});
    // by name from the table, with the wrong C++ type
    expectBusError([&] { bus::Reader<msg::JointCommand> r(*p, "stride/robot_state"); },
                   {"topic-type mismatch", "stride/robot_state", "stride::RobotState",
                    "stride::JointCommand"});
    expectBusError([&] { bus::Writer<msg::RobotState> w(*p, "stride/no_such_topic"); },
                   {"unknown topic", "stride/no_such_topic"});
    // one name, two types in one participant
    const auto a = bus::makeTopic<msg::RobotState>("test/clash", bus::qos::kStateStream);
    const auto b = bus::makeTopic<msg::JointCommand>("test/clash", bus::qos::kStateStream);
    bus::Writer<msg::RobotState> first(*p, a);
    expectBusError([&] { bus::Reader<msg::JointCommand> second(*p, b); },
                   {"topic-type mismatch", "test/clash", "stride::RobotState"});
  }
}

TEST(BadInput, HistoryDepthOverrideMustBePositive) {
  auto p = bus::makeParticipant({.vendor = Vendor::kInproc, .domain_id = 0});
  expectBusError(
      [&] { bus::Writer<msg::RobotState> w(*p, bus::topics::kRobotState, {.history_depth = 0}); },
      {"history depth 0", "stride/robot_state"});
}

// A raw Cyclone writer (not a stride Writer, which refuses NaN) sends a NaN; every stride reader,
// whatever its vendor, drops it at the boundary and counts it, and still accepts the next good one.
class NanOnTheWire : public ::testing::TestWithParam<Vendor> {};

TEST_P(NanOnTheWire, ReaderRejectsAndCountsNonFiniteSamples) {
  const int domain = testDomain() + 2;
  auto p = bus::makeParticipant({.vendor = GetParam(), .domain_id = domain, .name = "reader"});
  // a Cyclone bus participant first, so the raw one below shares its loopback configuration
  auto cyclone = bus::makeParticipant({.vendor = Vendor::kCyclone, .domain_id = domain});
  const std::string name = "test/nan_wire_" + std::string(bus::toString(GetParam()));
  const auto topic = bus::makeTopic<msg::RobotState>(name, bus::qos::kStateStream);
  bus::Reader<msg::RobotState> reader(*p, topic);

  const dds_entity_t raw_participant = dds_create_participant(domain, nullptr, nullptr);
  ASSERT_GT(raw_participant, 0);
  const dds_entity_t raw_topic =
      dds_create_topic(raw_participant, &stride_RobotState_desc, name.c_str(), nullptr, nullptr);
  ASSERT_GT(raw_topic, 0);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_deadline(qos, DDS_MSECS(20));
  dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos, 1, &xcdr1);
  const dds_entity_t raw_writer = dds_create_writer(raw_participant, raw_topic, qos, nullptr);
  dds_delete_qos(qos);
  ASSERT_GT(raw_writer, 0);

  stride_RobotState bad{};
  bad.joint_position[7] = std::nan("");
  stride_RobotState good{};
  good.tick = 42;
  msg::RobotState got;
  bool rejected = false;
  for (int i = 0; i < 1000 && !rejected; ++i) {
    ASSERT_GE(dds_write(raw_writer, &bad), 0);
    std::this_thread::sleep_for(5ms);
    rejected = reader.status().rejected_invalid > 0;
  }
  EXPECT_TRUE(rejected);
  EXPECT_FALSE(reader.takeLatest(got));  // nothing non-finite reached the caller
  bool received = false;
  for (int i = 0; i < 500 && !received; ++i) {
    ASSERT_GE(dds_write(raw_writer, &good), 0);
    received = reader.waitFor(got, 5ms);
  }
  ASSERT_TRUE(received);
  EXPECT_EQ(got.tick, 42u);
  dds_delete(raw_participant);
}

INSTANTIATE_TEST_SUITE_P(DdsVendors, NanOnTheWire,
                         ::testing::Values(Vendor::kFast, Vendor::kCyclone),
                         [](const auto& info) { return std::string(bus::toString(info.param)); });

}  // namespace
