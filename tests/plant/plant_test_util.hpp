// Shared fixtures of the plant tests. The real URDF (test_support::robotModel) and the joint-PD
// stand-in controller (test_support::nominalJointPd) are in tests/support.
#pragma once

#include <gtest/gtest.h>

#include <memory>

#include "stride/math/rotation.hpp"
#include "stride/model/model.hpp"
#include "stride/plant/plant.hpp"
#include "stride/test_support/plant.hpp"
#include "stride/test_support/robot.hpp"

namespace stride::plant::test {

inline Eigen::Vector3d rpyOf(const Eigen::VectorXd& q) {
  return math::quaternionToRpy(Eigen::Quaterniond(q(3), q(4), q(5), q(6)));
}

}  // namespace stride::plant::test
