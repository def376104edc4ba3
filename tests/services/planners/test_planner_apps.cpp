// stride-wmg and stride-hlip as running processes over real DDS (Cyclone and Fast DDS on loopback,
// fixed domains of the planners range 205-209 in stride/bus/test_domains.hpp): the declared
// interface with the table's QoS, LocomotionPlans answering RobotStates at the planning rate with
// the planner's name in source_id, the velocity command followed; bad input exits 2 with one line
// naming file, key and value.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include "stride/bus/test_domains.hpp"
#include "stride/contract/contract.hpp"
#include "stride/model/model.hpp"
#include "stride/test_support/robot_messages.hpp"

namespace sc = stride::contract;
namespace bus = stride::bus;
namespace msg = stride::msg;
using namespace std::chrono_literals;

namespace {

struct Case {
  std::string planner;
  bus::Vendor vendor;
  int domain;
};

// What the controller publishes with each state it answers: here standing (the planner plans
// from the first lift-off of the weight shift to come).
msg::GaitState standingGait(const msg::RobotState& state) {
  msg::GaitState g;
  g.header.sim_time_ns = state.header.sim_time_ns;
  g.tick = state.tick;
  g.mode = msg::GaitMode::GAIT_STANDING;
  g.stance_duration = 0.38;
  g.stance_surface_normal = {0.0, 0.0, 1.0};
  return g;
}

// In realtime (this test): its LockstepAck writer is there but sends nothing, so it is not checked
// here; the lockstep walks (tests/integration) wait on its acks.
sc::ServiceContract plannerContract(const std::string& name) {
  return {name,
          {{"stride/locomotion_plan", sc::Direction::kPublishes},
           {"stride/service_health", sc::Direction::kPublishes},
           {"stride/robot_state", sc::Direction::kSubscribes},
           {"stride/gait_state", sc::Direction::kSubscribes},
           {"stride/sim_clock", sc::Direction::kSubscribes},
           {"stride/velocity_command", sc::Direction::kSubscribes}}};
}

class PlannerApp : public ::testing::TestWithParam<Case> {
 protected:
  std::string binary() const {
    return std::string(STRIDE_BINARY_DIR) + "/bin/stride-" + GetParam().planner;
  }
  std::string logFile() const {
    return std::string(STRIDE_BINARY_DIR) + "/stride-" + GetParam().planner + "-app-" +
           std::string(bus::toString(GetParam().vendor)) + ".log";
  }
};

TEST_P(PlannerApp, KeepsItsContractAndPlansForEachRobotState) {
  const Case& c = GetParam();
  ASSERT_TRUE(bus::test_domains::kPlanners.contains(c.domain));
  sc::ServiceProcess app(binary(), c.vendor, c.domain, {"--duration", "60"}, logFile());
  auto participant = bus::makeParticipant(
      {.vendor = c.vendor, .domain_id = c.domain, .name = c.planner + "-app-test"});
  bus::Writer<msg::RobotState> state_out(*participant, bus::topics::kRobotState);
  bus::Writer<msg::VelocityCommand> command_out(*participant, bus::topics::kVelocityCommand);
  bus::Writer<msg::GaitState> gait_out(*participant, bus::topics::kGaitState);
  bus::Writer<msg::SimClock> clock_out(*participant, bus::topics::kSimClock);
  bus::Reader<msg::LocomotionPlan> plan_in(*participant, bus::topics::kLocomotionPlan);
  std::mutex mutex;
  std::vector<msg::LocomotionPlan> plans;
  plan_in.onData([&](const msg::LocomotionPlan& p) {
    std::lock_guard lock(mutex);
    plans.push_back(p);
  });
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while ((state_out.status().matched < 1 || plan_in.status().matched < 1 ||
          command_out.status().matched < 1) &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_GE(state_out.status().matched, 1) << "never subscribed, see " << logFile();
  ASSERT_GE(plan_in.status().matched, 1) << "never published, see " << logFile();

  msg::SimClock clock;  // realtime: the planner runs at its rate of wall time
  clock.lockstep = false;
  clock.step_s = 0.001;
  ASSERT_TRUE(clock_out.write(clock));
  msg::VelocityCommand cmd;
  cmd.vx = 0.4;
  ASSERT_TRUE(command_out.write(cmd));
  std::this_thread::sleep_for(100ms);
  // states at 200 Hz of wall time (sim time advancing 5 ms each) while the contract is checked
  std::atomic<bool> feeding{true};
  std::atomic<int> states{0};
  std::uint64_t first_seq = 0;
  const auto start = std::chrono::steady_clock::now();
  std::thread feeder([&] {
    for (int i = 0; feeding; ++i) {
      const msg::RobotState s =
          stride::test_support::nominalRobotState(static_cast<std::int64_t>(i) * 5'000'000);
      if (i % 20 == 0) (void)clock_out.write(clock);  // a late-matched reader gets it too
      if (!gait_out.write(standingGait(s)) || !state_out.write(s)) break;
      if (i == 0) first_seq = state_out.lastSeq();
      ++states;
      std::this_thread::sleep_until(start + (i + 1) * 5ms);
    }
  });
  std::this_thread::sleep_for(500ms);
  const auto report = sc::checkContract(
      plannerContract(c.planner),
      {.vendor = c.vendor, .domain = c.domain, .discovery_timeout = 5000ms, .rate_window = 500ms});
  feeding = false;
  feeder.join();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::this_thread::sleep_for(100ms);
  EXPECT_TRUE(report.ok) << report.summary();
  EXPECT_TRUE(app.running()) << "see " << logFile();
  EXPECT_EQ(app.stop(), 0) << "see " << logFile();
  EXPECT_TRUE(WIFEXITED(app.exitStatus()) && WEXITSTATUS(app.exitStatus()) == 0);

  std::lock_guard lock(mutex);
  // one plan per planning cycle (50 Hz) while states come faster: ≥ 20 per s on a loaded machine
  const double rate = static_cast<double>(plans.size()) / seconds;
  std::printf("%s on %s: %zu plans for %d states in %.2f s (%.1f Hz)\n", c.planner.c_str(),
              std::string(bus::toString(c.vendor)).c_str(), plans.size(), states.load(), seconds,
              rate);
  EXPECT_GE(rate, 20.0) << "see " << logFile();
  // never more than the planning rate (50 Hz) allows over the window, give or take a cycle
  EXPECT_LE(static_cast<double>(plans.size()), 50.0 * seconds + 3.0);
  std::uint64_t last_seq = 0;
  for (const msg::LocomotionPlan& p : plans) {
    EXPECT_EQ(p.header.source_id.view(), c.planner);
    EXPECT_GE(p.observation_seq, first_seq);
    EXPECT_GT(p.observation_seq, last_seq);  // one plan per state at most, newest first
    last_seq = p.observation_seq;
    EXPECT_EQ(p.knot_count, 32u);
    EXPECT_EQ(p.stats.status, msg::SolveStatus::SOLVE_SOLVED);
    EXPECT_EQ(p.next_footstep_count, 2u);
  }
  // the command was followed: a later plan (well into the first stance) steps forward
  ASSERT_FALSE(plans.empty());
  const msg::LocomotionPlan& p = plans.back();
  EXPECT_GT(p.next_footsteps[1].position[0], p.current_stance.position[0] + 0.01);
}

TEST_P(PlannerApp, BadInputExitsTwoNamingFileKeyAndValue) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("stride_" + GetParam().planner + "_bad_input");
  fs::create_directories(dir);
  const fs::path config = dir / "bad.yaml";
  { std::ofstream(config) << "rate_hz: lots\n"; }
  const fs::path out = dir / "out.txt";
  const auto run = [&](const std::string& args) {
    const std::string cmd = binary() + " --dds inproc " + args + " > " + out.string() + " 2>&1";
    const int status = std::system(cmd.c_str());
    std::ifstream in(out);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return std::pair{WIFEXITED(status) ? WEXITSTATUS(status) : -1, text};
  };
  auto [code, text] = run("--config " + config.string());
  EXPECT_EQ(code, 2) << text;
  EXPECT_NE(text.find(config.string() + ":1: rate_hz = 'lots': not a number"), std::string::npos)
      << text;
  std::tie(code, text) = run("--rate -3");
  EXPECT_EQ(code, 2) << text;
  EXPECT_NE(text.find("--rate = '-3'"), std::string::npos) << text;
  std::tie(code, text) = run("--bogus 1");
  EXPECT_EQ(code, 2) << text;
  EXPECT_NE(text.find("unknown argument '--bogus'"), std::string::npos) << text;
  std::tie(code, text) = run("--config /nonexistent/x.yaml");
  EXPECT_EQ(code, 2) << text;
  EXPECT_NE(text.find("/nonexistent/x.yaml"), std::string::npos) << text;
}

constexpr int kFirst = bus::test_domains::kPlanners.first;
INSTANTIATE_TEST_SUITE_P(Planners, PlannerApp,
                         ::testing::Values(Case{"wmg", bus::Vendor::kCyclone, kFirst},
                                           Case{"wmg", bus::Vendor::kFast, kFirst + 1},
                                           Case{"hlip", bus::Vendor::kCyclone, kFirst + 2},
                                           Case{"hlip", bus::Vendor::kFast, kFirst + 3}),
                         [](const auto& info) {
                           return info.param.planner + "_" +
                                  std::string(bus::toString(info.param.vendor));
                         });

}  // namespace
