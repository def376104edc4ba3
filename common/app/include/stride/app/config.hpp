// One reader for every YAML file stride loads (service configs, scenarios, gait settings), and one
// error format for all of them:
//
//   <file>:<line>: <key> = '<value>': <why>        e.g.
//   deploy/config/mpc.yaml:12: Q_Theta[1] = 'big': not a number
//
// A reader is typed and checked at the point of use: read(key, out, bounds) leaves `out` at its
// default when the key is absent and throws ConfigError when the value is malformed or out of
// range. Every key a program reads is known; ConfigFile::finish() reports the first key of the file
// that nothing read (a misspelt key is an error, not a silently ignored setting). Load at start-up
// only: the reader allocates.
#pragma once

#include <Eigen/Core>
#include <initializer_list>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace YAML {
class Node;
}

namespace stride::app {

/// A bad configuration value or file; what() is the one-line message in the format above.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Inclusive bounds for a number; open_low excludes the lower bound (e.g. "> 0").
struct Bounds {
  double low{-1e300};
  double high{1e300};
  bool open_low{false};
  [[nodiscard]] static Bounds positive() { return {0.0, 1e300, true}; }
  [[nodiscard]] static Bounds nonNegative() { return {0.0, 1e300, false}; }
  [[nodiscard]] static Bounds closed(double lo, double hi) { return {lo, hi, false}; }
};

class ConfigFile;

/// A mapping in a YAML file (the file's top level, or a nested map or list entry).
class ConfigNode {
 public:
  [[nodiscard]] bool has(std::string_view key) const;
  /// The nested map `key` (an empty node when absent); a value that is not a map is an error.
  [[nodiscard]] ConfigNode child(std::string_view key) const;
  /// The keys of this map, in file order (a map whose keys are data, e.g. joint names).
  [[nodiscard]] std::vector<std::string> keys() const;
  /// The entries of the list `key`, each a map (an empty list when absent).
  [[nodiscard]] std::vector<ConfigNode> list(std::string_view key) const;

  void read(std::string_view key, double& out, Bounds bounds = {}) const;
  void read(std::string_view key, int& out, int low, int high) const;
  void read(std::string_view key, std::uint64_t& out) const;
  void read(std::string_view key, bool& out) const;
  void read(std::string_view key, std::string& out) const;
  void read(std::string_view key, std::vector<std::string>& out) const;
  /// A list of exactly out.size() numbers (Eigen fixed-size vector).
  template <int N>
  void read(std::string_view key, Eigen::Matrix<double, N, 1>& out, Bounds bounds = {}) const {
    std::vector<double> values;
    if (!readNumbers(key, N, values, bounds)) return;
    for (int i = 0; i < N; ++i) out(i) = values[static_cast<std::size_t>(i)];
  }
  /// A list of numbers of any length (count < 0) or of exactly `count`.
  void read(std::string_view key, std::vector<double>& out, int count = -1,
            Bounds bounds = {}) const;
  /// One of the named values, e.g. readEnum(key, mode, {{"lockstep", kLockstep}, ...}).
  template <class E>
  void readEnum(std::string_view key, E& out,
                std::initializer_list<std::pair<std::string_view, E>> names) const {
    std::string text;
    if (!readEnumName(key, text)) return;
    std::string allowed;
    for (const auto& [name, value] : names) {
      if (text == name) {
        out = value;
        return;
      }
      allowed += (allowed.empty() ? "" : ", ") + std::string(name);
    }
    fail(key, "expected one of " + allowed);
  }

  /// Marks `key` and everything under it as read by another reader (e.g. a section another
  /// library parses from the same file), so that finish() does not call it unknown.
  void ignore(std::string_view key) const;

  /// Throws ConfigError for `key` of this map, in the house format, with the value when present.
  [[noreturn]] void fail(std::string_view key, const std::string& why) const;
  /// The dotted path of this node in the file ("" for the top level).
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] const std::string& file() const;

 private:
  friend class ConfigFile;
  struct Shared;
  ConfigNode(std::shared_ptr<Shared> shared, std::shared_ptr<const YAML::Node> node,
             std::string path);
  [[nodiscard]] bool find(std::string_view key, YAML::Node& out) const;
  [[nodiscard]] std::string keyPath(std::string_view key) const;
  bool readNumbers(std::string_view key, int count, std::vector<double>& out, Bounds b) const;
  bool readEnumName(std::string_view key, std::string& out) const;

  std::shared_ptr<Shared> shared_;
  std::shared_ptr<const YAML::Node> node_;
  std::string path_;
};

/// A YAML file opened for reading. Throws ConfigError when it cannot be read or parsed, or when
/// its top level is not a map.
class ConfigFile {
 public:
  explicit ConfigFile(const std::string& path);
  /// The same, from text (tests; `name` stands for the file in messages).
  static ConfigFile fromString(const std::string& text, const std::string& name);

  [[nodiscard]] ConfigNode root() const;
  /// Throws ConfigError naming the first key that nothing read ("unknown key").
  void finish() const;
  [[nodiscard]] const std::string& path() const;

 private:
  ConfigFile() = default;
  void open(const std::string& text, const std::string& name);
  std::shared_ptr<ConfigNode::Shared> shared_;
};

}  // namespace stride::app
