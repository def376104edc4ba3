// Field-level diagnostics over the generated JSON of a message (stride::msg::toJson).
#pragma once

#include <string>
#include <string_view>

namespace stride::conformance {

// The path of the first leaf that differs between two JSON texts of the same type, with both
// values, e.g. "joint_position[17]: expected 1.5, got 0". Empty when they are equal.
std::string firstDifference(std::string_view expected_json, std::string_view got_json);

// The path of the first leaf still at its default: 0, "", the first enumerator of an IDL enum, or
// (when booleans_true) false. Empty when every leaf was set. Guards the suite against a pattern
// that leaves a field untested.
std::string defaultLeaf(std::string_view json, bool booleans_true);

}  // namespace stride::conformance
