// Shared fixtures of the plant tests: the real URDF, and a joint-PD stand-in controller.
#pragma once

#include <gtest/gtest.h>

#include <memory>

#include "stride/math/rotation.hpp"
#include "stride/model/model.hpp"
#include "stride/plant/plant.hpp"

namespace stride::plant::test {

inline const model::RobotModel& robotModel() {
  static const model::RobotModel robot = model::loadRobotModel(model::defaultModelPath());
  return robot;
}

/// Joint PD on the nominal posture, evaluated inside the plant (the JointCommand PD terms).
/// kp 400 N m/rad, kd 8 N m s/rad hold the 24 kg robot on its line feet; kp 150 does not (the
/// ankle-knee-hip chain is then softer than gravity's destabilising stiffness, m g h ≈ 150 N
/// m/rad).
inline PlantCommand nominalPd(const Plant& plant, double kp = 400.0, double kd = 8.0) {
  PlantCommand c = plant.makeCommand();
  c.pd_enabled = true;
  c.q_des = plant.model().robot().nominalConfiguration().tail(plant.model().numJoints());
  c.kp.setConstant(kp);
  c.kd.setConstant(kd);
  return c;
}

inline Eigen::Vector3d rpyOf(const Eigen::VectorXd& q) {
  return math::quaternionToRpy(Eigen::Quaterniond(q(3), q(4), q(5), q(6)));
}

}  // namespace stride::plant::test
