// stride-plant and stride-perception as separate processes over real DDS (loopback), with the
// test as a third participant that stands the robot (joint-PD JointCommands, realtime plant) in a
// trough of the ±22° wave field and listens:
//   - a TerrainEstimate per scan arrives within its topic's deadline (500 ms), none missed;
//   - its stance planes lie under the standing robot's soles and match the analytic terrain, its
//     landing planes (nominal step, on the next flank) too;
//   - the latency from the plant's scan write to the estimate's arrival;
//   - a missing scan stream (the plant stopped with SIGSTOP) makes perception DEGRADED in
//     ServiceHealth with a reason, and it returns to OK when the plant continues (SIGCONT).
// Fast DDS and Cyclone DDS in both directions, on domains of the perception range (200-204).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>
#include <vector>

#include "stride/bus/bus.hpp"
#include "stride/bus/test_domains.hpp"
#include "stride/model/algorithms.hpp"
#include "stride/model/model.hpp"
#include "stride/plant/terrain.hpp"
#include "stride/test_support/files.hpp"
#include "stride/test_support/robot_messages.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using stride::msg::HealthMode;
using stride::test_support::readFile;

std::int64_t monotonicNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

// A child process with its output in a file; killed (by its pid) when the handle goes.
class Child {
 public:
  Child(const std::vector<std::string>& argv, const fs::path& log) {
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    if (posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
  }
  ~Child() { stop(); }
  pid_t pid() const { return pid_; }
  void signal(int sig) const {
    if (pid_ > 0) ::kill(pid_, sig);
  }
  /// SIGTERM, then SIGKILL after 5 s; the exit status, or -1.
  int stop() {
    if (pid_ <= 0) return status_;
    ::kill(pid_, SIGCONT);
    ::kill(pid_, SIGTERM);
    for (int k = 0; k < 500; ++k) {
      int st = 0;
      if (::waitpid(pid_, &st, WNOHANG) == pid_) {
        status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
        pid_ = -1;
        return status_;
      }
      std::this_thread::sleep_for(10ms);
    }
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
    return status_;
  }

 private:
  pid_t pid_{-1};
  int status_{-1};
};

// standing in the first trough (x0 + λ = 1.2 m) of the ±22° wave; realtime, with command deadlines
// loose enough for a PD stand-in on a loaded machine
std::string scenarioYaml(const fs::path& logs) {
  return "name: perception_stand_wave22\n"
         "duration: 60.0\n"
         "mode: realtime\n"
         "terrain:\n"
         "  type: wave_field\n"
         "  wave: {amplitude: 0.0386, wavelength: 0.6, start: 0.6, ridges: 5}\n"
         "  extent: {x: [-2.0, 6.0], y: [-2.0, 2.0]}\n"
         "  resolution: 0.02\n"
         "initial_pose:\n"
         "  base_xy: [1.2, 0.0]\n"
         "failure: {torso_height_below: 0.3, stop_on_fall: false}\n"
         "height_scan: {rate_hz: 25, noise_std: 0.005, dropout: 0.02, seed: 7}\n"
         "lockstep: {timeout_s: 20.0, command_source: test}\n"
         "realtime: {command_deadline_ms: 500, grace_period_s: 5.0, fallback_damping: 5.0}\n"
         "log: {enabled: false, folder: " +
         logs.string() + "}\n";
}

struct Received {
  std::int64_t arrival_ns{0};
  stride::msg::TerrainEstimate estimate{};
};

void standAndListen(const std::string& plant_vendor, const std::string& perception_vendor,
                    const std::string& test_vendor, int domain, const std::string& tag) {
  const fs::path folder = fs::temp_directory_path() / ("stride_perception_dds_" + tag);
  fs::remove_all(folder);
  fs::create_directories(folder);
  const fs::path scenario = folder / "scenario.yaml";
  std::ofstream(scenario) << scenarioYaml(folder);
  const std::string bin = std::string(STRIDE_BINARY_DIR) + "/bin/";
  const std::string src = STRIDE_SOURCE_DIR;

  const auto& robot = stride::test_support::robotModel();
  auto participant = stride::bus::makeParticipant(
      {.vendor = stride::bus::parseVendor(test_vendor), .domain_id = domain, .name = "test"});
  namespace topics = stride::bus::topics;
  stride::bus::Writer<stride::msg::JointCommand> command_out(*participant, topics::kJointCommand);
  stride::bus::Reader<stride::msg::TerrainEstimate> estimate_in(*participant,
                                                                topics::kTerrainEstimate);
  stride::bus::Reader<stride::msg::ServiceHealth> health_in(*participant, topics::kServiceHealth);
  stride::bus::Reader<stride::msg::HeightScan> scan_in(*participant, topics::kHeightScan);
  stride::bus::Reader<stride::msg::RobotState> state_in(*participant, topics::kRobotState);

  std::mutex mutex;
  std::vector<Received> estimates;
  std::vector<std::pair<std::uint64_t, std::int64_t>> scan_writes;  // seq, plant's write time
  std::vector<stride::msg::ServiceHealth> health;                   // perception's
  estimate_in.onData([&](const stride::msg::TerrainEstimate& e) {
    const std::int64_t t = monotonicNs();
    std::lock_guard lock(mutex);
    estimates.push_back({t, e});
  });
  scan_in.onData([&](const stride::msg::HeightScan& s) {
    std::lock_guard lock(mutex);
    scan_writes.emplace_back(s.header.seq, s.header.wall_time_ns);
  });
  health_in.onData([&](const stride::msg::ServiceHealth& h) {
    if (h.service.view() != "perception") return;
    std::lock_guard lock(mutex);
    health.push_back(h);
  });

  // the stand-in controller: the plant's joint PD on the nominal posture, 200 Hz
  std::atomic<bool> stop_commands{false};
  std::thread commands([&] {
    stride::msg::JointCommand c = stride::test_support::nominalJointPdCommand();
    c.header.source_id.assign("test");
    while (!stop_commands) {
      command_out.write(c);
      std::this_thread::sleep_for(5ms);
    }
  });

  Child plant({bin + "stride-plant", "--scenario", scenario.string(), "--dds", plant_vendor,
               "--domain", std::to_string(domain), "--quiet"},
              folder / "plant.log");
  Child perception(
      {bin + "stride-perception", "--dds", perception_vendor, "--domain", std::to_string(domain),
       "--config", src + "/deploy/config/perception.yaml", "--duration", "120"},
      folder / "perception.log");
  ASSERT_GT(plant.pid(), 0);
  ASSERT_GT(perception.pid(), 0);
  auto count = [&] {
    std::lock_guard lock(mutex);
    return estimates.size();
  };
  auto waitFor = [&](auto&& done, std::chrono::duration<double> limit) {
    const auto t0 = Clock::now();
    while (!done() && Clock::now() - t0 < limit) std::this_thread::sleep_for(10ms);
    return done();
  };

  // discovery, the plant's start and a first map: 10 estimates
  ASSERT_TRUE(waitFor([&] { return count() >= 10; }, 30s))
      << "estimates: " << count() << "\nplant:\n"
      << readFile(folder / "plant.log") << "\nperception:\n"
      << readFile(folder / "perception.log");

  // a window of 3 s: rate, deadline, planes against the terrain
  const std::uint64_t missed_before = estimate_in.status().deadline_missed;
  const std::size_t first = count();
  std::this_thread::sleep_for(3s);
  const std::uint64_t missed = estimate_in.status().deadline_missed - missed_before;
  std::vector<Received> window;
  std::vector<std::pair<std::uint64_t, std::int64_t>> writes;
  {
    std::lock_guard lock(mutex);
    window.assign(estimates.begin() + static_cast<std::ptrdiff_t>(first), estimates.end());
    writes = scan_writes;
  }
  ASSERT_GT(window.size(), 30u) << "expected ~25 Hz";
  double max_gap_s = 0.0;
  for (std::size_t k = 1; k < window.size(); ++k)
    max_gap_s = std::max(max_gap_s, 1e-9 * (window[k].arrival_ns - window[k - 1].arrival_ns));
  EXPECT_LT(max_gap_s, 0.5) << "the topic's deadline";
  EXPECT_EQ(missed, 0u) << "requested deadline missed on the test's reader";
  // latency: the plant's scan write to this process's arrival of the estimate that used it
  std::vector<double> latency_ms;
  for (const Received& r : window)
    for (const auto& [seq, wall] : writes)
      if (seq == r.estimate.scan_seq) latency_ms.push_back(1e-6 * (r.arrival_ns - wall));
  ASSERT_GT(latency_ms.size(), window.size() / 2);
  std::sort(latency_ms.begin(), latency_ms.end());
  const double median_latency = latency_ms[latency_ms.size() / 2], max_latency = latency_ms.back();
  std::printf(
      "[dds %s] %zu estimates in 3 s, largest gap %.0f ms; scan -> estimate latency median "
      "%.2f ms, max %.2f ms\n",
      tag.c_str(), window.size(), 1e3 * max_gap_s, median_latency, max_latency);
  EXPECT_LT(median_latency, 40.0);  // one scan period: beyond it the service falls behind
  EXPECT_LT(max_latency, 500.0);    // the topic's deadline

  // the planes, against the analytic terrain and the soles of the standing robot
  stride::plant::TerrainSpec spec;
  spec.type = stride::plant::TerrainType::kWaveField;
  spec.wave = {0.0386, 0.6, 0.6, 5};
  spec.x_min = -2.0;
  spec.x_max = 6.0;
  spec.y_min = -2.0;
  spec.y_max = 2.0;
  const stride::plant::Terrain terrain(spec);
  stride::msg::RobotState state;
  ASSERT_TRUE(state_in.waitFor(state, 2s));
  Eigen::VectorXd q(robot.nq());
  for (int i = 0; i < 3; ++i) q(i) = state.base_position[static_cast<std::size_t>(i)];
  for (int i = 0; i < 4; ++i) q(3 + i) = state.base_orientation[static_cast<std::size_t>(i)];
  for (int j = 0; j < robot.numJoints(); ++j)
    q(7 + j) = state.joint_position[static_cast<std::size_t>(j)];
  stride::model::RobotData data(robot);
  stride::model::forwardKinematics(robot, data, q);
  const stride::msg::TerrainEstimate& e = window.back().estimate;
  ASSERT_EQ(e.plane_count, 4u);
  double worst_normal = 0.0, worst_height = 0.0;
  for (std::uint32_t k = 0; k < e.plane_count; ++k) {
    const stride::msg::TerrainPlane& p = e.planes[k];
    const Eigen::Vector3d n(p.normal[0], p.normal[1], p.normal[2]);
    const double normal_deg =
        std::acos(std::clamp(n.dot(terrain.normal(p.center[0], p.center[1])), -1.0, 1.0)) * 180 /
        M_PI;
    const double height_mm = 1e3 * std::abs(p.center[2] - terrain.height(p.center[0], p.center[1]));
    worst_normal = std::max(worst_normal, normal_deg);
    worst_height = std::max(worst_height, height_mm);
    if (p.role == stride::msg::TerrainRegionRole::TERRAIN_REGION_STANCE) {
      const Eigen::Vector3d sole =
          stride::model::framePlacement(robot, data,
                                        robot.footFrame(static_cast<stride::model::Foot>(p.foot)))
              .translation;
      EXPECT_LT(std::hypot(p.center[0] - sole.x(), p.center[1] - sole.y()), 0.01)
          << "stance region of foot " << p.foot << " is not under its sole";
    }
  }
  std::printf("[dds %s] planes against the terrain: worst normal %.2f deg, worst height %.2f mm\n",
              tag.c_str(), worst_normal, worst_height);
  EXPECT_LT(worst_normal, 3.0);
  EXPECT_LT(worst_height, 5.0);
  {
    std::lock_guard lock(mutex);
    ASSERT_FALSE(health.empty());
    EXPECT_EQ(health.back().mode, HealthMode::HEALTH_OK) << health.back().reason.view();
  }

  // no scans: the plant stops (SIGSTOP); perception says DEGRADED with the reason
  auto lastHealth = [&] {
    std::lock_guard lock(mutex);
    return health.back();
  };
  plant.signal(SIGSTOP);
  const auto stopped_at = Clock::now();
  ASSERT_TRUE(waitFor([&] { return lastHealth().mode == HealthMode::HEALTH_DEGRADED; }, 5s))
      << "perception did not notice the missing scans";
  const double to_degraded = std::chrono::duration<double>(Clock::now() - stopped_at).count();
  const std::string reason(lastHealth().reason.view());
  EXPECT_NE(reason.find("HeightScan stale"), std::string::npos) << reason;
  EXPECT_LT(to_degraded, 1.0) << "health.scan_stale is 0.25 s";
  std::this_thread::sleep_for(500ms);
  const std::size_t before_resume = count();
  plant.signal(SIGCONT);
  const auto resumed_at = Clock::now();
  ASSERT_TRUE(waitFor([&] { return lastHealth().mode == HealthMode::HEALTH_OK; }, 5s))
      << "perception did not recover: " << lastHealth().reason.view();
  const double to_ok = std::chrono::duration<double>(Clock::now() - resumed_at).count();
  EXPECT_TRUE(waitFor([&] { return count() > before_resume + 5; }, 3s)) << "estimates resume";
  std::printf(
      "[dds %s] DEGRADED %.2f s after the scans stopped (\"%s\"), OK %.2f s after they "
      "returned\n",
      tag.c_str(), to_degraded, reason.c_str(), to_ok);

  stop_commands = true;
  commands.join();
  EXPECT_EQ(perception.stop(), 0) << readFile(folder / "perception.log");
  plant.stop();
}

constexpr int kDomainFastCyclone = stride::bus::test_domains::kPerception.first;
constexpr int kDomainCycloneFast = stride::bus::test_domains::kPerception.first + 1;

TEST(PerceptionOverDds, FastPlantCyclonePerception) {
  standAndListen("fast", "cyclone", "fast", kDomainFastCyclone, "fast_cyclone");
}
TEST(PerceptionOverDds, CyclonePlantFastPerception) {
  standAndListen("cyclone", "fast", "cyclone", kDomainCycloneFast, "cyclone_fast");
}

}  // namespace
