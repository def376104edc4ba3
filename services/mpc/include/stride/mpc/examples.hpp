// Representative MPC inputs, shared by tests, the benchmark and the problem-file tool.
#pragma once

#include "stride/mpc/reference.hpp"
#include "stride/mpc/srb_model.hpp"

namespace stride::mpc {

/// Standing on the right foot at the origin, CoM above it at the nominal height, weight on it.
[[nodiscard]] inline MpcInput standingInput(const MpcModel& model, double time = 0.0) {
  MpcInput in;
  in.time = time;
  in.x.setZero();
  in.x.segment<3>(state::kPos) = Vec3(0.0, 0.0, model.com_height);
  in.u_applied.setZero();
  in.u_applied(control::kForce + 2) = model.mass * model.gravity;
  in.gait = {kRightFoot, time, 0.0};
  in.terrain = TerrainPlane::flat(0.0);
  return in;
}

/// Mid-stance on the right foot while walking forward at 0.4 m/s (T_st = 0.38 s, T_s = 0.04 s,
/// N = 14): the next touchdown is 0.19 s ahead, the one after it beyond the horizon, so exactly
/// one touchdown lies in the horizon.
[[nodiscard]] inline MpcInput midStanceInput(const MpcModel& model) {
  MpcInput in = standingInput(model, 1.0);
  in.gait = {kRightFoot, 1.0 - 0.19, 0.0};
  in.x.segment<3>(state::kPos) = Vec3(0.0, 0.05, model.com_height);
  in.x.segment<3>(state::kVel) = Vec3(0.4, 0.05, 0.0);
  in.x.segment<3>(state::kRpy) = Vec3(0.02, -0.03, 0.05);
  in.x.segment<3>(state::kFoot) = Vec3(0.0, -0.1, 0.0);
  in.command = {0.4, 0.0, 0.0};
  return in;
}

}  // namespace stride::mpc
