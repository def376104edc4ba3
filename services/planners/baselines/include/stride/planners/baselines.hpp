// The two baseline planners by name, for the apps (stride-wmg, stride-hlip) and for the in-process
// loop (stride-sim): "wmg" (Herdt et al. 2010) and "hlip" (Xiong & Ames 2022).
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "stride/model/model.hpp"
#include "stride/planners/lip.hpp"

namespace stride::planners {

/// deploy/config/<name>.yaml of the source tree.
[[nodiscard]] std::string defaultBaselineConfig(std::string_view name);
/// Loads the config (throws ConfigError naming file, key and value; std::invalid_argument for an
/// unknown name) and builds the planner; `rate_hz` is the config's planning rate.
[[nodiscard]] std::unique_ptr<LipPlanner> makeBaseline(std::string_view name,
                                                       const std::string& config_path,
                                                       const model::RobotModel& robot,
                                                       double& rate_hz);

}  // namespace stride::planners
