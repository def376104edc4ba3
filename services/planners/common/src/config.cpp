#include "stride/planners/config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <sstream>

namespace stride::planners {

namespace {

std::string describe(const YAML::Node& node) {
  std::ostringstream os;
  os << node;
  return os.str();
}

[[noreturn]] void fail(const std::string& file, const std::string& key, const std::string& value,
                       const std::string& why) {
  throw ConfigError(file + ": key '" + key + "' = '" + value + "': " + why);
}

double readDouble(const YAML::Node& node, const std::string& file, const std::string& key) {
  if (!node.IsScalar()) fail(file, key, describe(node), "expected a number");
  try {
    const double v = node.as<double>();
    if (!std::isfinite(v)) fail(file, key, describe(node), "expected a finite number");
    return v;
  } catch (const YAML::Exception&) {
    fail(file, key, describe(node), "expected a number");
  }
}

}  // namespace

KeyReader numberKey(const std::string& file, double& out) {
  return [&out, file](const YAML::Node& n, const std::string& k) { out = readDouble(n, file, k); };
}

KeyReader integerKey(const std::string& file, int& out) {
  return [&out, file](const YAML::Node& n, const std::string& k) {
    const double v = readDouble(n, file, k);
    if (v != std::floor(v) || std::abs(v) > 1e9) fail(file, k, describe(n), "expected an integer");
    out = static_cast<int>(v);
  };
}

KeyReader boolKey(const std::string& file, bool& out) {
  return [&out, file](const YAML::Node& n, const std::string& k) {
    try {
      out = n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(file, k, describe(n), "expected true or false");
    }
  };
}

void readConfigFile(const std::filesystem::path& path, const std::map<std::string, KeyReader>& keys,
                    const std::string& what) {
  const std::string file = path.string();
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    throw ConfigError(file + ": cannot open the " + what + " config file");
  } catch (const YAML::Exception& e) {
    throw ConfigError(file + ": malformed YAML: " + e.what());
  }
  if (root.IsNull()) return;
  if (!root.IsMap()) throw ConfigError(file + ": expected a map of " + what + " settings");
  for (const auto& entry : root) {
    const std::string key = entry.first.as<std::string>();
    const auto it = keys.find(key);
    if (it == keys.end()) fail(file, key, describe(entry.second), "unknown key");
    it->second(entry.second, key);
  }
}

void requireSetting(bool ok, const std::string& source, const std::string& key, double value,
                    const std::string& why) {
  if (ok) return;
  std::ostringstream os;
  os << value;
  fail(source, key, os.str(), why);
}

}  // namespace stride::planners
