// stride-wmg: the walking motion generator baseline (Herdt et al. 2010) as a bus service.
//
//   stride-wmg [--config deploy/config/wmg.yaml] [--rate HZ] [--duration S]
//              [--dds fast|cyclone|inproc] [--domain N] [--model URDF]
#include "stride/planners/app.hpp"
#include "stride/planners/robot.hpp"
#include "stride/wmg/wmg.hpp"

int main(int argc, char** argv) {
  stride::planners::PlannerAppSpec spec;
  spec.name = "wmg";
  spec.default_config = STRIDE_PLANNERS_CONFIG_DIR "/wmg.yaml";
  spec.make = [](const std::string& config, const stride::model::RobotModel& robot,
                 double& rate_hz) -> std::unique_ptr<stride::planners::LipPlanner> {
    const stride::wmg::WmgSettings s = stride::wmg::loadWmgSettings(config);
    rate_hz = s.rate_hz;
    return std::make_unique<stride::wmg::WmgPlanner>(s, stride::planners::lipModelFromRobot(robot));
  };
  return stride::planners::runLipPlannerApp(argc, argv, spec);
}
