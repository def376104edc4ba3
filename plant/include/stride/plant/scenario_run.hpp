// One run of a scenario without any middleware: the plant, its terrain, the disturbance schedule,
// the height scanner, the failure monitor, the CSV log and the JSON summary. The service main
// (plant/app/main.cpp) adds the bus and the lockstep/realtime pacing around it; tests drive it
// directly with a controller in the same thread.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "stride/plant/height_scanner.hpp"
#include "stride/plant/plant.hpp"
#include "stride/plant/scenario.hpp"
#include "stride/plant/terrain.hpp"

namespace stride::plant {

struct RunSummary {
  std::string scenario;
  std::string mode;
  std::string end_reason;  // "duration", "fell", "timeout: ...", "interrupted"
  bool fell{false};
  double fall_time{-1.0};  // s of sim time, -1 when it did not fall
  double sim_time{0.0};    // s
  uint64_t ticks{0};
  double wall_time{0.0};         // s
  double real_time_factor{0.0};  // sim time / wall time
  double min_torso_height{0.0};  // m above the terrain under the base
  double max_abs_pitch{0.0};     // rad
  double max_abs_roll{0.0};      // rad
  double max_penetration{0.0};   // m, deepest contact point seen
  // horizontal (x, y) distance from where the run started: the largest seen, and at the end (m)
  double max_com_drift{0.0}, final_com_drift{0.0};    // whole-body centre of mass
  double max_base_drift{0.0}, final_base_drift{0.0};  // base (torso) origin
  uint64_t saturation_total{0};
  std::map<std::string, uint64_t> saturation_per_joint;
  std::map<std::string, uint64_t> deadline_misses;  // per topic
  uint64_t hold_ticks{0};                           // realtime: ticks run on a held (stale) command
  uint64_t damping_ticks{0};     // realtime: ticks run on the joint-damping fallback
  uint64_t invalid_commands{0};  // rejected (non-finite or mis-sized) commands
};

class ScenarioRun {
 public:
  /// `model` must outlive the run. Throws ScenarioError for a bad initial pose.
  ScenarioRun(const Scenario& scenario, const PlantModel& model);
  ~ScenarioRun();

  const Scenario& scenario() const { return scenario_; }
  Plant& plant() { return *plant_; }
  const Plant& plant() const { return *plant_; }
  const Terrain& terrain() const { return *terrain_; }
  const PlantState& state() const { return plant_->state(); }

  /// The wrench of every scheduled or injected event active at sim time t.
  Wrench disturbanceAt(double t) const;
  /// A Disturbance message from the topic joins the schedule.
  void injectDisturbance(const DisturbanceEvent& event);
  /// The velocity command in force at sim time t (zero before the first entry).
  VelocityCommandPoint velocityCommandAt(double t) const;

  /// One plant tick with the scenario's disturbance, then logging and the failure monitor.
  const PlantState& step(const PlantCommand& command);

  /// Which outputs are due after the tick that produced the current state.
  bool stateDue() const { return dueEvery(scenario_.rates.state_decimation); }
  bool contactDue() const { return dueEvery(scenario_.rates.contact_decimation); }
  bool clockDue() const { return dueEvery(scenario_.rates.clock_decimation); }
  bool scanDue() const;
  bool healthDue() const;
  bool velocityCommandDue() const;
  const HeightScanData& scan() { return scanner_.scan(*plant_); }

  bool fell() const { return fell_; }
  /// Duration reached, or fell with stop_on_fall.
  bool finished() const;
  double torsoHeight() const;  // m, base origin above the terrain under it
  /// Whole-body centre of mass from ODE's bodies, world frame (m).
  Eigen::Vector3d centerOfMass() const;

  // bookkeeping from the service shell
  void countDeadlineMiss(const std::string& topic) { ++deadline_misses_[topic]; }
  void countHoldTick() { ++hold_ticks_; }
  void countDampingTick() { ++damping_ticks_; }
  void countInvalidCommand() { ++invalid_commands_; }
  uint64_t deadlineMissesTotal() const;
  uint64_t fallbackTicks() const { return hold_ticks_ + damping_ticks_; }

  RunSummary summary(double wall_seconds, const std::string& end_reason) const;
  /// Writes <log folder>/<name>_summary.json (when logging is enabled) and returns its path.
  std::string writeSummary(const RunSummary& summary) const;
  std::string csvPath() const { return csv_path_; }

 private:
  bool dueEvery(int n) const { return plant_->state().tick % static_cast<uint64_t>(n) == 0; }
  bool dueAtRate(double hz) const;
  void writeCsvHeader();
  void writeCsvRow();

  Scenario scenario_;
  std::unique_ptr<Terrain> terrain_;
  std::unique_ptr<Plant> plant_;
  HeightScanner scanner_;
  std::vector<DisturbanceEvent> injected_;
  bool fell_{false};
  double fall_time_{-1.0};
  double min_torso_height_{1e9};
  double max_abs_pitch_{0.0}, max_abs_roll_{0.0}, max_penetration_{0.0};
  Eigen::Vector2d com_start_xy_{Eigen::Vector2d::Zero()}, base_start_xy_{Eigen::Vector2d::Zero()};
  double max_com_drift_{0.0}, max_base_drift_{0.0};
  std::map<std::string, uint64_t> deadline_misses_;
  uint64_t hold_ticks_{0}, damping_ticks_{0}, invalid_commands_{0};
  std::string csv_path_;
  std::FILE* csv_{nullptr};
};

}  // namespace stride::plant
