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
                                                   .tag = std::string("wbc_") + c.tag,
                                                   .extra = {}});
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

  // The timing paths: the wbc starts 0.4 s after the plant is up, so the plant re-sends tick 0's
  // state every 100 ms until the wbc has matched, and the wbc misses the first SimClock (its
  // wall-clock stale check is on until the next one); then, once a quarter of the run is logged,
  // the wbc is stopped for 0.4 s, so the plant re-sends that tick's state to a matched reader.
  // The trajectory must not notice. Both pauses start on an event (the plant's first line, the
  // log's size), not after a fixed sleep, and the plant's summary shows that they happened.
  namespace fs = std::filesystem;
  const fs::path folder = fs::temp_directory_path() / "stride_wbc_det_late_wbc";
  fs::remove_all(folder);
  fs::create_directories(folder);
  const std::string bin = std::string(STRIDE_BINARY_DIR) + "/bin/",
                    domain_arg = " --dds cyclone --domain " + std::to_string(kLateWbcDomain);
  const std::string csv = (folder / "run" / "push_xy.csv").string(),
                    plant_log = (folder / "plant.log").string();
  const std::string script =
      "env -u STRIDE_LOG_DIR " + bin + "stride-plant" + domain_arg + " --scenario " +
      STRIDE_SOURCE_DIR + "/deploy/scenarios/push_xy.yaml --duration 2 --log-dir " +
      (folder / "run").string() + " > " + plant_log +
      " 2>&1 & p=$!\n"
      // the plant is up: its first line (the scenario) is out, tick 0's state with it
      "n=0; until grep -q scenario " +
      plant_log +
      " || [ $n -ge 3000 ]; do sleep 0.02; n=$((n+1)); done\n"
      "sleep 0.4\n" +
      bin + "stride-wbc" + domain_arg + " --duration 120 > " + (folder / "wbc.log").string() +
      " 2>&1 & w=$!\n"
      // a quarter of the run is logged (the CSV is written through a 4 KiB stdio buffer)
      "n=0; until [ $(stat -c %s " +
      csv + " 2>/dev/null || echo 0) -ge " + std::to_string(reference.size() / 4) +
      " ] || ! kill -0 $p 2>/dev/null || [ $n -ge 12000 ]; do sleep 0.005; n=$((n+1)); done\n"
      "kill -STOP $w; sleep 0.4; kill -CONT $w\n"
      "wait $p; rc=$?; kill $w; wait $w; exit $rc\n";
  {
    std::ofstream out(folder / "late_wbc.sh");
    out << script;
  }
  const int status = std::system(("/bin/bash " + (folder / "late_wbc.sh").string()).c_str());
  EXPECT_EQ(status, 0) << script;
  const std::string late = readFile(csv);
  EXPECT_TRUE(late == reference) << "late wbc differs from " << reference_tag << " at "
                                 << firstDifference(reference, late) << "\nsee " << folder;
  // the pauses happened: tick 0's state went out again while the wbc was not there yet (0.4 s:
  // about 4 copies), and a later tick's while it was stopped (0.4 s: about 4)
  const auto summary =
      stride::test_support::readJson((folder / "run" / "push_xy_summary.json").string());
  ASSERT_FALSE(summary.is_null());
  EXPECT_EQ(summary["ticks"].get<int>(), 2000);
  const int resends = summary["lockstep_state_resends"].get<int>(),
            resends_later = summary["lockstep_state_resends_after_start"].get<int>();
  RecordProperty("tick0_resends", resends - resends_later);
  RecordProperty("paused_resends", resends_later);
  std::printf("re-sent states: %d of tick 0, %d later; %d answers ignored\n",
              resends - resends_later, resends_later,
              summary["lockstep_ignored_answers"].get<int>());
  EXPECT_GE(resends - resends_later, 2) << "the wbc did not start late; see " << folder;
  EXPECT_GE(resends_later, 2) << "the wbc was not stopped mid-run; see " << folder;
}

}  // namespace
