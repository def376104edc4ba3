// The conformance suite's own checks can fail: the field-by-field comparison names the first
// differing field, and the completeness check catches a leaf left at its default.
#include <gtest/gtest.h>

#include "stride/conformance/fill.hpp"
#include "stride/conformance/fill_check.hpp"

namespace sc = stride::conformance;
namespace msg = stride::msg;

namespace {
template <class T>
T pattern(std::uint32_t seed) {
  T m{};
  sc::Filler f(seed);
  sc::fill(m, f);
  return m;
}
}  // namespace

TEST(Fill, PatternsSetEveryLeafAndDifferBetweenSeeds) {
  const auto a = pattern<msg::LocomotionPlan>(0);
  const auto b = pattern<msg::LocomotionPlan>(1);
  EXPECT_EQ(sc::defaultLeaf(msg::toJson(a), true), "");
  EXPECT_EQ(sc::defaultLeaf(msg::toJson(b), false), "");
  EXPECT_FALSE(a == b);
  // the last elements of arrays and the bounded strings are filled too
  EXPECT_NE(a.knots[31].moment[2], 0.0);
  EXPECT_NE(a.next_footsteps[1].liftoff_time_ns, 0);
  EXPECT_EQ(pattern<msg::ServiceHealth>(0).reason.size(), 127u);
  EXPECT_EQ(pattern<msg::RobotState>(0).header.source_id.size(), 31u);
  // pattern 1 carries shorter strings, so a short string follows a long one on the wire
  EXPECT_EQ(pattern<msg::RobotState>(1).header.source_id.size(), 15u);
}

TEST(Fill, FirstDifferenceNamesTheField) {
  const auto expected = pattern<msg::RobotState>(0);
  auto got = expected;
  got.joint_position[17] = 0.0;
  const std::string d = sc::firstDifference(msg::toJson(expected), msg::toJson(got));
  EXPECT_EQ(d.rfind("joint_position[17]: expected", 0), 0u) << d;
  EXPECT_EQ(sc::firstDifference(msg::toJson(expected), msg::toJson(expected)), "");
}

TEST(Fill, DefaultLeafCatchesAnUnfilledField) {
  auto m = pattern<msg::TerrainEstimate>(0);
  m.grid_known[1023] = false;
  EXPECT_EQ(sc::defaultLeaf(msg::toJson(m), true), "grid_known[1023] = false");
  m = pattern<msg::TerrainEstimate>(0);
  m.planes[3].support_count = 0;
  EXPECT_EQ(sc::defaultLeaf(msg::toJson(m), true), "planes[3].support_count = 0");
  auto plan = pattern<msg::LocomotionPlan>(0);
  plan.contact_mode = msg::ContactMode::CONTACT_DOUBLE_SUPPORT;
  EXPECT_NE(sc::defaultLeaf(msg::toJson(plan), true).find("default enumerator"), std::string::npos);
  EXPECT_NE(sc::defaultLeaf(msg::toJson(msg::RobotState{}), false), "");
}
