// The stride-perception service loop over a bus Participant, as a function so that a test can run
// it on the in-process bus in a thread.
#pragma once

#include <atomic>

#include "stride/bus/bus.hpp"
#include "stride/model/robot_model.hpp"
#include "stride/perception/settings.hpp"
#include "stride/perception/terrain_estimator.hpp"

namespace stride::perception {

struct RunOptions {
  PerceptionSettings settings{};
  const TerrainTruth* ground_truth{nullptr};  // A/B mode: planes and grid from the true terrain
  const std::atomic<bool>* stop{nullptr};     // ends the loop when set (app::StopFlag::flag())
  double duration_s{0.0};                     // wall-clock limit, 0: none
  bool quiet{false};
};

/// Subscribes HeightScan, RobotState, LocomotionPlan and SimClock; publishes one TerrainEstimate
/// per HeightScan (topic table QoS: reliable, keep-last-1, 500 ms deadline) and ServiceHealth
/// (health.period and on every mode change). Returns 0 when stopped.
int runPerceptionService(const RunOptions& options, const model::RobotModel& robot,
                         bus::Participant& participant);

}  // namespace stride::perception
