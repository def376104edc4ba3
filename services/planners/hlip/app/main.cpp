// stride-hlip: the H-LIP stepping baseline (Xiong & Ames 2022) as a bus service.
//
//   stride-hlip [--config deploy/config/hlip.yaml] [--rate HZ] [--duration S]
//               [--dds fast|cyclone|inproc] [--domain N] [--model URDF]
#include "stride/hlip/hlip.hpp"
#include "stride/planners/app.hpp"
#include "stride/planners/robot.hpp"

int main(int argc, char** argv) {
  stride::planners::PlannerAppSpec spec;
  spec.name = "hlip";
  spec.default_config = STRIDE_PLANNERS_CONFIG_DIR "/hlip.yaml";
  spec.make = [](const std::string& config, const stride::model::RobotModel& robot,
                 double& rate_hz) -> std::unique_ptr<stride::planners::LipPlanner> {
    const stride::hlip::HlipSettings s = stride::hlip::loadHlipSettings(config);
    rate_hz = s.rate_hz;
    return std::make_unique<stride::hlip::HlipPlanner>(s,
                                                       stride::planners::lipModelFromRobot(robot));
  };
  return stride::planners::runLipPlannerApp(argc, argv, spec);
}
