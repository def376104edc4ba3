// One run of a scenario without any middleware: the plant, its terrain, the disturbance schedule,
// the height scanner, the failure monitor, the CSV log and the JSON summary. The service main
// (plant/app/main.cpp) adds the bus and the lockstep/realtime pacing around it; tests drive it
// directly with a controller in the same thread.
#pragma once

#include <array>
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

/// One touchdown of the gait (recorded from the controller's GaitState by the plant node).
struct TouchdownRecord {
  int foot{0};
  std::string kind;  // early, on_time, late, forced
  std::uint64_t tick{0};
  double time{0.0};                                  // s, detection
  double planned_time{0.0};                          // s, the swing's scheduled touchdown
  double liftoff_time{0.0};                          // s
  Eigen::Vector3d planned{Eigen::Vector3d::Zero()};  // the foothold aimed at
  Eigen::Vector3d actual{Eigen::Vector3d::Zero()};   // the sole at touchdown
  double terrain_minus_plan{0.0};  // m: the ground height under the actual foothold minus the
                                   // planned foothold's height (the paper's Fig. 3a)
};

/// One plan received from a planner (its solve statistics).
struct PlanRecord {
  double time{0.0};  // s, the observation it was solved from
  std::string source;
  const char* status{""};  // a literal (the plant node's statusName): no allocation per plan
  int iterations{0};
  double solve_time_us{0.0};
  double total_time_us{0.0};
  bool degraded{false};
};

/// Ground-truth contact events of the plant: a foot's load onset and the peak normal force in the
/// 60 ms after it, and the horizontal slip of each loaded stance.
struct ImpactRecord {
  int foot{0};
  double time{0.0};
  double peak_force{0.0};  // N
};

/// Realtime: one loss of the JointCommand stream long enough for the plant to damp the joints
/// (older than realtime.command_deadline_ms + grace_period_s): the controller died, hung or was
/// cut off (docs/reliability.md "The whole-body controller killed").
struct CommandGapRecord {
  double held_from{0.0};     // s of sim time: the last command missed its deadline (held)
  double damping_from{0.0};  // s: the hold ended, joint damping from here
  double back_at{-1.0};      // s: the first command after the gap (-1: none came)
  double wall_s{-1.0};       // s of wall time from the last command before the gap to the first
                             // after it (-1: none came)
  std::uint64_t damping_ticks{0};
};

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
  uint64_t damping_ticks{0};                   // realtime: ticks run on the joint-damping fallback
  uint64_t invalid_commands{0};                // rejected (non-finite or mis-sized) commands
  std::vector<CommandGapRecord> command_gaps;  // realtime: the gaps that reached damping
  uint64_t hold_only_gaps{0};  // realtime: late commands that came back within the grace period
  // walking (the plant's ground truth)
  double max_abs_pitch_after_1s{0.0}, max_abs_roll_after_1s{0.0};  // rad
  double initial_torso_height{0.0};
  double max_torso_height_deviation_after_1s{0.0};              // m from the initial torso height
  double velocity_window_start{0.0}, velocity_window_end{0.0};  // s
  Eigen::Vector3d mean_commanded_velocity{Eigen::Vector3d::Zero()};  // vx, vy, yaw rate
  Eigen::Vector3d mean_achieved_velocity{Eigen::Vector3d::Zero()};   // CoM in the heading frame
  std::vector<ImpactRecord> impacts;
  uint64_t slips{0};              // stances whose sole slid more than 1 cm while loaded
  double max_slip_distance{0.0};  // m
  // the controller's gait, recorded by the plant node (empty without one)
  std::vector<TouchdownRecord> touchdowns;
  uint64_t steps{0}, early_touchdowns{0}, on_time_touchdowns{0}, late_touchdowns{0},
      forced_touchdowns{0};
  std::vector<PlanRecord> plans;
  uint64_t lockstep_acks_dropped{0};  // lockstep: ackers stepped on without (docs/reliability.md)
  // lockstep: copies of a tick's state re-sent while waiting (all; after tick 0, i.e. once the
  // controller had answered), and commands ignored as answers to an answered or older tick
  uint64_t lockstep_state_resends{0}, lockstep_state_resends_after_start{0};
  uint64_t lockstep_ignored_answers{0};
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
  /// Ticks between two HeightScans (0: scanning is off).
  std::uint64_t scanPeriodTicks() const;
  bool healthDue() const;
  bool velocityCommandDue() const;
  const HeightScanData& scan() { return scanner_.scan(*plant_); }

  bool fell() const { return fell_; }
  /// Duration reached, or fell with stop_on_fall.
  bool finished() const;
  double torsoHeight() const;  // m, base origin above the terrain under it
  /// Whole-body centre of mass from ODE's bodies, world frame (m), and its velocity.
  Eigen::Vector3d centerOfMass() const;
  Eigen::Vector3d centerOfMassVelocity() const;

  // bookkeeping from the service shell
  void countDeadlineMiss(const std::string& topic) { ++deadline_misses_[topic]; }
  void countHoldTick() { ++hold_ticks_; }
  void countDampingTick() { ++damping_ticks_; }
  void countInvalidCommand() { ++invalid_commands_; }
  uint64_t deadlineMissesTotal() const;
  uint64_t fallbackTicks() const { return hold_ticks_ + damping_ticks_; }
  uint64_t invalidCommands() const { return invalid_commands_; }

  RunSummary summary(double wall_seconds, const std::string& end_reason) const;
  /// Writes <log folder>/<name>_summary.json (when logging is enabled), and the touchdowns and
  /// plans of the summary as <name>_touchdowns.csv and <name>_plans.csv; returns the JSON's path.
  std::string writeSummary(const RunSummary& summary) const;
  std::string csvPath() const { return csv_path_; }

 private:
  bool dueEvery(int n) const { return plant_->state().tick % static_cast<uint64_t>(n) == 0; }
  bool dueAtRate(double hz) const;
  void writeCsvHeader();
  void writeCsvRow();
  void updateMetrics(const PlantState& s);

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
  // walking metrics
  Wrench disturbance_at_com_{};  // the scenario's wrench about the whole-body CoM, this tick
  double initial_torso_height_{0.0};
  double max_abs_pitch_late_{0.0}, max_abs_roll_late_{0.0}, max_height_deviation_{0.0};
  double velocity_window_start_{0.0};
  Eigen::Vector3d commanded_sum_{Eigen::Vector3d::Zero()}, achieved_sum_{Eigen::Vector3d::Zero()};
  uint64_t velocity_samples_{0};
  double yaw_window_start_{0.0}, last_yaw_{0.0}, unwrapped_yaw_{0.0};
  struct FootTracker {
    bool loaded{false};
    double unload_time{-1.0};
    double onset{-1.0};
    double peak{0.0};
    bool in_window{false};
    double slip{0.0};
    double load_time{0.0};
  };
  std::array<FootTracker, 2> feet_{};
  std::vector<ImpactRecord> impacts_;
  uint64_t slips_{0};
  double max_slip_{0.0};
  std::string csv_path_;
  std::FILE* csv_{nullptr};
};

}  // namespace stride::plant
