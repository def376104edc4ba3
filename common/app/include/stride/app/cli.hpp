// Command lines and stopping, the same for every stride service and tool:
//
//   stride::app::CommandLine cli("stride-wbc", "[--config FILE] [--duration S] ...");
//   cli.option("config").option("duration").option("dds").option("domain").flag("quiet");
//   if (!cli.parse(argc, argv)) return cli.exitCode();      // usage or a bad argument, printed
//   const double duration = cli.seconds("duration", 0.0);   // ConfigError names the option
//
// Options are --name VALUE or --name=VALUE; an unknown option is an error. StopFlag turns SIGINT
// and SIGTERM into a flag the service loop polls.
#pragma once

#include <atomic>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace stride::app {

class CommandLine {
 public:
  CommandLine(std::string program, std::string usage);
  /// Declares an option that takes a value.
  CommandLine& option(const std::string& name);
  /// Declares an option without a value.
  CommandLine& flag(const std::string& name);
  /// Parses argv. False on --help (usage printed, exit 0) or a bad argument (one line and the
  /// usage on stderr, exit kExitBadInput); exitCode() says which.
  [[nodiscard]] bool parse(int argc, char** argv);
  [[nodiscard]] int exitCode() const { return exit_code_; }

  [[nodiscard]] bool has(const std::string& name) const;
  [[nodiscard]] std::optional<std::string> value(const std::string& name) const;
  [[nodiscard]] std::string value(const std::string& name, const std::string& fallback) const;
  /// A number of seconds ≥ 0 (> 0 when `positive`); throws ConfigError naming the option.
  [[nodiscard]] double seconds(const std::string& name, double fallback,
                               bool positive = false) const;
  [[nodiscard]] double number(const std::string& name, double fallback) const;
  [[nodiscard]] const std::string& program() const { return program_; }
  void printUsage() const;

 private:
  std::string program_, usage_;
  std::map<std::string, bool> declared_;  // name -> takes a value
  std::map<std::string, std::string> values_;
  int exit_code_{0};
};

/// SIGINT and SIGTERM set a process-wide flag (installed once, by the first StopFlag).
class StopFlag {
 public:
  StopFlag();
  [[nodiscard]] bool requested() const;
  [[nodiscard]] const std::atomic<bool>* flag() const;
};

/// The folder of stride's configuration files: $STRIDE_CONFIG_DIR, else deploy/config of the
/// source tree this binary was built from.
[[nodiscard]] std::string configDir();
/// configDir() + "/" + name.
[[nodiscard]] std::string configPath(const std::string& name);

}  // namespace stride::app
