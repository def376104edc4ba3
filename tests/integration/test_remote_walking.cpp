// The walking stack across hosts (issue #14 §1) and the secure walk (issue #17): the 0.4 m/s flat
// walk with stride-plant and stride-wbc on one emulated host and stride-mpc on another
// (deploy/launch.sh --place plant=a,wbc=a,mpc=b: network namespaces with their own addresses on a
// bridge, unicast discovery with the generated profiles, docs/deploy.md), mixed vendors, in
// lockstep. Each walk is judged by the one-host walk's criteria (tests/support walk_checks.hpp).
// A capture of what the MPC's host sends (tcpdump in the hosts' switch namespace) shows that the
// plans crossed the link: in clear on the open walk, encrypted on the secure one.
//
// Skips, with the reason, where network namespaces cannot be made (no root, no ip).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "stride/bus/test_domains.hpp"
#include "stride/test_support/files.hpp"
#include "stride/test_support/run_log.hpp"
#include "stride/test_support/walk_checks.hpp"

namespace {

namespace fs = std::filesystem;
namespace ts = stride::test_support;
constexpr auto kDomains = stride::bus::test_domains::kRemote;  // this file: 144..146
constexpr int kFirstDomain = 144;
static_assert(kDomains.contains(kFirstDomain) && kDomains.contains(kFirstDomain + 2));
// deploy/launch.sh numbers the hosts in the order of --services: plant (a) is 198.18.0.10, the
// MPC's host b 198.18.0.11
constexpr char kServices[] = "plant,mpc,wbc";
constexpr char kPlace[] = "plant=a,wbc=a,mpc=b";
constexpr char kMpcHostAddress[] = "198.18.0.11";

// Why emulated hosts cannot be made here ("" when they can): the launcher's own check.
std::string hostsUnavailable() {
  const std::string src = STRIDE_SOURCE_DIR;
  const std::string cmd = "bash -c 'STRIDE_LOG_TAG=test; source " + src +
                          "/deploy/lib/common.sh; source " + src +
                          "/deploy/lib/netns.sh; stride_hosts_check' 2>&1";
  std::string out;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return "popen failed";
  char buffer[256];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) out += buffer;
  const int status = pclose(pipe);
  if (status == 0) return "";
  return out.empty() ? "stride_hosts_check failed" : out;
}

#define SKIP_WITHOUT_HOSTS()                                                                   \
  do {                                                                                         \
    const std::string why = hostsUnavailable();                                                \
    if (!why.empty()) {                                                                        \
      std::cout << "SKIP: cannot create emulated hosts (network namespaces): " << why << "\n"; \
      GTEST_SKIP() << why;                                                                     \
    }                                                                                          \
  } while (false)

struct Capture {
  bool made{false};             // tcpdump ran and wrote the file
  std::size_t bytes{0};         // of the capture file
  std::size_t knot_dt_hits{0};  // the 8 bytes of LocomotionPlan.knot_dt = 0.04 (little endian)
};

// The plan's knot_dt, the MPC's T_s = 0.04 s (deploy/config/mpc.yaml), as the 8 bytes of a
// little-endian double: once in every LocomotionPlan sample in clear. Counted in the capture of
// what the MPC's host sent (its only other topics, LockstepAck and ServiceHealth, hold no 0.04).
Capture readCapture(const fs::path& pcap) {
  Capture c;
  if (!fs::exists(pcap)) return c;
  const std::string data = ts::readFile(pcap.string());
  c.made = true;
  c.bytes = data.size();
  const double knot_dt = 0.04;
  char pattern[sizeof knot_dt];
  std::memcpy(pattern, &knot_dt, sizeof knot_dt);  // x86-64: little endian, as XCDR here
  const std::string needle(pattern, sizeof pattern);
  for (auto at = data.find(needle); at != std::string::npos; at = data.find(needle, at + 1))
    ++c.knot_dt_hits;
  return c;
}

std::string captureRunner(const fs::path& pcap) {
  return std::string("bash ") + STRIDE_SOURCE_DIR + "/tests/integration/capture_host.sh " +
         pcap.string() + " " + kMpcHostAddress;
}

ts::LaunchRun walkAcrossHosts(const std::string& dds, int domain, const std::string& tag,
                              double seconds, std::vector<std::string> extra = {},
                              const std::string& runner = "") {
  extra.insert(extra.begin(), {"--place", kPlace});
  return ts::launch({.services = kServices,
                     .dds = dds,
                     .domain = domain,
                     .scenario = "walk_forward",
                     .sim_seconds = seconds,
                     .tag = tag,
                     .extra = std::move(extra),
                     .runner = runner});
}

// the launcher put the MPC on host b and the plant and the controller on host a, and the run
// ended at its duration with the MPC acked at every period
void expectAcrossHosts(const ts::LaunchRun& run) {
  const std::string log = ts::readFile((run.folder / "logs" / "launch.log").string());
  EXPECT_NE(log.find("host b: namespace stride-"), std::string::npos) << log;
  for (const auto& [service, host] :
       {std::pair{"plant", "host a)"}, std::pair{"wbc", "host a)"}, std::pair{"mpc", "host b)"}}) {
    const auto at = log.find(std::string("started ") + service + " (");
    ASSERT_NE(at, std::string::npos) << service << "\n" << log;
    EXPECT_NE(log.substr(at, log.find('\n', at) - at).find(host), std::string::npos)
        << service << " not on " << host << "\n"
        << log;
  }
  const auto& s = run.summary;
  ASSERT_FALSE(s.is_null());
  EXPECT_EQ(s["mode"].get<std::string>(), "lockstep");
  EXPECT_EQ(s["lockstep_acks_dropped"].get<int>(), 0) << "the plant gave up waiting for the MPC";
  // every MPC period of sim time got its plan: 50 Hz from tick 0
  const int periods = static_cast<int>(s["sim_time_s"].get<double>() / 0.02 + 0.5);
  EXPECT_GE(s["plans"]["count"].get<int>(), periods) << s["plans"].dump();
}

// The same walk as on one host: the 0.4 m/s walk's criteria, and the plans crossed the link.
TEST(RemoteWalking, TheMpcOnAnotherHostMixedVendorsWalksAsOnOneHost) {
  SKIP_WITHOUT_HOSTS();
  const fs::path pcap = ts::launchFolder("remote_walk_open_pcap").string() + ".pcap";
  const auto run = walkAcrossHosts("fast,mpc=cyclone", kFirstDomain, "remote_walk_open", 6.0, {},
                                   captureRunner(pcap));
  ts::expectWalks(run, {.vx = 0.4});
  expectAcrossHosts(run);
  EXPECT_GE(run.summary["gait"]["steps"].get<int>(), 12);  // 13 measured in 6 s
  // the MPC's host sent the plans, in clear (the open control of the secure walk below)
  const Capture c = readCapture(pcap);
  std::cout << "open walk across hosts: capture of host b " << c.bytes << " bytes, knot_dt "
            << c.knot_dt_hits << " times; plans " << run.summary["plans"].dump() << "\n";
  if (c.made) {
    // every plan is seen on each switch port it crosses (4 times per plan measured): at least once
    EXPECT_GE(c.knot_dt_hits, run.summary["plans"]["count"].get<std::size_t>())
        << "the plans did not cross the link in clear (" << c.bytes << " bytes captured)";
  } else {
    std::cout << "no capture: " << ts::readFile(pcap.string() + ".log") << "\n";
  }
}

// Lockstep across hosts depends on the messages only: two runs with the vendors swapped, and the
// same walk on one host, give byte-identical logs and touchdown records. The scenario stands for
// 1 s before it walks (start_stop): a velocity command due at tick 0, as walk_forward's, can reach
// the controller a few ticks late while the plant's writers are still being discovered (seen in 2
// of 20 runs across hosts, the walk then starts at tick 3); the plant sends a command 0.1 s ahead
// of its time, so one due at 1 s is in long before it applies (docs/deploy.md).
TEST(RemoteWalking, LockstepAcrossHostsIsByteIdenticalToOneHost) {
  SKIP_WITHOUT_HOSTS();
  auto across = [](const std::string& dds, const std::string& tag) {
    return ts::launch({.services = kServices,
                       .dds = dds,
                       .domain = kFirstDomain + 1,
                       .scenario = "start_stop",
                       .sim_seconds = 4.0,
                       .tag = tag,
                       .extra = {"--place", kPlace}});
  };
  const auto a = across("fast,mpc=cyclone", "remote_walk_det_a");
  const auto b = across("cyclone,mpc=fast", "remote_walk_det_b");
  const auto one = ts::launch({.services = kServices,
                               .dds = "fast",
                               .domain = kFirstDomain + 1,
                               .scenario = "start_stop",
                               .sim_seconds = 4.0,
                               .tag = "remote_walk_det_one",
                               .extra = {}});
  for (const ts::LaunchRun* r : {&a, &b, &one}) {
    ASSERT_FALSE(r->summary.is_null());
    EXPECT_FALSE(r->summary["fell"].get<bool>());
    EXPECT_EQ(r->summary["end_reason"].get<std::string>(), "duration");
  }
  const std::string la = ts::readFile(a.summary["csv"].get<std::string>());
  const std::string lb = ts::readFile(b.summary["csv"].get<std::string>());
  const std::string l1 = ts::readFile(one.summary["csv"].get<std::string>());
  EXPECT_GT(la.size(), 100000u);
  EXPECT_TRUE(la == lb) << "two lockstep runs across hosts differ (see " << a.folder << " and "
                        << b.folder << ")";
  EXPECT_TRUE(la == l1) << "the run across hosts differs from the one on one host (see " << a.folder
                        << " and " << one.folder << ")";
  const std::string ta = ts::readFile(a.runFile("_touchdowns.csv").string());
  EXPECT_FALSE(ta.empty());
  EXPECT_EQ(ta, ts::readFile(b.runFile("_touchdowns.csv").string()));
  EXPECT_EQ(ta, ts::readFile(one.runFile("_touchdowns.csv").string()));
}

// The secure walk (issue #17): --security-dir with identities made by deploy/security/setup.sh
// for this placement, the MPC on host b on Cyclone DDS and the plant and controller on host a on
// Fast DDS. It walks as the open one does, nothing is rejected, and the plans are encrypted on
// the link.
TEST(RemoteWalking, TheSecureWalkWithTheMpcOnAnotherHost) {
  SKIP_WITHOUT_HOSTS();
  const fs::path identities = ts::launchFolder("remote_walk_secure_identities");
  fs::remove_all(identities);
  const std::string src = STRIDE_SOURCE_DIR, bin = std::string(STRIDE_BINARY_DIR) + "/bin";
  // the Cyclone MPC must start every mixed handshake (docs/security.md "Mixing the vendors")
  const std::string setup = src + "/deploy/security/setup.sh --out " + identities.string() +
                            " --bin " + bin +
                            " --identities plant,wbc,mpc --vendors plant=fast,wbc=fast,mpc=cyclone"
                            " --quiet > " +
                            identities.string() + ".log 2>&1";
  ASSERT_EQ(std::system(setup.c_str()), 0) << setup << "\n"
                                           << ts::readFile(identities.string() + ".log");
  const fs::path pcap = ts::launchFolder("remote_walk_secure_pcap").string() + ".pcap";
  const auto run = walkAcrossHosts("fast,mpc=cyclone", kFirstDomain + 2, "remote_walk_secure", 6.0,
                                   {"--security-dir", identities.string()}, captureRunner(pcap));
  const std::string log = ts::readFile((run.folder / "logs" / "launch.log").string());
  EXPECT_NE(log.find("DDS Security on"), std::string::npos) << log;
  ts::expectWalks(run, {.vx = 0.4});
  expectAcrossHosts(run);
  // nothing rejected: the plant's commands, the controller's and the MPC's inputs
  // (expectWalks checks them too; named here as the criterion)
  EXPECT_EQ(run.summary["invalid_commands"].get<int>(), 0);
  for (const char* service : {"wbc", "mpc"}) {
    const std::string slog =
        ts::readFile((run.folder / "logs" / (std::string(service) + ".log")).string());
    EXPECT_EQ(ts::stoppedCount(slog, std::string("stride-") + service, "rejected"), 0) << slog;
  }
  // the plans crossed the link encrypted: host b sent as much as on the open walk, and not one
  // plan's knot_dt in clear
  const Capture c = readCapture(pcap);
  std::cout << "secure walk across hosts: capture of host b " << c.bytes << " bytes, knot_dt "
            << c.knot_dt_hits << " times; real-time factor "
            << run.summary["real_time_factor"].dump() << "\n";
  if (c.made) {
    EXPECT_GE(c.bytes, 400000u) << "too little traffic from host b to judge";
    EXPECT_EQ(c.knot_dt_hits, 0u) << "a plan crossed the link in clear";
  } else {
    std::cout << "no capture: " << ts::readFile(pcap.string() + ".log") << "\n";
  }
}

}  // namespace
