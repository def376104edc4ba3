// stride-link-faults: checks and shows the link faults a service would apply.
//
//   stride-link-faults [--scenario FILE] [--mode lockstep|realtime] [--faults TEXT]... [--json]
//
// Reads them as every service does (stride::bus::loadLinkFaults: the scenario's link_faults, then
// --faults options, else $STRIDE_LINK_FAULTS) and prints one line per topic and side, or with
// --json one JSON object per line. Exit 0 when they are valid (also when there are none), 2 with
// the parser's one-line error (source:line: key = 'value': why) on stderr otherwise.
// deploy/launch.sh runs it before it starts anything.
#include <cstdio>
#include <cstring>
#include <string>

#include "stride/bus/fault_config.hpp"

int main(int argc, char** argv) {
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--json") {
      json = true;
    } else if (a == "-h" || a == "--help") {
      std::printf(
          "usage: stride-link-faults [--scenario FILE] [--mode lockstep|realtime] [--faults "
          "TEXT]... [--json]\n");
      return 0;
    } else if (a == "--scenario" || a == "--mode" || a == "--faults") {
      ++i;  // the value, read by loadLinkFaults
    } else if (a.rfind("--scenario=", 0) != 0 && a.rfind("--mode=", 0) != 0 &&
               a.rfind("--faults=", 0) != 0) {
      std::fprintf(stderr, "stride-link-faults: unknown option '%s' (see --help)\n", argv[i]);
      return 2;
    }
  }
  try {
    const stride::bus::LinkFaultSet set = stride::bus::loadLinkFaults(argc, argv);
    for (const auto& s : set.specs) {
      if (json) {
        std::string out;
        stride::bus::appendJson(out, s);
        std::printf("%s\n", out.c_str());
      } else {
        std::printf("%s  [%s]\n", s.describe().c_str(), s.source.c_str());
      }
    }
    if (set.empty() && !json) std::printf("no link faults\n");
    return 0;
  } catch (const stride::bus::FaultConfigError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
