// The plant: the MIT Humanoid simulated in ODE, built from stride's URDF through common/model.
//
// Model/World split (as model::RobotModel / model::RobotData):
//   PlantModel — immutable: the body tree, the line-foot geometry, limits and PlantSettings;
//   Plant      — the mutable ODE world over one Terrain; step(command, disturbance) → PlantState.
// No DDS here: the service main (plant/app) wires a Plant to the bus.
//
// State convention is the model's (robot_model.hpp): q = [p_WB, quat (w x y z), q_a], v = [v_B,
// ω_B, q̇_a], both base velocities in base axes. Each ODE body sits at its link's centre of mass
// with the link frame's orientation.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "stride/model/robot_model.hpp"
#include "stride/plant/terrain.hpp"

namespace stride::plant {

enum class StepMethod {
  kWorldStep,  // dWorldStep: the exact (Dantzig LCP) solve, ~160 µs a step here (6× real time)
  kQuickStep,  // dWorldQuickStep: projected Gauss-Seidel, `quickstep_iterations` sweeps; stride's
               // default at 40 sweeps: ~70 µs (14× real time), accelerations within 2.3 % of the
               // exact solve (measurements in docs/plant.md)
};
StepMethod stepMethodFromString(const std::string& name);  // "world_step" | "quick_step"
std::string toString(StepMethod method);

/// Soft contact as a per-point spring-damper, mapped to ODE's ERP/CFM each step:
///   ERP = h k / (h k + c),  CFM = 1 / (h k + c)   (ODE manual, "Soft constraint and constraint
///   force mixing"). The defaults give about 1 mm of penetration under the robot's weight on two
///   feet (four heel/toe points, ~60 N each: 60 / 1e5 = 0.6 mm below the 0.5 mm surface layer) and
///   an over-damped touchdown (no bounce): c is ~1.3 × critical for a quarter of the robot's mass.
struct ContactSettings {
  double mu{1.0};           // Coulomb friction (ODE friction pyramid, dContactApprox1)
  double stiffness{1.0e5};  // k, N/m per contact point
  double damping{2.0e3};    // c, N s/m per contact point
  double surface_layer{
      0.0005};  // m of penetration ODE leaves uncorrected (dWorldSetContactSurfaceLayer)
  int max_points_per_pair{6};       // dCollide contact buffer per (robot geom, terrain) pair
  double foot_radius{0.005};        // m, radius of the heel-toe capsule of each line foot
  bool collide_other_bodies{true};  // torso/hands boxes of the URDF also touch the ground
};

struct PlantSettings {
  double dt{0.001};  // s, fixed integration step (1 kHz)
  StepMethod step_method{StepMethod::kQuickStep};
  int quickstep_iterations{40};
  double joint_erp{0.2};    // hinge drift correction
  double joint_cfm{1e-10};  // hinge softness (≈ rigid)
  double limit_erp{0.2};    // joint-limit stops
  double limit_cfm{1e-6};
  double joint_damping{0.0};   // N m s/rad of viscous damping in every joint (0: none)
  bool finite_rotation{true};  // ODE's finite-rotation body integration (accurate at high ω)
  bool gyroscopic{true};       // ODE's implicit gyroscopic term (stable for light spinning links)
  ContactSettings contact{};
};

/// Throws std::invalid_argument naming the field and value.
void validate(const PlantSettings& settings);

/// One line foot: the capsule's end points (heel, toe) at the sole, in the foot body's frame.
struct LineFootGeometry {
  int body{-1};                                     // model body index of the foot
  int sole_frame{-1};                               // model frame {F}
  Eigen::Vector3d heel_B{Eigen::Vector3d::Zero()};  // heel contact point, foot body frame
  Eigen::Vector3d toe_B{Eigen::Vector3d::Zero()};   // toe contact point, foot body frame
  Eigen::Vector3d up_B{Eigen::Vector3d::UnitZ()};   // sole normal, foot body frame
  Eigen::Vector3d sole_B{Eigen::Vector3d::Zero()};  // origin of {F}, foot body frame
  double l_heel{0.0}, l_toe{0.0};
};

class PlantModel {
 public:
  PlantModel(const model::RobotModel& robot, PlantSettings settings);

  const model::RobotModel& robot() const { return *robot_; }
  const PlantSettings& settings() const { return settings_; }
  int numJoints() const { return robot_->numJoints(); }
  const LineFootGeometry& foot(int f) const { return feet_.at(static_cast<size_t>(f)); }
  /// True when `body` is one of the feet (its URDF collision boxes are replaced by the capsule).
  bool isFoot(int body) const { return body == feet_[0].body || body == feet_[1].body; }

 private:
  const model::RobotModel* robot_;
  PlantSettings settings_;
  std::array<LineFootGeometry, 2> feet_{};
};

/// What the plant applies at each step. Sized by the plant (Plant::makeCommand).
/// τ = torque + kp (q_des − q) + kd (qd_des − q̇) when pd_enabled, then clamped at the efforts.
struct PlantCommand {
  Eigen::VectorXd torque;  // (n_j)
  bool pd_enabled{false};
  Eigen::VectorXd q_des, qd_des, kp, kd;  // (n_j)
};

/// A wrench on the torso at its centre of mass, in world axes (the paper's Fx, τy pushes).
struct Wrench {
  Eigen::Vector3d force{Eigen::Vector3d::Zero()};
  Eigen::Vector3d torque{Eigen::Vector3d::Zero()};
};

struct FootContactState {
  bool in_contact{false};
  int points{0};
  Eigen::Vector3d force_W{Eigen::Vector3d::Zero()};   // on the foot, world axes
  Eigen::Vector3d torque_W{Eigen::Vector3d::Zero()};  // about the sole frame origin, world axes
  Eigen::Vector3d cop_W{Eigen::Vector3d::Zero()};     // normal-force-weighted contact centre
  double max_depth{0.0};                              // deepest point of this step, m
  double normal_force{0.0};  // N, sum of the contact points' forces along their normals (the
                             // sole's load cell in RobotState)
  Eigen::Vector3d sole_position_W{Eigen::Vector3d::Zero()};  // middle of the heel-toe line, W
  Eigen::Vector3d sole_velocity_W{Eigen::Vector3d::Zero()};  // its velocity (slip when loaded)
};

struct PlantState {
  uint64_t tick{0};
  double time{0.0};     // s
  Eigen::VectorXd q;    // (nq)
  Eigen::VectorXd v;    // (nv)
  Eigen::VectorXd tau;  // (n_j) torques applied in the last step, after clamping
  std::array<FootContactState, 2> feet{};
  Wrench disturbance{};            // applied in the last step
  double max_depth{0.0};           // deepest contact point of the last step, any geometry, m
  bool other_body_contact{false};  // a non-foot body touched the ground in the last step
  uint64_t saturation_total{0};    // clamped joint-torque samples since reset
  std::vector<uint64_t> saturation_per_joint;  // (n_j)
};

/// A ray hit on the terrain.
struct RayHit {
  Eigen::Vector3d point{Eigen::Vector3d::Zero()};
  double distance{0.0};
};

class Plant {
 public:
  Plant(const PlantModel& model, const Terrain& terrain);
  ~Plant();
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;

  const PlantModel& model() const { return *model_; }
  const Terrain& terrain() const { return *terrain_; }

  /// Places the robot at (q, v) and clears contacts, time and counters. Throws
  /// std::invalid_argument for wrong sizes or non-finite values.
  void reset(const Eigen::VectorXd& q, const Eigen::VectorXd& v);
  /// The model's nominal standing pose, shifted so the lowest foot point rests on the terrain at
  /// (x, y) = (0, 0) (with the surface layer's worth of penetration).
  Eigen::VectorXd nominalStandingConfiguration() const;
  /// q with its base height chosen so that the lowest heel/toe point is surface_layer below the
  /// terrain (in contact from the first step, with nothing for the contact to correct).
  Eigen::VectorXd placeOnGround(Eigen::VectorXd q) const;

  /// A zero command of the right size (no PD).
  PlantCommand makeCommand() const;

  /// Advances one step of settings().dt. Not allocating; deterministic.
  const PlantState& step(const PlantCommand& command, const Wrench& disturbance = {});
  const PlantState& state() const { return state_; }

  /// Casts a ray against the terrain only (the height scanner's sensor).
  std::optional<RayHit> castRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                double length) const;

  /// Mechanical energy from ODE's bodies: Σ ½ m v² + ½ ωᵀ I ω − m g·p (J).
  double mechanicalEnergy() const;
  /// Per-body mass and world inertia about the CoM as ODE holds them (tests).
  double bodyMass(int body) const;
  Eigen::Matrix3d bodyInertiaWorld(int body) const;
  Eigen::Vector3d bodyComWorld(int body) const;
  Eigen::Vector3d bodyLinearVelocity(int body) const;   // of the CoM, world axes
  Eigen::Vector3d bodyAngularVelocity(int body) const;  // world axes

 private:
  struct Impl;
  void readState();
  const PlantModel* model_;
  const Terrain* terrain_;
  std::unique_ptr<Impl> impl_;
  PlantState state_{};
};

}  // namespace stride::plant
