// The conformance cases of stride::bus, modelled on the OMG DDS-RTPS interoperability suite: each
// case has a publisher side and a subscriber side that run in separate processes (any vendor pair)
// or in two threads of one process (the in-process backend). The two sides talk over a small
// control channel (two reliable, transient-local topics) so that each side asserts what it saw
// *and* learns whether the other side saw what it had to.
#pragma once

#include <chrono>
#include <span>
#include <string>
#include <string_view>

#include "stride/bus/bus.hpp"

namespace stride::conformance {

enum class Role : std::uint8_t { kPub, kSub };

struct CaseOptions {
  bus::Vendor vendor{bus::Vendor::kFast};
  int domain{0};  // the "domains" case also uses domain + 1
  std::chrono::milliseconds timeout{10'000};
};

struct CaseResult {
  bool ok{false};
  std::string message;  // what passed, or what failed and why
};

using CaseFunction = CaseResult (*)(const CaseOptions&);

struct Case {
  std::string_view name;
  std::string_view asserts;  // one line: what the case asserts
  CaseFunction pub;
  CaseFunction sub;
  int domains_used{1};
};

// Every case, in a fixed order.
std::span<const Case> allCases();
// The case of that name, or nullptr.
const Case* findCase(std::string_view name);

// Runs both sides of a case in two threads of this process (pub on pub_options, sub on
// sub_options); ok when both sides pass.
CaseResult runInOneProcess(const Case& c, const CaseOptions& pub_options,
                           const CaseOptions& sub_options);

}  // namespace stride::conformance
