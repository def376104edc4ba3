#include "stride/conformance/fill_check.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "stride/conformance/fill.hpp"

namespace stride::conformance {
namespace {

using nlohmann::json;

std::string firstDiff(const json& a, const json& b, const std::string& path) {
  if (a.type() != b.type()) return path + ": expected " + a.dump() + ", got " + b.dump();
  if (a.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it) {
      const std::string sub = path.empty() ? it.key() : path + "." + it.key();
      if (!b.contains(it.key())) return sub + ": missing";
      if (auto d = firstDiff(it.value(), b.at(it.key()), sub); !d.empty()) return d;
    }
    return {};
  }
  if (a.is_array()) {
    if (a.size() != b.size()) return path + ": array sizes differ";
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (auto d = firstDiff(a[i], b[i], path + "[" + std::to_string(i) + "]"); !d.empty()) {
        return d;
      }
    }
    return {};
  }
  if (a != b) return path + ": expected " + a.dump() + ", got " + b.dump();
  return {};
}

std::string findDefault(const json& j, const std::string& path, bool booleans_true) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string sub = path.empty() ? it.key() : path + "." + it.key();
      if (auto d = findDefault(it.value(), sub, booleans_true); !d.empty()) return d;
    }
    return {};
  }
  if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (auto d = findDefault(j[i], path + "[" + std::to_string(i) + "]", booleans_true);
          !d.empty()) {
        return d;
      }
    }
    return {};
  }
  if (j.is_number() && j.get<double>() == 0.0) return path + " = 0";
  if (j.is_boolean() && booleans_true && !j.get<bool>()) return path + " = false";
  if (j.is_string()) {
    const auto s = j.get<std::string>();
    if (s.empty()) return path + " = \"\"";
    if (std::find(kDefaultEnumerators.begin(), kDefaultEnumerators.end(), s) !=
        kDefaultEnumerators.end()) {
      return path + " = " + s + " (the default enumerator)";
    }
  }
  if (j.is_null()) return path + " = null";
  return {};
}

}  // namespace

std::string firstDifference(std::string_view expected_json, std::string_view got_json) {
  try {
    return firstDiff(json::parse(expected_json), json::parse(got_json), "");
  } catch (const json::exception& e) {
    return std::string("(JSON of the message does not parse: ") + e.what() + ")";
  }
}

std::string defaultLeaf(std::string_view json_text, bool booleans_true) {
  try {
    return findDefault(json::parse(json_text), "", booleans_true);
  } catch (const json::exception& e) {
    return std::string("(JSON of the message does not parse: ") + e.what() + ")";
  }
}

}  // namespace stride::conformance
