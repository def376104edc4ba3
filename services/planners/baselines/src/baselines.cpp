#include "stride/planners/baselines.hpp"

#include <stdexcept>

#include "stride/hlip/hlip.hpp"
#include "stride/planners/robot.hpp"
#include "stride/wmg/wmg.hpp"

namespace stride::planners {

std::string defaultBaselineConfig(std::string_view name) {
  return std::string(STRIDE_PLANNERS_CONFIG_DIR "/") + std::string(name) + ".yaml";
}

std::unique_ptr<LipPlanner> makeBaseline(std::string_view name, const std::string& config_path,
                                         const model::RobotModel& robot, double& rate_hz) {
  if (name == "wmg") {
    const wmg::WmgSettings s = wmg::loadWmgSettings(config_path);
    rate_hz = s.rate_hz;
    return std::make_unique<wmg::WmgPlanner>(s, lipModelFromRobot(robot));
  }
  if (name == "hlip") {
    const hlip::HlipSettings s = hlip::loadHlipSettings(config_path);
    rate_hz = s.rate_hz;
    return std::make_unique<hlip::HlipPlanner>(s, lipModelFromRobot(robot));
  }
  throw std::invalid_argument("unknown baseline planner '" + std::string(name) + "' (wmg or hlip)");
}

}  // namespace stride::planners
