// stride-topic's command line (common/bus/tools/topic_options.hpp): the bytes, split at newlines,
// are the arguments. It must return options within their bounds or throw TopicUsageError.
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "topic_options.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args(1);
  for (std::size_t i = 0; i < size; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\n') {
      args.emplace_back();
    } else {
      args.back().push_back(c);
    }
  }
  namespace tools = stride::bus::tools;
  try {
    const tools::TopicOptions o = tools::parseTopicOptions(args);
    if (!(o.rate_hz >= 0 && o.rate_hz <= tools::kMaxRateHz) || o.count < 0 ||
        !(o.duration_s >= 0 && o.duration_s <= tools::kMaxSeconds) || !(o.window_s >= 0.05) ||
        !(o.wait_s >= 0) || o.command.empty()) {
      stride::fuzz::finding("options out of their bounds");
    }
  } catch (const tools::TopicUsageError& e) {
    stride::fuzz::checkErrorMessage(e, "");
  }
  return 0;
}
