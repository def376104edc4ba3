// Shared fixtures of the MPC tests: the model constants and a mid-stance walking input.
#pragma once

#include <Eigen/Core>

#include "stride/mpc/examples.hpp"
#include "stride/mpc/mpc.hpp"
#ifdef STRIDE_MPC_HAS_MODEL
#include "stride/model/model.hpp"
#include "stride/test_support/robot.hpp"
#endif

namespace stride::mpc::testing {

/// M and I of stride's robot model when it is in the build, else MIT-Humanoid-like constants
/// written inline (24 kg, the reference URDF's heel/toe offsets).
inline MpcModel testModel() {
#ifdef STRIDE_MPC_HAS_MODEL
  static const MpcModel model = [] {
    const auto& robot = stride::test_support::robotModel();
    return makeMpcModel(robot);
  }();
  return model;
#else
  MpcModel m;
  m.mass = 24.25;
  m.inertia_B = Eigen::Vector3d(1.1, 1.0, 0.3).asDiagonal();
  m.l_t = 0.085;
  m.l_h = 0.05;
  m.com_height = 0.6;
  return m;
#endif
}

using stride::mpc::midStanceInput;
using stride::mpc::standingInput;

}  // namespace stride::mpc::testing
