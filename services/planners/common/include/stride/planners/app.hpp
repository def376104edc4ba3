// The app of a LIP planner service (stride-wmg, stride-hlip): the bus loop and main around a
// LipPlannerNode, with stride-mpc's command-line shape:
//
//   stride-<name> [--config deploy/config/<name>.yaml] [--rate HZ] [--duration S]
//                 [--dds fast|cyclone|inproc] [--domain N] [--model URDF] [--scenario FILE
//                 (unused)]
//
// It subscribes stride/robot_state and stride/velocity_command and, at the rate, plans from the
// newest RobotState it has not planned from yet and publishes stride/locomotion_plan; a
// stride/service_health heartbeat goes out at 1 Hz and on every mode change. Exit status: 0 after
// --duration or SIGINT/SIGTERM, 2 on bad input (config, model, arguments: one line naming the
// file, key and value), 1 on any other error.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "stride/model/model.hpp"
#include "stride/planners/lip.hpp"

namespace stride::planners {

struct PlannerAppSpec {
  std::string name;            // "wmg", "hlip": binary stride-<name>, source_id, health.service
  std::string default_config;  // path of deploy/config/<name>.yaml
  /// Loads the config (throws ConfigError naming file, key and value) and builds the planner;
  /// sets rate_hz to the config's rate.
  std::function<std::unique_ptr<LipPlanner>(const std::string& config_path,
                                            const model::RobotModel& robot, double& rate_hz)>
      make;
};

int runLipPlannerApp(int argc, char** argv, const PlannerAppSpec& spec);

}  // namespace stride::planners
