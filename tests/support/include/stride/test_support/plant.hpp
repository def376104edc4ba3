// The joint-PD stand-in for a controller inside an in-process plant. Link stride::plant to use it.
#pragma once

#include "stride/plant/plant.hpp"

namespace stride::test_support {

/// Joint PD on the nominal posture, evaluated inside the plant (the JointCommand PD terms); the
/// PlantCommand twin of nominalJointPdCommand() (robot.hpp): kp 400 N m/rad, kd 8 N m s/rad hold
/// the robot standing on its line feet, kp 150 does not.
inline plant::PlantCommand nominalJointPd(const plant::Plant& plant, double kp = 400.0,
                                          double kd = 8.0) {
  plant::PlantCommand c = plant.makeCommand();
  c.pd_enabled = true;
  c.q_des = plant.model().robot().nominalConfiguration().tail(plant.model().numJoints());
  c.kp.setConstant(kp);
  c.kd.setConstant(kd);
  return c;
}

}  // namespace stride::test_support
