// The plant service loop: a ScenarioRun wired to the bus, paced in lockstep or by the wall clock.
// A function over a Participant, so that a test can run it on the in-process bus in a thread.
#pragma once

#include <atomic>
#include <optional>
#include <string>

#include "stride/bus/bus.hpp"
#include "stride/model/robot_model.hpp"
#include "stride/plant/scenario.hpp"

namespace stride::plant {

struct ServiceOptions {
  Scenario scenario;
  const std::atomic<bool>* stop{nullptr};  // set from a signal handler to end the run early
  bool quiet{false};                       // no progress lines on stderr
};

/// Exit codes of the service (and of stride-plant).
enum ServiceExit : int {
  kExitOk = 0,               // the run reached its end (fell or not: see the summary)
  kExitBadInput = 2,         // bad scenario, model or arguments
  kExitLockstepTimeout = 3,  // a lockstep participant went silent
};

/// Runs the scenario without the bus, under the plant's own joint PD on the nominal posture (kp,
/// kd): a stand-in controller to check scenarios, contact tuning and logging. Returns an exit
/// code of stride/app/exit_codes.hpp (0: the run reached its end, fallen or not: read the summary).
int runStandaloneJointPd(const ServiceOptions& options, const model::RobotModel& robot, double kp,
                         double kd);

/// Runs the scenario to its end. Writes the CSV log and the JSON summary. Returns an exit code of
/// stride/app/exit_codes.hpp (3: a lockstep partner went silent).
int runPlantService(const ServiceOptions& options, const model::RobotModel& robot,
                    bus::Participant& participant);

}  // namespace stride::plant
