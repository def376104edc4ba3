// The real robot model (common/model's URDF), loaded once per test binary. Link stride::model.
#pragma once

#include "stride/model/model.hpp"

namespace stride::test_support {

/// stride's robot model, loaded once per test binary from model::defaultModelPath().
inline const model::RobotModel& robotModel() {
  static const model::RobotModel robot = model::loadRobotModel(model::defaultModelPath());
  return robot;
}

}  // namespace stride::test_support
