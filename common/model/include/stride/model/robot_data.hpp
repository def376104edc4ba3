// The mutable workspace of the algorithms. Build one per thread with RobotData(model); after the
// constructor nothing in the algorithms allocates. Fields are public (as in Pinocchio's Data and
// MuJoCo's mjData): each algorithm documents which fields it fills; read them after the call.
#pragma once

#include <vector>

#include "stride/model/robot_model.hpp"
#include "stride/model/spatial.hpp"

namespace stride::model {

class RobotData {
 public:
  explicit RobotData(const RobotModel& model);

  // kinematics (forwardKinematics)
  std::vector<Placement> X_parent;                // X_λ(i),i: body i in its parent (num_bodies)
  std::vector<Placement> body_placements;         // X_WB: body i in the world (num_bodies)
  std::vector<Vector6d> body_velocities;          // twist of body i in its own frame (num_bodies)
  std::vector<Vector6d> body_bias_accelerations;  // spatial acceleration of body i in its frame
                                                  // with v as given and v̇ = 0 (num_bodies)
  std::vector<Vector6d> joint_motion;             // S_i q̇_i in body i's frame (num_bodies)
  std::vector<Placement> frame_placements;        // X_WF (num_frames), updateFramePlacements

  // Jacobians (computeJointJacobians)
  Matrix6Xd J;  // (6 x nv) column k: the unit motion of dof k as a spatial velocity at the world
                // origin, in world axes ([linear; angular])

  // dynamics
  Eigen::MatrixXd H;    // (nv x nv) joint-space inertia, crba (full, symmetric)
  Eigen::VectorXd nle;  // (nv) C(q, q̇) incl. gravity, nonlinearEffects
  Eigen::VectorXd g;    // (nv) gravity term alone, computeGeneralizedGravity
  Eigen::VectorXd tau;  // (nv) generalized forces, rnea (base rows: the wrench on the base)
  std::vector<SpatialInertia> composite_inertias;  // crba: inertia of subtree i, body axes
  std::vector<Vector6d> body_accelerations;        // rnea: spatial acceleration, body axes
  std::vector<Vector6d> body_forces;           // rnea: force transmitted across joint i, body axes
  std::vector<Vector6d> body_external_forces;  // rnea: external wrench on body i, body axes

  // centre of mass and centroidal quantities
  Vector3d com{Vector3d::Zero()};           // p_WG: centre of mass in the world
  Vector3d com_velocity{Vector3d::Zero()};  // ṗ_WG (centroidalMomentumBias)
  Matrix3Xd J_com;                          // (3 x nv) ṗ_WG = J_com v
  Matrix6Xd A_G;  // (6 x nv) centroidal momentum matrix: h_G = A_G v, rows [linear; angular]
                  // about the CoM in world axes
  Vector6d h_G{Vector6d::Zero()};     // centroidal momentum [m ṗ_G; k_G]
  Vector6d dA_G_v{Vector6d::Zero()};  // Ȧ_G v (ḣ_G = A_G v̇ + Ȧ_G v)
  Matrix6d I_G{Matrix6d::Zero()};     // centroidal composite (locked-joint) spatial inertia
  Matrix3d I_com{Matrix3d::Zero()};   // its rotational part: inertia about the CoM, world axes

  // scratch (do not rely on their contents)
  std::vector<SpatialInertia> composite_inertias_world;  // subtree i about W, world axes
  std::vector<Vector6d> scratch_forces;                  // (num_bodies)
  Eigen::VectorXd scratch_v;                             // (nv)
};

}  // namespace stride::model
