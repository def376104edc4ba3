// The whole stack in one process, without a bus: the plant, the planner and the whole-body
// controller nodes exchanging the same messages the apps exchange over DDS, in the lockstep
// order, in one thread (deterministic). For tuning, fast closed-loop tests and campaigns; the
// integration tests run the same nodes as processes over DDS.
//
// Per tick k: the plant's outputs go to every node; the controller answers RobotState k with
// GaitState k and JointCommand k; the planner, when it owes tick k, plans from RobotState k and
// GaitState k and acks; its plan reaches the controller after the command of tick k, so it is
// applied from tick k + 1 (the default plan delay, docs/gait.md); the plant steps.
#pragma once

#include <memory>
#include <string>

#include "stride/interface/gait.hpp"
#include "stride/model/robot_model.hpp"
#include "stride/mpc/settings.hpp"
#include "stride/perception/settings.hpp"
#include "stride/plant/scenario.hpp"
#include "stride/plant/scenario_run.hpp"
#include "stride/wbc/settings.hpp"

namespace stride::sim {

enum class Planner { kNone, kMpc, kWmg, kHlip };
/// "none", "mpc", "wmg", "hlip": also the planner's lockstep ack name and plan source_id.
[[nodiscard]] const char* toString(Planner planner);

struct LoopOptions {
  plant::Scenario scenario;
  Planner planner{Planner::kMpc};
  wbc::TscSettings tsc{wbc::TscSettings::paperDefaults()};
  mpc::MpcSettings mpc{};
  std::string baseline_config;  // wmg / hlip: its config file (empty: deploy/config/<name>.yaml)
  interface::GaitSettings gait {};
  bool quiet{false};
  std::string trace_path;  // non-empty: a CSV of the controller's references and solution per tick
  bool oracle_disturbance{false};  // diagnostic: the planner is told the scenario's true push
  // diagnostic: the true disturbance also to the whole-body controller's QP dynamics
  bool oracle_disturbance_wbc{false};
  // ---- perception (issue #12, perc2): off by default. On: the perception node fuses the plant's
  // HeightScans and its TerrainEstimate goes to the planner (mpc.yaml terrain_source: estimate
  // uses it); perception_ground_truth: the scenario's true terrain through the same node (A/B).
  bool perception{false};
  bool perception_ground_truth{false};
  perception::PerceptionSettings perception_settings{};
  // ---- end perception
};

struct LoopResult {
  plant::RunSummary summary;
  std::string summary_path;
  double wall_seconds{0.0};
  std::uint64_t wbc_qp_failures{0}, wbc_fallbacks{0};
  std::uint64_t mpc_solver_failures{0}, mpc_fallbacks{0};  // of the planner, whichever it is
};

/// Runs the scenario to its end (or the fall) and writes the plant's logs and summary.
LoopResult runLoop(const LoopOptions& options, const model::RobotModel& robot);

}  // namespace stride::sim
