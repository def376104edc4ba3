// The plant service on the in-process bus, with a joint-PD controller in another thread: lockstep
// repeats bit for bit, a silent controller is a lockstep timeout naming it, and in realtime a lost
// command stream is held for the grace period and then answered with joint damping.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "plant_test_util.hpp"
#include "service.hpp"
#include "stride/app/exit_codes.hpp"
#include "stride/bus/bus.hpp"
#include "stride/bus/test_domains.hpp"
#include "stride/interface/command.hpp"
#include "stride/interface/state.hpp"
#include "stride/plant/node.hpp"
#include "stride/plant/scenario.hpp"
#include "stride/test_support/files.hpp"
#include "stride/test_support/robot_messages.hpp"

namespace stride::plant {
namespace {

namespace fs = std::filesystem;
using app::kExitLockstepTimeout;
using app::kExitOk;
using test_support::readFile;
using test_support::robotModel;

Scenario scenarioFor(const std::string& name, const fs::path& dir, RunMode mode, double duration) {
  Scenario sc = loadScenario(std::string(STRIDE_SOURCE_DIR) + "/deploy/scenarios/push_paper.yaml");
  sc.name = name;
  sc.mode = mode;
  sc.duration = duration;
  sc.log.folder = dir.string();
  sc.disturbances[0].start = 0.3;  // the push inside the short run
  return sc;
}

// Answers every RobotState with a JointCommand: nominal joint PD plus torso-pitch feedback on the
// hips, computed from the message alone. Stops answering after `answer_for` of wall time.
class PdController {
 public:
  explicit PdController(int domain, std::chrono::milliseconds answer_for = std::chrono::hours(1),
                        std::function<void(bus::Participant&)> on_first_state = {},
                        bus::Vendor vendor = bus::Vendor::kInproc)
      : on_first_state_(std::move(on_first_state)),
        participant_(bus::makeParticipant({.vendor = vendor, .domain_id = domain, .name = "wbc"})),
        state_in_(*participant_, bus::topics::kRobotState),
        cmd_out_(*participant_, bus::topics::kJointCommand),
        answer_for_(answer_for) {
    cmd_ = test_support::nominalJointPdCommand();
    thread_ = std::thread([this] { loop(); });
  }
  ~PdController() {
    stop_ = true;
    thread_.join();
  }
  uint64_t answered() const { return answered_; }
  uint64_t stateHash() const { return hash_; }

 private:
  void loop() {
    const auto t0 = std::chrono::steady_clock::now();
    msg::RobotState s{};
    while (!stop_) {
      if (!state_in_.waitFor(s, std::chrono::milliseconds(20))) continue;
      if (on_first_state_) {
        on_first_state_(*participant_);
        on_first_state_ = {};
      }
      // FNV-1a over the state's bits: two runs must see the same states
      const auto* bytes = reinterpret_cast<const unsigned char*>(s.joint_position.data());
      for (size_t i = 0; i < sizeof(double) * s.joint_position.size(); ++i)
        hash_ = (hash_ ^ bytes[i]) * 1099511628211ULL;
      if (std::chrono::steady_clock::now() - t0 > answer_for_) continue;
      const Eigen::Quaterniond q(s.base_orientation[0], s.base_orientation[1],
                                 s.base_orientation[2], s.base_orientation[3]);
      const double pitch = math::quaternionToRpy(q).y();
      cmd_.torque[2] = cmd_.torque[7] = -30.0 * pitch;
      cmd_.state_seq = s.header.seq;
      cmd_.header.sim_time_ns = s.header.sim_time_ns;
      cmd_out_.write(cmd_);
      ++answered_;
    }
  }

  std::function<void(bus::Participant&)> on_first_state_;
  std::unique_ptr<bus::Participant> participant_;
  bus::Reader<msg::RobotState> state_in_;
  bus::Writer<msg::JointCommand> cmd_out_;
  std::chrono::milliseconds answer_for_;
  msg::JointCommand cmd_{};
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> answered_{0};
  uint64_t hash_{1469598103934665603ULL};
  std::thread thread_;
};

int runService(const Scenario& sc, int domain) {
  auto participant =
      bus::makeParticipant({.vendor = bus::Vendor::kInproc, .domain_id = domain, .name = "plant"});
  ServiceOptions options;
  options.scenario = sc;
  options.quiet = true;
  return runPlantService(options, robotModel(), *participant);
}

nlohmann::json summaryOf(const Scenario& sc) {
  return nlohmann::json::parse(readFile(fs::path(sc.log.folder) / (sc.name + "_summary.json")));
}

fs::path scratchDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("stride_plant_service_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(PlantService, LockstepClosedLoopRepeatsBitForBit) {
  const fs::path dir = scratchDir("lockstep");
  std::string csv[2];
  uint64_t hashes[2]{}, answered[2]{};
  for (int k = 0; k < 2; ++k) {
    const Scenario sc = scenarioFor("run" + std::to_string(k), dir, RunMode::kLockstep, 1.0);
    PdController controller(40 + k);
    ASSERT_EQ(runService(sc, 40 + k), kExitOk);
    csv[k] = readFile(dir / (sc.name + ".csv"));
    const nlohmann::json j = summaryOf(sc);
    EXPECT_EQ(j["end_reason"], "duration");
    EXPECT_EQ(j["ticks"], 1000);
    EXPECT_FALSE(j["fell"].get<bool>());
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // the last state reaches the hash
    hashes[k] = controller.stateHash();
    answered[k] = controller.answered();
  }
  EXPECT_EQ(answered[0], answered[1]);
  EXPECT_GE(answered[0], 1000u);
  EXPECT_EQ(hashes[0], hashes[1]) << "the controller saw different states";
  EXPECT_TRUE(csv[0] == csv[1]) << "the logs differ";
  fs::remove_all(dir);
}

TEST(PlantService, PublishesItsSensorsAndTakesPushesFromTheTopic) {
  // a push sent on stride/disturbance joins the schedule; every output topic runs at its rate
  const fs::path dir = scratchDir("topics");
  Scenario sc = scenarioFor("topics", dir, RunMode::kLockstep, 1.0);
  sc.disturbances.clear();
  auto listener =
      bus::makeParticipant({.vendor = bus::Vendor::kInproc, .domain_id = 45, .name = "listener"});
  std::atomic<int> scans{0}, clocks{0}, wrenches{0}, health{0}, velocity{0}, valid_samples{0};
  bus::Reader<msg::HeightScan> scan_in(*listener, bus::topics::kHeightScan);
  bus::Reader<msg::SimClock> clock_in(*listener, bus::topics::kSimClock);
  bus::Reader<msg::ContactWrenches> wrench_in(*listener, bus::topics::kContactWrenches);
  bus::Reader<msg::ServiceHealth> health_in(*listener, bus::topics::kServiceHealth);
  bus::Reader<msg::VelocityCommand> velocity_in(*listener, bus::topics::kVelocityCommand);
  scan_in.onData([&](const msg::HeightScan& m) {
    ++scans;
    for (uint32_t i = 0; i < m.sample_count; ++i) valid_samples += m.samples[i].valid;
  });
  clock_in.onData([&](const msg::SimClock& m) { clocks += m.lockstep ? 1 : 0; });
  wrench_in.onData([&](const msg::ContactWrenches& m) {
    wrenches += (m.feet[0].in_contact && m.feet[1].in_contact) ? 1 : 0;
  });
  health_in.onData([&](const msg::ServiceHealth& m) { health += m.service.view() == "plant"; });
  velocity_in.onData([&](const msg::VelocityCommand&) { ++velocity; });
  {
    PdController controller(45, std::chrono::hours(1), [](bus::Participant& p) {
      bus::Writer<msg::Disturbance> push(p, bus::topics::kDisturbance);
      msg::Disturbance d{};
      d.force[0] = -50.0;
      d.start_time_ns = 200'000'000;
      d.duration_ns = 300'000'000;
      push.write(d);
    });
    ASSERT_EQ(runService(sc, 45), kExitOk);
  }
  EXPECT_EQ(scans.load(), 26);  // 25 Hz over ticks 0..1000
  EXPECT_GT(valid_samples.load(), 26 * 150);
  EXPECT_EQ(clocks.load(), 1001);
  EXPECT_GE(wrenches.load(), 990);  // best-effort diagnostics; in-process loses none
  EXPECT_EQ(health.load(), 3);      // 2 Hz
  EXPECT_EQ(velocity.load(), 11);   // 10 Hz
  // the push is in the log for exactly its window: 0.2 s to 0.5 s
  std::ifstream csv(dir / "topics.csv");
  std::string line;
  std::getline(csv, line);
  int pushed = 0;
  while (std::getline(csv, line))
    if (line.find(",-50,0,0,0,0,0,") != std::string::npos) ++pushed;
  EXPECT_EQ(pushed, 300);
  fs::remove_all(dir);
}

TEST(PlantService, LockstepTimeoutNamesTheSilentService) {
  const fs::path dir = scratchDir("timeout");
  Scenario sc = scenarioFor("silent", dir, RunMode::kLockstep, 1.0);
  sc.lockstep.timeout_s = 0.2;
  sc.lockstep.command_source = "wbc";
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(runService(sc, 50), kExitLockstepTimeout);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2)) << "unbounded wait";
  const std::string reason = summaryOf(sc)["end_reason"];
  EXPECT_NE(reason.find("timeout"), std::string::npos) << reason;
  EXPECT_NE(reason.find("JointCommand"), std::string::npos) << reason;
  EXPECT_NE(reason.find("'wbc'"), std::string::npos) << reason;
  fs::remove_all(dir);
}

TEST(PlantService, RealtimeHoldsAStaleCommandThenDamps) {
  // the controller answers for 0.3 s of wall time, then goes silent; the plant holds the last
  // command for the 50 ms grace period, then damps the joints (and says so in its summary)
  const fs::path dir = scratchDir("realtime");
  Scenario sc = scenarioFor("rt", dir, RunMode::kRealtime, 0.8);
  sc.realtime.command_deadline_s = 0.005;
  sc.realtime.grace_period_s = 0.05;
  {
    PdController controller(60, std::chrono::milliseconds(300));
    ASSERT_EQ(runService(sc, 60), kExitOk);
  }
  const nlohmann::json j = summaryOf(sc);
  EXPECT_GE(j["deadline_misses"]["stride/joint_command"].get<int>(), 1);
  // the grace period is wall time: 50 ticks when the plant keeps real time, fewer when the shared
  // machine slows it down (each overrun restarts the schedule), never more than 50 per episode
  const int hold = j["realtime_hold_ticks"], damping = j["realtime_damping_ticks"];
  const int episodes = j["deadline_misses"]["stride/joint_command"];
  EXPECT_GE(hold, 10) << j.dump();
  EXPECT_LE(hold, 55 * episodes) << j.dump();
  EXPECT_GT(damping, 100) << j.dump();
  EXPECT_GT(j["real_time_factor"].get<double>(), 0.3) << j.dump();
  EXPECT_LT(j["real_time_factor"].get<double>(), 1.1) << j.dump();
  fs::remove_all(dir);
}

// The real thing: stride-plant as its own process over Fast DDS or Cyclone DDS (loopback profiles),
// the PD controller in this process, in lockstep; also across vendors.
TEST(PlantService, LockstepAcrossProcessesOverDds) {
  const std::string bin = std::string(STRIDE_BINARY_DIR) + "/bin/stride-plant";
  if (!fs::exists(bin)) GTEST_SKIP() << bin << " is not built";
  const fs::path dir = scratchDir("dds");
  const fs::path file = dir / "dds_run.yaml";
  std::ofstream(file) << "name: dds_run\nduration: 0.5\nmode: lockstep\n"
                         "lockstep: {timeout_s: 10.0, command_source: wbc}\n"
                         "log: {folder: "
                      << dir.string() << "}\n";
  struct Pair {
    const char* plant;
    bus::Vendor controller;
  };
  int offset = 0;
  for (const Pair& pair : {Pair{"fast", bus::Vendor::kFast}, Pair{"cyclone", bus::Vendor::kCyclone},
                           Pair{"fast", bus::Vendor::kCyclone}}) {
    SCOPED_TRACE(std::string("plant on ") + pair.plant);
    // a fixed domain of the plant range per vendor pair (stride/bus/test_domains.hpp)
    const int domain = bus::test_domains::kPlant.first + offset++;
    fs::remove(dir / "dds_run_summary.json");
    PdController controller(domain, std::chrono::hours(1), {}, pair.controller);
    // without STRIDE_LOG_DIR, which would move the logs away from the scenario's folder
    const std::string cmd = "env -u STRIDE_LOG_DIR " + bin + " --quiet --dds " + pair.plant +
                            " --domain " + std::to_string(domain) + " --scenario " + file.string();
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    ASSERT_EQ(WEXITSTATUS(status), 0) << cmd;
    const nlohmann::json j = nlohmann::json::parse(readFile(dir / "dds_run_summary.json"));
    EXPECT_EQ(j["ticks"], 500);
    EXPECT_EQ(j["end_reason"], "duration");
    EXPECT_FALSE(j["fell"].get<bool>());
    EXPECT_GE(controller.answered(), 500u);
  }
  fs::remove_all(dir);
}

TEST(PlantNode, PublishesTheStateAndTheVelocityScheduleAheadOfItsTime) {
  Scenario sc = loadScenario(std::string(STRIDE_SOURCE_DIR) + "/deploy/scenarios/start_stop.yaml");
  sc.log.enabled = false;
  PlantNode node(sc, robotModel());
  PlantOutputs out;
  node.collectOutputs(true, 0.0, out);
  ASSERT_TRUE(out.state);
  interface::MeasuredState m;
  interface::readRobotState(out.state_msg, m);
  EXPECT_EQ(m.tick, 0u);
  EXPECT_EQ(out.state_msg.header.source_id.view(), "plant");
  EXPECT_EQ(m.q, node.run().state().q);
  // the schedule's first entry (t = 0) goes out at once, the second (t = 1 s) 0.1 s ahead of it
  ASSERT_TRUE(out.velocity);
  EXPECT_EQ(out.velocity_msg.header.sim_time_ns, 0);
  interface::VelocityCommandSchedule schedule;
  double published_at = -1.0;
  PlantCommand hold = test_support::nominalJointPd(node.run().plant());
  msg::JointCommand cmd;
  for (int k = 0; k < 1000 && published_at < 0.0; ++k) {
    node.statePublished(static_cast<std::uint64_t>(k + 1));
    cmd.state_seq = static_cast<std::uint64_t>(k + 1);
    cmd.pd_enabled = true;
    for (int j = 0; j < 18; ++j) {
      cmd.q_des[static_cast<std::size_t>(j)] = hold.q_des(j);
      cmd.kp[static_cast<std::size_t>(j)] = hold.kp(j);
      cmd.kd[static_cast<std::size_t>(j)] = hold.kd(j);
    }
    node.onJointCommand(cmd, 0);
    ASSERT_TRUE(node.commandReady());
    node.stepLockstep();
    node.collectOutputs(false, 0.0, out);
    if (out.velocity && out.velocity_msg.header.sim_time_ns == 1'000'000'000)
      published_at = node.run().state().time;
  }
  EXPECT_NEAR(published_at, 0.9, 1e-9);
  // by then the robot stands on both feet, which the state says (contact and normal forces)
  interface::readRobotState(out.state_msg, m);
  EXPECT_TRUE(m.contact[0] && m.contact[1]);
  EXPECT_NEAR(m.normal_force[0] + m.normal_force[1], robotModel().totalMass() * 9.81, 30.0);
  EXPECT_DOUBLE_EQ(out.velocity_msg.vx, 0.4);
  interface::VelocityCommand c;
  interface::readVelocityCommand(out.velocity_msg, c);
  schedule.receive(c);
  EXPECT_TRUE(schedule.at(interface::toNanoseconds(0.95)).isStill()) << "not before its time";
  EXPECT_DOUBLE_EQ(schedule.at(interface::toNanoseconds(1.0)).vx, 0.4);
}

TEST(PlantNode, InLockstepOnlyAnAnswerToThisTicksStateCounts) {
  Scenario sc = loadScenario(std::string(STRIDE_SOURCE_DIR) + "/deploy/scenarios/stand_flat.yaml");
  sc.log.enabled = false;
  sc.lockstep.ack_from = {"mpc"};
  PlantNode node(sc, robotModel());
  node.statePublished(5);
  node.statePublished(6);  // a re-sent copy
  msg::JointCommand cmd;
  cmd.state_seq = 4;  // an answer to an older tick
  node.onJointCommand(cmd, 0);
  EXPECT_FALSE(node.commandReady());
  EXPECT_EQ(node.waitingFor(), "wbc");
  cmd.state_seq = 6;
  node.onJointCommand(cmd, 0);
  EXPECT_TRUE(node.commandReady());
  EXPECT_FALSE(node.acksReady());
  EXPECT_EQ(node.waitingFor(), "mpc");
  msg::LockstepAck ack;
  ack.tick = 0;
  ack.service.assign("mpc");
  ack.next_tick = 20;
  node.onLockstepAck(ack);
  EXPECT_TRUE(node.acksReady());
  node.stepLockstep();
  EXPECT_FALSE(node.commandReady());
  EXPECT_TRUE(node.acksReady()) << "tick 1: the MPC owes tick 20 next";
  msg::JointCommand nan_cmd = cmd;
  nan_cmd.torque[3] = std::nan("");
  node.statePublished(7);
  nan_cmd.state_seq = 7;
  node.onJointCommand(nan_cmd, 0);
  EXPECT_FALSE(node.commandReady()) << "a non-finite command is refused";
}

// docs/plant.md "Modes": with lockstep.ack_from the plant also waits, each tick, for a LockstepAck
// of that tick from every listed service. An acker that acks each tick 20 ms after its state makes
// 20 ticks last at least 0.4 s of wall time, with nothing dropped; with no acker the plant waits
// the whole timeout at tick 0, then steps on without it (counted), and the run ends normally.
TEST(PlantService, LockstepWaitsForTheAcksOfAckFrom) {
  const fs::path dir = scratchDir("ack_from");
  Scenario sc = scenarioFor("acked", dir, RunMode::kLockstep, 0.02);  // 20 ticks
  sc.disturbances.clear();
  sc.lockstep.ack_from = {"mpc"};
  sc.lockstep.timeout_s = 5.0;
  {
    PdController controller(61);
    auto acker_participant =
        bus::makeParticipant({.vendor = bus::Vendor::kInproc, .domain_id = 61, .name = "mpc"});
    bus::Reader<msg::RobotState> state_in(*acker_participant, bus::topics::kRobotState);
    bus::Writer<msg::LockstepAck> ack_out(*acker_participant, bus::topics::kLockstepAck);
    std::atomic<bool> stop{false};
    std::atomic<int> acked{0};
    std::thread acker([&] {
      msg::RobotState s{};
      std::uint64_t last = ~0ULL;
      while (!stop) {
        if (!state_in.waitFor(s, std::chrono::milliseconds(20)) || s.tick == last) continue;
        last = s.tick;  // a re-sent copy of the same tick is acked once
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        msg::LockstepAck a{};
        a.tick = s.tick;
        a.service.assign("mpc");
        a.next_tick = 0;  // every tick
        ack_out.write(a);
        ++acked;
      }
    });
    const auto t0 = std::chrono::steady_clock::now();
    const int code = runService(sc, 61);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    stop = true;
    acker.join();
    ASSERT_EQ(code, kExitOk);
    const nlohmann::json j = summaryOf(sc);
    EXPECT_EQ(j["ticks"], 20);
    EXPECT_EQ(j["lockstep_acks_dropped"], 0) << j.dump();
    EXPECT_GE(acked.load(), 20);
    EXPECT_GE(wall, 20 * 0.020) << "the plant stepped without waiting for the acks";
  }
  // nobody acks: tick 0 waits the timeout (0.3 s), then the plant drops 'mpc' and steps on
  Scenario lone = scenarioFor("unacked", dir, RunMode::kLockstep, 0.02);
  lone.disturbances.clear();
  lone.lockstep.ack_from = {"mpc"};
  lone.lockstep.timeout_s = 0.3;
  {
    PdController controller(62);
    const auto t0 = std::chrono::steady_clock::now();
    ASSERT_EQ(runService(lone, 62), kExitOk);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_GE(wall, 0.3) << "the plant did not wait for the missing ack";
  }
  const nlohmann::json j = summaryOf(lone);
  EXPECT_EQ(j["ticks"], 20);
  EXPECT_EQ(j["end_reason"], "duration");
  EXPECT_EQ(j["lockstep_acks_dropped"], 1) << j.dump();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace stride::plant
