// stride-wmg: the walking motion generator baseline (Herdt et al. 2010) as a bus service.
//
//   stride-wmg [--config deploy/config/wmg.yaml] [--gait deploy/config/gait.yaml] [--rate HZ]
//              [--duration S] [--dds fast|cyclone|inproc] [--domain N] [--model URDF]
#include "stride/planners/app.hpp"
#include "stride/planners/baselines.hpp"

int main(int argc, char** argv) {
  stride::planners::PlannerAppSpec spec;
  spec.name = "wmg";
  spec.default_config = stride::planners::defaultBaselineConfig(spec.name);
  spec.make = [](const std::string& config, const stride::model::RobotModel& robot,
                 double& rate_hz) {
    return stride::planners::makeBaseline("wmg", config, robot, rate_hz);
  };
  return stride::planners::runLipPlannerApp(argc, argv, spec);
}
