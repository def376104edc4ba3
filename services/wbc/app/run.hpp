// The stride-wbc service loop over a bus Participant, as a function so that a test can run it on
// the in-process bus in a thread (next to the plant's runPlantService).
#pragma once

#include <atomic>

#include "stride/bus/bus.hpp"
#include "stride/bus/fault_config.hpp"
#include "stride/interface/gait.hpp"
#include "stride/model/robot_model.hpp"
#include "stride/wbc/settings.hpp"

namespace stride::wbc {

struct RunOptions {
  TscSettings settings{TscSettings::paperDefaults()};
  interface::GaitSettings gait {};
  // lockstep: bound on waiting for an announced plan; below the plant's lockstep.timeout_s (5 s by
  // default), which bounds its wait for this controller's answer
  double plan_wait_timeout_s{2.0};
  bus::LinkFaultSet faults{};              // link faults (stride::bus::loadLinkFaults)
  const std::atomic<bool>* stop{nullptr};  // ends the loop when set
  double duration_s{0.0};                  // wall-clock limit, 0: none
  bool quiet{false};
};

/// Subscribes RobotState, LocomotionPlan, VelocityCommand and SimClock; publishes a GaitState and a
/// JointCommand per RobotState, joint-damping commands while the state is stale, and ServiceHealth
/// (1 Hz and on mode change).
/// Returns 0 when stopped.
int runWbcService(const RunOptions& options, const model::RobotModel& robot,
                  bus::Participant& participant);

}  // namespace stride::wbc
