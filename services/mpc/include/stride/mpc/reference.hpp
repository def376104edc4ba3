// The references of eq. (cost_function): x^d from the current state and the velocity command,
// u^d from the stance foot to the CoM carrying the weight, and the pluggable foothold reference
// c^d.
#pragma once

#include <array>

#include "stride/mpc/gait.hpp"
#include "stride/mpc/settings.hpp"
#include "stride/mpc/srb_model.hpp"

namespace stride::mpc {

/// The operator's command: forward and lateral speed in the heading frame, and yaw rate.
struct VelocityCommand {
  double vx{0.0};        // m/s
  double vy{0.0};        // m/s
  double yaw_rate{0.0};  // rad/s
};

/// The terrain plane P = {p | A_P p = b_P} of eq. (terrain_plane), with A_P a unit normal.
struct TerrainPlane {
  Vec3 normal{Vec3::UnitZ()};  // A_P, unit, z > 0
  double offset{0.0};          // b_P
  /// The flat plane z = height.
  [[nodiscard]] static TerrainPlane flat(double height) { return {Vec3::UnitZ(), height}; }
  /// z of the plane above (x, y).
  [[nodiscard]] double heightAt(double x, double y) const {
    return (offset - normal.x() * x - normal.y() * y) / normal.z();
  }
};

/// Everything the MPC is solved from.
struct MpcInput {
  double time{0.0};                                // s, sim time of the observation
  StateVector x{StateVector::Zero()};              // x(t); its c is the stance foot
  ControlVector u_applied{ControlVector::Zero()};  // u_t, the control applied now (linearization)
  GaitPhase gait{};
  VelocityCommand command{};
  TerrainPlane terrain{};
  // the CoM height reference: false, h_c above the plane under p_d (the paper's); true, h_c above
  // the lower of the stance foot and the next foothold c^d_1 (on a wave field the landing plane
  // evaluated under the CoM stretched the trailing leg straight: docs/perception.md)
  bool com_over_footholds{false};
  // an external wrench about the CoM the dynamics should include (world frame): an estimate of a
  // persistent push; zero when none is known
  Vec3 external_force{Vec3::Zero()};
  Vec3 external_torque{Vec3::Zero()};
};

/// The references over the horizon, one entry per stage.
struct MpcReference {
  std::array<StateVector, kMaxHorizon + 1> x_d{};       // x^d_k, k = 0..N
  std::array<ControlVector, kMaxHorizon> u_d{};         // u^d_k, k = 0..N-1
  std::array<Vec3, kMaxFootsteps> c_d{};                // foothold references of the touchdowns
  std::array<double, kMaxFootsteps> landing_yaw{};      // heading of each landing foot
  std::array<double, kMaxHorizon> stage_foot_yaw{};     // yaw of the foot carrying u_k
  std::array<int, kMaxHorizon> stage_foot{};            // which foot carries u_k
  std::array<Vec3, kMaxHorizon> stage_foot_position{};  // its (reference) position
  TouchdownSchedule schedule{};
  double h_c{0.0};  // the CoM height used
};

/// Fills `ref` for the input (no allocation).
void buildReference(const MpcSettings& settings, const MpcModel& model, const MpcInput& input,
                    MpcReference& ref);

}  // namespace stride::mpc
