// The stride-wbc service loop over a bus Participant, as a function so that a test can run it on
// the in-process bus in a thread (next to the plant's runPlantService).
#pragma once

#include <atomic>
#include <cstdint>

#include "stride/bus/bus.hpp"
#include "stride/bus/fault_config.hpp"
#include "stride/interface/gait.hpp"
#include "stride/model/robot_model.hpp"
#include "stride/wbc/settings.hpp"

namespace stride::wbc {

/// The counters runWbcService stops with (the same as its last line on stderr), for a test that
/// runs the loop in a thread and asserts them.
struct RunReport {
  std::uint64_t messages_in{0}, messages_out{0};
  std::uint64_t fallback_cycles{0};   // ticks not tracking a fresh plan or standing (ServiceHealth)
  std::uint64_t start_up_damping{0};  // of them: damping before the first RobotState and SimClock
  std::uint64_t qp_failures{0};       // TscWorkspace::qp_failures: gravity compensation answered
  std::uint64_t qp_hand_overs{0};     // TscWorkspace::qp_fallbacks: active set to interior point
  std::uint64_t rejected_invalid{0};  // by the node and by the bus readers
  std::uint64_t deadline_missed{0};   // the bus readers' QoS deadlines (RobotState, plans)
  std::uint64_t stale_plans_rejected{0};
  std::uint64_t plan_waits{0}, plan_wait_timeouts{0};
  std::uint64_t plan_losses{0};
  std::uint64_t steps{0};
};

struct RunOptions {
  TscSettings settings{TscSettings::paperDefaults()};
  interface::GaitSettings gait {};
  // lockstep: bound on waiting for an announced plan; below the plant's lockstep.timeout_s (5 s by
  // default), which bounds its wait for this controller's answer
  double plan_wait_timeout_s{2.0};
  // lockstep: a planner is in the stack; wait for its first plan too (WbcNode::awaitFirstPlan)
  bool await_first_plan{false};
  bus::LinkFaultSet faults{};              // link faults (stride::bus::loadLinkFaults)
  const std::atomic<bool>* stop{nullptr};  // ends the loop when set
  double duration_s{0.0};                  // wall-clock limit, 0: none
  bool quiet{false};
  RunReport* report{nullptr};  // filled when the loop stops, if set
};

/// Subscribes RobotState, LocomotionPlan, VelocityCommand and SimClock; publishes a GaitState and a
/// JointCommand per RobotState, joint-damping commands while the state is stale, and ServiceHealth
/// (1 Hz and on mode change).
/// Returns 0 when stopped; its counters go to stderr and to *options.report.
int runWbcService(const RunOptions& options, const model::RobotModel& robot,
                  bus::Participant& participant);

}  // namespace stride::wbc
