// Every conformance case against the in-process backend, both sides in two threads of this
// process: the same cases the ctest driver runs between Fast DDS and Cyclone DDS processes.
#include <gtest/gtest.h>

#include <set>
#include <sstream>
#include <string>

#include "stride/conformance/cases.hpp"

namespace sc = stride::conformance;

class InprocConformance : public ::testing::TestWithParam<std::string> {};

TEST_P(InprocConformance, BothSidesPass) {
  const sc::Case* c = sc::findCase(GetParam());
  ASSERT_NE(c, nullptr);
  sc::CaseOptions options{.vendor = stride::bus::Vendor::kInproc,
                          .domain = 3,
                          .timeout = std::chrono::milliseconds(8000)};
  const sc::CaseResult result = sc::runInOneProcess(*c, options, options);
  EXPECT_TRUE(result.ok) << c->asserts << ": " << result.message;
}

std::vector<std::string> caseNames() {
  std::vector<std::string> names;
  for (const auto& c : sc::allCases()) names.emplace_back(c.name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(AllCases, InprocConformance, ::testing::ValuesIn(caseNames()),
                         [](const auto& info) { return info.param; });

// The CMake list that generates the two-process tests names every case.
TEST(ConformanceSuite, CtestListsEveryCase) {
  std::set<std::string> listed;
  std::istringstream in(STRIDE_CONFORMANCE_CASES);
  for (std::string name; std::getline(in, name, ',');) listed.insert(name);
  for (const auto& c : sc::allCases()) {
    EXPECT_TRUE(listed.count(std::string(c.name)))
        << "case '" << c.name << "' has no two-process ctest in tests/conformance/CMakeLists.txt";
  }
}
