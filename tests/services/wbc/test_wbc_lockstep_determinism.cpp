// Determinism of the lockstep loop across processes (the guide: the same scenario gives the same
// trajectory bit for bit). stride-plant and stride-wbc run as separate processes through
// deploy/launch.sh, 2 s of sim of standing with a 20 N push (push_xy.yaml's first push), twice on
// the same vendor and then on the other vendor and across vendors. Asserts that the plant's CSV
// logs (9 significant digits of every state, torque, contact and disturbance column, every tick)
// are byte-identical, also for a run in which the wbc starts late (re-sent states, a missed
// SimClock): nothing in the loop may depend on wall-clock timing, discovery order or
// re-sent samples, only on the messages.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "stride/bus/test_domains.hpp"
#include "stride/test_support/files.hpp"
#include "stride/test_support/run_log.hpp"

namespace {

using stride::test_support::readFile;

// fixed domains of the wbc range (stride/bus/test_domains.hpp): +4 .. +8
constexpr int kFirstDomain = stride::bus::test_domains::kWbc.first + 4;
constexpr int kLateWbcDomain = kFirstDomain + 4;
static_assert(stride::bus::test_domains::kWbc.contains(kLateWbcDomain));

// The first line where two logs differ, for the failure message.
std::string firstDifference(const std::string& a, const std::string& b) {
  std::stringstream sa(a), sb(b);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool ga = static_cast<bool>(std::getline(sa, la)),
               gb = static_cast<bool>(std::getline(sb, lb));
    if (!ga && !gb) return "none";
    if (la != lb || ga != gb)
      return "line " + std::to_string(line) + ":\n  " + la.substr(0, 300) + "\n  " +
             lb.substr(0, 300);
  }
}

TEST(WbcLockstepDeterminism, SameLogsOnRepeatAndAcrossVendors) {
  struct Case {
    const char* dds;
    const char* tag;
  };
  const Case cases[] = {{"cyclone", "det_cyclone_1"},
                        {"cyclone", "det_cyclone_2"},
                        {"fast", "det_fast"},
                        {"plant=fast,wbc=cyclone", "det_fast_cyclone"}};
  std::string reference, reference_tag;
  int domain = kFirstDomain;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.dds);
    const auto run = stride::test_support::launch({.services = "wbc,plant",
                                                   .dds = c.dds,
                                                   .domain = domain++,
                                                   .scenario = "push_xy",
                                                   .sim_seconds = 2.0,
                                                   .tag = std::string("wbc_") + c.tag});
    ASSERT_FALSE(run.summary.is_null());
    ASSERT_EQ(run.summary["end_reason"].get<std::string>(), "duration") << run.summary.dump(2);
    ASSERT_EQ(run.summary["ticks"].get<int>(), 2000);
    EXPECT_FALSE(run.summary["fell"].get<bool>());
    const std::string csv = readFile(run.summary["csv"].get<std::string>());
    ASSERT_GT(csv.size(), 100000u) << "a log of 2000 ticks";
    if (reference.empty()) {
      reference = csv;
      reference_tag = c.tag;
      continue;
    }
    EXPECT_TRUE(csv == reference) << c.tag << " differs from " << reference_tag << " at "
                                  << firstDifference(reference, csv);
  }

  // The timing paths: the wbc starts 0.5 s after the plant, so the plant re-sends tick 0's state
  // every 100 ms until the wbc has matched, and the wbc misses the first SimClock (its wall-clock
  // stale check is on until the next one); then the wbc is stopped for 0.3 s mid-run, so the
  // plant re-sends that tick's state to a matched reader and gets several answers to copies of
  // it. The trajectory must not notice.
  namespace fs = std::filesystem;
  const fs::path folder = fs::temp_directory_path() / "stride_wbc_det_late_wbc";
  fs::remove_all(folder);
  fs::create_directories(folder);
  const std::string bin = std::string(STRIDE_BINARY_DIR) + "/bin/",
                    domain_arg = " --dds cyclone --domain " + std::to_string(kLateWbcDomain);
  const std::string cmd =
      "env -u STRIDE_LOG_DIR " + bin + "stride-plant" + domain_arg + " --scenario " +
      STRIDE_SOURCE_DIR + "/deploy/scenarios/push_xy.yaml --duration 2 --log-dir " +
      (folder / "run").string() + " > " + (folder / "plant.log").string() +
      " 2>&1 & p=$!; sleep 0.5; " + bin + "stride-wbc" + domain_arg + " --duration 120 > " +
      (folder / "wbc.log").string() +
      " 2>&1 & w=$!; sleep 0.8; kill -STOP $w; sleep 0.3; kill -CONT $w; wait $p; rc=$?; "
      "kill $w; wait $w; exit $rc";
  const int status = std::system(("/bin/bash -c '" + cmd + "'").c_str());
  EXPECT_EQ(status, 0) << cmd;
  const std::string late = readFile((folder / "run" / "push_xy.csv").string());
  EXPECT_TRUE(late == reference) << "late wbc differs from " << reference_tag << " at "
                                 << firstDifference(reference, late) << "\nsee " << folder;
}

}  // namespace
