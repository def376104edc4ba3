// Shared bits of the bus demo services: stop on SIGINT/SIGTERM, simple option parsing.
#pragma once

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <string>
#include <string_view>

namespace stride::demo {

inline std::atomic<bool> g_stop{false};

inline void installStopHandlers() {
  struct sigaction action {};
  action.sa_handler = [](int) { g_stop.store(true); };
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

// The number after `option` (e.g. --rate 200), or fallback; exits 2 with a message when it is not
// a positive number.
inline double numberOption(int argc, char** argv, std::string_view option, double fallback) {
  for (int i = 1; i + 1 < argc; ++i) {
    if (option == argv[i]) {
      char* end = nullptr;
      const double value = std::strtod(argv[i + 1], &end);
      if (*end != '\0' || !(value > 0)) {
        std::fprintf(stderr, "%s: bad value '%s' for %s (expected a positive number)\n", argv[0],
                     argv[i + 1], argv[i]);
        std::exit(2);
      }
      return value;
    }
  }
  return fallback;
}

}  // namespace stride::demo
