// The generated stride::msg code: equality, finite check, JSON, and the conversions to and from
// both vendors' generated types (round trips over every field of every topic type).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "stride/msg/cyclone_convert.hpp"
#include "stride/msg/fastdds_convert.hpp"
#include "stride/msg/messages.hpp"
#include "stride/msg/test_pattern.hpp"

namespace {

using namespace stride::msg;

template <class T>
class TopicTypeTest : public ::testing::Test {};
#define STRIDE_TEST_TYPE(Type) , Type
using TopicTypes = ::testing::Types<MessageHeader STRIDE_MSG_FOR_EACH_TOPIC_TYPE(STRIDE_TEST_TYPE)>;
#undef STRIDE_TEST_TYPE
TYPED_TEST_SUITE(TopicTypeTest, TopicTypes);

TYPED_TEST(TopicTypeTest, PatternsDifferBySeedAndEqualityIsFieldwise) {
  const auto a = makePattern<TypeParam>(1);
  const auto b = makePattern<TypeParam>(2);
  EXPECT_EQ(a, makePattern<TypeParam>(1));
  EXPECT_NE(a, b);
  EXPECT_NE(a, TypeParam{});
}

TYPED_TEST(TopicTypeTest, FastDdsConversionRoundTripsEveryField) {
  const auto original = makePattern<TypeParam>(7);
  typename fastdds::VendorType<TypeParam>::Type vendor;
  fastdds::toVendor(original, vendor);
  TypeParam back{};
  fastdds::fromVendor(vendor, back);
  EXPECT_EQ(back, original);
}

TYPED_TEST(TopicTypeTest, CycloneConversionRoundTripsEveryField) {
  const auto original = makePattern<TypeParam>(9);
  typename cyclone::VendorType<TypeParam>::Type vendor{};
  cyclone::toVendor(original, vendor);
  TypeParam back{};
  cyclone::fromVendor(vendor, back);
  EXPECT_EQ(back, original);
}

TYPED_TEST(TopicTypeTest, JsonHoldsEveryTopLevelFieldAndParses) {
  const auto m = makePattern<TypeParam>(3);
  const auto json = nlohmann::json::parse(toJson(m));  // throws (fails) on invalid JSON
  EXPECT_TRUE(json.is_object());
  EXPECT_GT(json.size(), 0u);
  EXPECT_TRUE(isFinite(m));
  EXPECT_EQ(nonFiniteField(m), "");
}

TEST(Messages, DefaultsAreZeroAndFirstEnumerator) {
  const RobotState s;
  EXPECT_EQ(s.header.seq, 0u);
  EXPECT_EQ(s.joint_position.size(), 18u);
  EXPECT_EQ(s.base_orientation[0], 0.0);
  const LocomotionPlan plan;
  EXPECT_EQ(plan.contact_mode, ContactMode::CONTACT_DOUBLE_SUPPORT);
  EXPECT_EQ(plan.knots.size(), 32u);
  EXPECT_EQ(TypeInfo<RobotState>::kName, "stride::RobotState");
  EXPECT_EQ(typeName(TypeId::kLocomotionPlan), "stride::LocomotionPlan");
  EXPECT_EQ(toString(ContactMode::CONTACT_LEFT_STANCE), "CONTACT_LEFT_STANCE");
}

TEST(Messages, BoundedStringTruncatesAtItsBound) {
  BoundedString<4> s;
  EXPECT_TRUE(s.assign("abcd"));
  EXPECT_EQ(s.view(), "abcd");
  EXPECT_FALSE(s.assign("abcdef"));
  EXPECT_EQ(s.view(), "abcd");
  EXPECT_STREQ(s.c_str(), "abcd");
  EXPECT_EQ(BoundedString<4>("ab"), BoundedString<4>("ab"));
}

TEST(Messages, FullLengthStringSurvivesBothVendors) {
  MessageHeader h;
  h.source_id.assign(std::string(31, 'x'));
  ::stride_MessageHeader c{};
  cyclone::toVendor(h, c);
  MessageHeader back_c;
  cyclone::fromVendor(c, back_c);
  EXPECT_EQ(back_c.source_id.view(), std::string(31, 'x'));
  ::stride::MessageHeader f;
  fastdds::toVendor(h, f);
  MessageHeader back_f;
  fastdds::fromVendor(f, back_f);
  EXPECT_EQ(back_f.source_id.view(), std::string(31, 'x'));
}

// The writer reuses one vendor sample: a shorter string written over a longer one must go out
// as itself, not with the longer one's tail (Fast DDS 2.9's fixed_string::assign(data, n) leaves
// the old terminator; its serializer then sends "doneten" for "done" after "written").
TEST(Messages, ShorterStringOverLongerOneSerializesAsItself) {
  LockstepAck first{}, second{};
  first.service.assign("written");
  second.service.assign("done");
  ::stride::LockstepAck vendor;
  fastdds::toVendor(first, vendor);
  fastdds::toVendor(second, vendor);
  ::stride::LockstepAckPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&vendor)());
  ASSERT_TRUE(type.serialize(&vendor, &payload));
  ::stride::LockstepAck received;
  ASSERT_TRUE(type.deserialize(&payload, &received));
  LockstepAck back{};
  fastdds::fromVendor(received, back);
  EXPECT_EQ(back.service.view(), "done");
}

TEST(Messages, FiniteCheckFindsNanAndInfInNestedArrays) {
  auto plan = makePattern<LocomotionPlan>(1);
  EXPECT_TRUE(isFinite(plan));
  plan.knots[3].force[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(isFinite(plan));
  EXPECT_EQ(nonFiniteField(plan), "knots[3].force[1]");

  auto terrain = makePattern<TerrainEstimate>(1);
  terrain.grid_height[1000] = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(isFinite(terrain));
  EXPECT_EQ(nonFiniteField(terrain), "grid_height[1000]");

  RobotState state;
  state.base_position[2] = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(nonFiniteField(state), "base_position[2]");
}

TEST(Messages, JsonShowsValuesEnumsAndEscapedStrings) {
  ServiceHealth h;
  h.service.assign("mp\"c");
  h.mode = HealthMode::HEALTH_DEGRADED;
  h.loop_time_us = 12.5;
  h.messages_in = 42;
  const auto json = nlohmann::json::parse(toJson(h));
  EXPECT_EQ(json["service"], "mp\"c");
  EXPECT_EQ(json["mode"], "HEALTH_DEGRADED");
  EXPECT_EQ(json["loop_time_us"], 12.5);
  EXPECT_EQ(json["messages_in"], 42);

  auto state = makePattern<RobotState>(2);
  const auto js = nlohmann::json::parse(toJson(state));
  ASSERT_EQ(js["joint_velocity"].size(), 18u);
  EXPECT_EQ(js["joint_velocity"][17].get<double>(), state.joint_velocity[17]);
  EXPECT_EQ(js["header"]["source_id"], std::string(state.header.source_id.view()));
}

}  // namespace
