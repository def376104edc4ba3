// The command line of stride-topic, parsed without side effects (for the tool and its fuzz target,
// tests/fuzz/fuzz_topic_options.cpp). Bad input throws TopicUsageError with a one-line reason; the
// tool prints it with the usage text and exits 2.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace stride::bus::tools {

class TopicUsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TopicOptions {
  std::string command;
  std::string topic;
  double wait_s{1.0};
  double window_s{1.0};
  double duration_s{0.0};  // 0: unlimited
  double rate_hz{10.0};
  long count{0};  // 0: unlimited
};

// Bounds of the numeric options: large enough for any real use, small enough that every
// conversion (to long, to a chrono period) is defined.
inline constexpr double kMaxSeconds = 1e7;  // about 116 days
inline constexpr double kMaxRateHz = 1e6;
inline constexpr double kMaxCount = 1e15;

inline double parseNumber(const std::string& option, const std::string& text, double max) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !(value >= 0) || !(value <= max)) {
    throw TopicUsageError("option " + option + ": '" + text + "' is not a number in [0, " +
                          std::to_string(static_cast<long long>(max)) + "]");
  }
  return value;
}

/// args: the arguments after the program name.
inline TopicOptions parseTopicOptions(const std::vector<std::string>& args) {
  TopicOptions o;
  std::vector<std::string> positional;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw TopicUsageError("option " + arg + " needs a value");
      return args[++i];
    };
    if (arg == "--dds" || arg == "--domain") {
      value();  // parsed by stride::bus
    } else if (arg.rfind("--dds=", 0) == 0 || arg.rfind("--domain=", 0) == 0) {
    } else if (arg == "--count") {
      o.count = static_cast<long>(parseNumber("--count", value(), kMaxCount));
    } else if (arg == "--duration") {
      o.duration_s = parseNumber("--duration", value(), kMaxSeconds);
    } else if (arg == "--window") {
      o.window_s = std::max(0.05, parseNumber("--window", value(), kMaxSeconds));
    } else if (arg == "--rate") {
      o.rate_hz = parseNumber("--rate", value(), kMaxRateHz);
    } else if (arg == "--wait") {
      o.wait_s = parseNumber("--wait", value(), kMaxSeconds);
    } else if (arg == "-h" || arg == "--help") {
      throw TopicUsageError("help");
    } else if (arg.rfind("--", 0) == 0) {
      throw TopicUsageError("unknown option '" + arg + "'");
    } else {
      positional.push_back(arg);
    }
  }
  if (positional.empty()) throw TopicUsageError("missing command");
  o.command = positional[0];
  if (o.command == "list") {
    if (positional.size() != 1) throw TopicUsageError("list takes no topic");
  } else if (o.command == "echo" || o.command == "hz" || o.command == "pub") {
    if (positional.size() != 2) throw TopicUsageError(o.command + " needs exactly one TOPIC");
    o.topic = positional[1];
  } else {
    throw TopicUsageError("unknown command '" + o.command + "'");
  }
  return o;
}

}  // namespace stride::bus::tools
