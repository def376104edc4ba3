// Shared fixtures of the MPC tests: the model constants and a mid-stance walking input.
#pragma once

#include <Eigen/Core>

#include "stride/mpc/mpc.hpp"
#ifdef STRIDE_MPC_HAS_MODEL
#include "stride/model/model.hpp"
#endif

namespace stride::mpc::testing {

/// M and I of stride's robot model when it is in the build, else MIT-Humanoid-like constants
/// written inline (24 kg, the reference URDF's heel/toe offsets).
inline MpcModel testModel() {
#ifdef STRIDE_MPC_HAS_MODEL
  static const MpcModel model = [] {
    const auto robot = stride::model::loadRobotModel(stride::model::defaultModelPath());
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

/// Standing on the right foot at the origin, CoM above it, weight on the foot.
inline MpcInput standingInput(const MpcModel& model, double time = 0.0) {
  MpcInput in;
  in.time = time;
  in.x.setZero();
  in.x.segment<3>(state::kPos) = Eigen::Vector3d(0.0, 0.0, model.com_height);
  in.u_applied.setZero();
  in.u_applied(control::kForce + 2) = model.mass * model.gravity;
  in.gait = {kRightFoot, time, 0.0};
  in.terrain = TerrainPlane::flat(0.0);
  return in;
}

/// Mid-stance on the right foot while walking forward at 0.4 m/s: one touchdown in the first
/// half of the horizon.
inline MpcInput midStanceInput(const MpcModel& model) {
  MpcInput in = standingInput(model, 1.0);
  in.gait = {kRightFoot, 1.0 - 0.19, 0.0};
  in.x.segment<3>(state::kPos) = Eigen::Vector3d(0.0, 0.05, model.com_height);
  in.x.segment<3>(state::kVel) = Eigen::Vector3d(0.4, 0.05, 0.0);
  in.x.segment<3>(state::kRpy) = Eigen::Vector3d(0.02, -0.03, 0.05);
  in.x.segment<3>(state::kFoot) = Eigen::Vector3d(0.0, -0.1, 0.0);
  in.command = {0.4, 0.0, 0.0};
  return in;
}

}  // namespace stride::mpc::testing
