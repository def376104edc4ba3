// Scenario files (deploy/scenarios/*.yaml): terrain, initial pose, pushes, velocity commands,
// duration, failure criterion, logging, mode and rates of one plant run. The schema is documented
// in docs/plant.md; every key is checked: an unknown key or a bad value throws ScenarioError with
// the file, the line, the key and the value.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "stride/app/config.hpp"
#include "stride/interface/command.hpp"
#include "stride/plant/plant.hpp"
#include "stride/plant/terrain.hpp"

namespace stride::plant {

/// A bad scenario file or value, in the house format ("<file>:<line>: <key> = '<value>': why").
using ScenarioError = app::ConfigError;

enum class RunMode { kLockstep, kRealtime };
std::string toString(RunMode mode);

/// A wrench about the whole-body centre of mass from `start` for `duration` seconds (world axes);
/// the plant applies the force at the torso body's CoM with the moment that makes the wrench about
/// the whole-body CoM exactly this one (ScenarioRun::step).
struct DisturbanceEvent {
  double start{0.0}, duration{0.0};                 // s
  Eigen::Vector3d force{Eigen::Vector3d::Zero()};   // N
  Eigen::Vector3d torque{Eigen::Vector3d::Zero()};  // N m
  bool activeAt(double t) const { return t >= start && t < start + duration; }
};

/// The operator's velocity command from `time` on (held until the next entry).
struct VelocityCommandPoint {
  double time{0.0};
  double vx{0.0}, vy{0.0}, yaw_rate{0.0};
  interface::GaitRequest gait {
    interface::GaitRequest::kAuto
  };
};

struct RateSettings {
  double physics_hz{1000.0};
  int state_decimation{1};    // RobotState every n ticks
  int contact_decimation{1};  // ContactWrenches every n ticks
  int clock_decimation{1};    // SimClock every n ticks
  double health_hz{2.0};      // ServiceHealth
  double velocity_command_hz{10.0};
};

struct HeightScanSettings {
  bool enabled{true};
  double rate_hz{25.0};     // 20–30 Hz
  double noise_std{0.005};  // m, Gaussian on the measured height
  double dropout{0.02};     // probability that a sample is invalid
  uint64_t seed{7};
  double sensor_height{1.2};                    // m above the torso origin where the rays start
  double foot_half_size{0.12};                  // m, square grid around each foot
  double foot_step{0.04};                       // m
  double ahead_x_min{0.15}, ahead_x_max{0.95};  // m ahead of the torso, heading frame
  double ahead_y_min{-0.3}, ahead_y_max{0.3};
  double ahead_step{0.08};
};

struct LockstepSettings {
  double timeout_s{5.0};              // bounded wait for the answering JointCommand
  std::string command_source{"wbc"};  // who is expected to answer (named in the timeout error)
  std::vector<std::string> ack_from;  // services that also ack (LockstepAck) the ticks they owe
};

struct RealtimeSettings {
  double command_deadline_s{0.005};  // a command older than this is missed
  double grace_period_s{0.05};       // hold the last command this long, then damp
  double fallback_damping{5.0};      // N m s/rad of joint damping after the grace period
};

struct FailureCriterion {
  double torso_height_below{0.3};  // m, base height above the terrain under it (the paper's 0.3 m)
  bool stop_on_fall{true};
};

struct LogSettings {
  bool enabled{true};
  std::string folder{"logs"};  // relative paths are relative to the working directory
  int decimation{1};           // a CSV row every n ticks
};

struct InitialPose {
  Eigen::Vector2d base_xy{Eigen::Vector2d::Zero()};
  Eigen::Vector3d base_rpy{Eigen::Vector3d::Zero()};  // rad
  double height_above_ground{0.0};                    // m; > 0 drops the robot from that height
  std::map<std::string, double> joints;               // overrides of the nominal posture, rad
  Eigen::Vector3d base_linear_velocity{Eigen::Vector3d::Zero()};  // world axes, m/s
};

struct Scenario {
  std::string name;
  std::string source;    // file the scenario came from
  double duration{5.0};  // s of sim time
  RunMode mode{RunMode::kLockstep};
  RateSettings rates{};
  PlantSettings physics{};
  TerrainSpec terrain{};
  InitialPose initial_pose{};
  std::vector<DisturbanceEvent> disturbances;
  std::vector<VelocityCommandPoint> velocity_commands;
  FailureCriterion failure{};
  HeightScanSettings height_scan{};
  LockstepSettings lockstep{};
  RealtimeSettings realtime{};
  LogSettings log{};
};

/// Reads and validates a scenario file. Throws ScenarioError ("<file>:<line>: <key> = <value>:
/// why").
Scenario loadScenario(const std::string& path);
/// The same from YAML text; `source_name` stands for the file name in messages.
Scenario parseScenario(const std::string& yaml_text, const std::string& source_name = "<string>");

/// The initial configuration: nominal posture, joint overrides, base pose, placed on the terrain
/// and lifted by height_above_ground. Unknown joint names throw ScenarioError.
Eigen::VectorXd initialConfiguration(const Scenario& scenario, const Plant& plant);
Eigen::VectorXd initialVelocity(const Scenario& scenario, const Plant& plant);

}  // namespace stride::plant
