// Reading a planner's YAML config: keys are the original papers' symbols; absent keys keep their
// defaults; an unknown key or a bad value throws ConfigError whose what() names the file, the key
// and the value (one line).
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>

namespace YAML {
class Node;
}

namespace stride::planners {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads one key's value into the settings.
using KeyReader = std::function<void(const YAML::Node& value, const std::string& key)>;

/// Builders for the usual kinds of value (the file name goes into the messages).
[[nodiscard]] KeyReader numberKey(const std::string& file, double& out);
[[nodiscard]] KeyReader integerKey(const std::string& file, int& out);
[[nodiscard]] KeyReader boolKey(const std::string& file, bool& out);

/// Loads `path` and runs the reader of every key it has.
void readConfigFile(const std::filesystem::path& path, const std::map<std::string, KeyReader>& keys,
                    const std::string& what);

/// Throws ConfigError "<source>: key '<key>' = '<value>': <why>" unless ok.
void requireSetting(bool ok, const std::string& source, const std::string& key, double value,
                    const std::string& why);

}  // namespace stride::planners
