// Determinism of the lockstep loop across processes (the guide: the same scenario gives the same
// trajectory bit for bit). stride-plant and stride-wbc run as separate processes through
// deploy/launch.sh, 2 s of sim of standing with a 20 N push (push_xy.yaml's first push), twice on
// the same vendor and then on the other vendor and across vendors. Asserts that the plant's CSV
// logs (9 significant digits of every state, torque, contact and disturbance column, every tick)
// are byte-identical: nothing in the loop may depend on wall-clock timing, discovery order or
// re-sent samples, only on the messages.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "launch_run.hpp"
#include "stride/bus/test_domains.hpp"

namespace {

using stride::wbc::testing::launchPlantAndWbc;

// fixed domains of the wbc range (stride/bus/test_domains.hpp): +4 .. +7
constexpr int kFirstDomain = stride::bus::test_domains::kWbc.first + 4;
static_assert(stride::bus::test_domains::kWbc.contains(kFirstDomain + 3));

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The first line where two logs differ, for the failure message.
std::string firstDifference(const std::string& a, const std::string& b) {
  std::stringstream sa(a), sb(b);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool ga = static_cast<bool>(std::getline(sa, la)),
               gb = static_cast<bool>(std::getline(sb, lb));
    if (!ga && !gb) return "none";
    if (la != lb || ga != gb)
      return "line " + std::to_string(line) + ":\n  " + la.substr(0, 300) + "\n  " +
             lb.substr(0, 300);
  }
}

TEST(WbcLockstepDeterminism, SameLogsOnRepeatAndAcrossVendors) {
  struct Case {
    const char* dds;
    const char* tag;
  };
  const Case cases[] = {{"cyclone", "det_cyclone_1"},
                        {"cyclone", "det_cyclone_2"},
                        {"fast", "det_fast"},
                        {"plant=fast,wbc=cyclone", "det_fast_cyclone"}};
  std::string reference, reference_tag;
  int domain = kFirstDomain;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.dds);
    const auto run = launchPlantAndWbc(c.dds, domain++, "push_xy", 2.0, c.tag);
    ASSERT_FALSE(run.summary.is_null());
    ASSERT_EQ(run.summary["end_reason"].get<std::string>(), "duration") << run.summary.dump(2);
    ASSERT_EQ(run.summary["ticks"].get<int>(), 2000);
    EXPECT_FALSE(run.summary["fell"].get<bool>());
    const std::string csv = readFile(run.summary["csv"].get<std::string>());
    ASSERT_GT(csv.size(), 100000u) << "a log of 2000 ticks";
    if (reference.empty()) {
      reference = csv;
      reference_tag = c.tag;
      continue;
    }
    EXPECT_TRUE(csv == reference) << c.tag << " differs from " << reference_tag << " at "
                                  << firstDifference(reference, csv);
  }
}

}  // namespace
