// stride-conformance-app: one side of one conformance case, for the ctest driver that runs every
// vendor pair as separate processes (tests/conformance/run_pair.sh).
//
//   stride-conformance-app --dds fast|cyclone|inproc --role pub|sub|both --case NAME --domain N
//                          [--peer-dds VENDOR] [--timeout-ms MS]
//   stride-conformance-app --list
//
// --role both runs the two sides in two threads of this process (pub on --dds, sub on --peer-dds,
// default the same); that is how the in-process backend is tested. Exit status: 0 pass, 1 fail,
// 2 bad usage.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>

#include "stride/conformance/cases.hpp"

namespace {

int usage(const std::string& why) {
  std::fprintf(stderr,
               "stride-conformance-app: %s\n"
               "usage: stride-conformance-app --dds fast|cyclone|inproc --role pub|sub|both "
               "--case NAME --domain N [--peer-dds VENDOR] [--timeout-ms MS] | --list\n",
               why.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  namespace sc = stride::conformance;
  std::string role, case_name, peer_dds;
  long timeout_ms = 10'000;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    auto value = [&](std::string& out) {
      if (i + 1 >= argc) return false;
      out = argv[++i];
      return true;
    };
    std::string text;
    if (arg == "--list") {
      for (const auto& c : sc::allCases()) {
        std::printf("%.*s\t%d\t%.*s\n", static_cast<int>(c.name.size()), c.name.data(),
                    c.domains_used, static_cast<int>(c.asserts.size()), c.asserts.data());
      }
      return 0;
    } else if (arg == "--role") {
      if (!value(role)) return usage("--role needs a value");
    } else if (arg == "--case") {
      if (!value(case_name)) return usage("--case needs a value");
    } else if (arg == "--peer-dds") {
      if (!value(peer_dds)) return usage("--peer-dds needs a value");
    } else if (arg == "--timeout-ms") {
      if (!value(text)) return usage("--timeout-ms needs a value");
      char* end = nullptr;
      timeout_ms = std::strtol(text.c_str(), &end, 10);
      if (*end != '\0' || timeout_ms <= 0) return usage("bad --timeout-ms '" + text + "'");
    } else if (arg == "--dds" || arg == "--domain") {
      ++i;  // read by the bus helpers below
    } else if (arg.rfind("--dds=", 0) == 0 || arg.rfind("--domain=", 0) == 0) {
    } else {
      return usage("unknown argument '" + std::string(arg) + "'");
    }
  }
  const sc::Case* c = sc::findCase(case_name);
  if (c == nullptr) return usage("unknown case '" + case_name + "' (see --list)");
  if (role != "pub" && role != "sub" && role != "both") {
    return usage("--role must be pub, sub or both, not '" + role + "'");
  }
  try {
    sc::CaseOptions options;
    options.vendor = stride::bus::vendorFromArgs(argc, argv);
    options.domain = stride::bus::domainFromArgs(argc, argv);
    options.timeout = std::chrono::milliseconds(timeout_ms);
    if (options.domain + c->domains_used - 1 > stride::bus::kMaxDomainId) {
      return usage("case " + case_name + " needs domains " + std::to_string(options.domain) + ".." +
                   std::to_string(options.domain + c->domains_used - 1));
    }
    sc::CaseResult result;
    if (role == "both") {
      sc::CaseOptions sub_options = options;
      if (!peer_dds.empty()) sub_options.vendor = stride::bus::parseVendor(peer_dds);
      result = sc::runInOneProcess(*c, options, sub_options);
    } else {
      result = (role == "pub" ? c->pub : c->sub)(options);
    }
    std::printf("%s %s %s [%s, domain %d]: %s\n", result.ok ? "PASS" : "FAIL", case_name.c_str(),
                role.c_str(), std::string(stride::bus::toString(options.vendor)).c_str(),
                options.domain, result.message.c_str());
    std::fflush(stdout);
    return result.ok ? 0 : 1;
  } catch (const stride::bus::BusError& e) {
    std::fprintf(stderr, "stride-conformance-app: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "FAIL %s %s: exception: %s\n", case_name.c_str(), role.c_str(), e.what());
    return 1;
  }
}
