// Rigid-body algorithms over (RobotModel, RobotData), in the style of Pinocchio: free functions
// that write into data and return a const reference to the result. Featherstone, "Rigid Body
// Dynamics Algorithms" (2008), is the source of the recursions (chapter numbers on each function).
//
// Conventions: see robot_model.hpp (q = [p_WB, quat w x y z, joints], v = [v_B, ω_B, joint rates],
// spatial rows [linear; angular]). Size mismatches throw std::invalid_argument naming the argument.
// None of these functions allocates.
//
// The equations of motion, the paper's eq. (1):  H(q) v̇ + C(q, v) = S_aᵀ τ + Σ J_cᵀ u.
#pragma once

#include <span>

#include "stride/model/robot_data.hpp"
#include "stride/model/robot_model.hpp"
#include "stride/model/spatial.hpp"

namespace stride::model {

using ConstVectorRef = Eigen::Ref<const Eigen::VectorXd>;

/// How a frame's velocity, Jacobian, acceleration or wrench is expressed.
enum class ReferenceFrame : std::uint8_t {
  kLocal,         // at the frame origin, in the frame's own axes
  kWorldAligned,  // at the frame origin, in world axes (what a contact task uses)
};

// ---------------------------------------------------------------------------------------------
// kinematics

/// Body placements X_WB and joint transforms (fills X_parent, body_placements).
void forwardKinematics(const RobotModel& model, RobotData& data, const ConstVectorRef& q);

/// As above, plus body twists and the bias accelerations for v̇ = 0 (fills body_velocities,
/// joint_motion, body_bias_accelerations). Needed by frameVelocity and frameJdotQdot.
void forwardKinematics(const RobotModel& model, RobotData& data, const ConstVectorRef& q,
                       const ConstVectorRef& v);

/// Placement X_WF of every frame, from the last forwardKinematics (fills frame_placements).
const std::vector<Placement>& updateFramePlacements(const RobotModel& model, RobotData& data);

/// Placement X_WF of one frame, from the last forwardKinematics (updates frame_placements[frame]).
const Placement& framePlacement(const RobotModel& model, RobotData& data, int frame);

/// Twist of a frame [v; ω], from the last forwardKinematics(q, v).
Vector6d frameVelocity(const RobotModel& model, const RobotData& data, int frame,
                       ReferenceFrame reference);

/// J̇ v of a frame: its classical acceleration [p̈_F; ω̇_F] at v̇ = 0, from the last
/// forwardKinematics(q, v). kWorldAligned: in world axes, so that [p̈; ω̇] = J v̇ + J̇ v with J the
/// world-aligned Jacobian. kLocal: the same vector rotated into the frame axes (R_WFᵀ [p̈; ω̇]);
/// note this is not d/dt(J_local) v (they differ by ω × v in the linear rows).
Vector6d frameJdotQdot(const RobotModel& model, const RobotData& data, int frame,
                       ReferenceFrame reference);

/// Forward kinematics and the world spatial Jacobian columns of every dof (fills J).
const Matrix6Xd& computeJointJacobians(const RobotModel& model, RobotData& data,
                                       const ConstVectorRef& q);

/// The same from the last forwardKinematics, without recomputing it (fills J).
const Matrix6Xd& computeJointJacobians(const RobotModel& model, RobotData& data);

/// Jacobian (6 x nv) of a frame, [v; ω] = J v, from the last computeJointJacobians. Columns of dofs
/// that do not move the frame are zero. J must be 6 x nv.
void getFrameJacobian(const RobotModel& model, const RobotData& data, int frame,
                      ReferenceFrame reference, Eigen::Ref<Matrix6Xd> J);

/// computeJointJacobians(q) followed by getFrameJacobian.
void frameJacobian(const RobotModel& model, RobotData& data, const ConstVectorRef& q, int frame,
                   ReferenceFrame reference, Eigen::Ref<Matrix6Xd> J);

// ---------------------------------------------------------------------------------------------
// dynamics

/// Joint-space inertia H(q) by the composite-rigid-body algorithm (Featherstone ch. 6). Fills H
/// (both triangles), composite_inertias, and the kinematics.
const Eigen::MatrixXd& crba(const RobotModel& model, RobotData& data, const ConstVectorRef& q);

/// C(q, v): Coriolis, centrifugal and gravity terms, = rnea(q, v, 0) (fills nle).
const Eigen::VectorXd& nonlinearEffects(const RobotModel& model, RobotData& data,
                                        const ConstVectorRef& q, const ConstVectorRef& v);

/// The gravity term alone, = rnea(q, 0, 0) (fills g).
const Eigen::VectorXd& computeGeneralizedGravity(const RobotModel& model, RobotData& data,
                                                 const ConstVectorRef& q);

/// Inverse dynamics by the recursive Newton-Euler algorithm (Featherstone ch. 5):
/// tau = H(q) a + C(q, v). The base rows are the wrench the base would need, in base axes.
const Eigen::VectorXd& rnea(const RobotModel& model, RobotData& data, const ConstVectorRef& q,
                            const ConstVectorRef& v, const ConstVectorRef& a);

/// An external wrench [force; torque] applied ON the robot at a frame's origin.
struct FrameWrench {
  int frame{0};
  Vector6d wrench{Vector6d::Zero()};
  ReferenceFrame reference{ReferenceFrame::kWorldAligned};  // axes of `wrench`
};

/// Inverse dynamics with external wrenches: tau = H a + C − Σ J_Fᵀ f_F (J_F in the wrench's
/// reference). With the stance-foot contact wrenches this is the paper's eq. (1) solved for S_aᵀ τ.
const Eigen::VectorXd& rnea(const RobotModel& model, RobotData& data, const ConstVectorRef& q,
                            const ConstVectorRef& v, const ConstVectorRef& a,
                            std::span<const FrameWrench> external_wrenches);

// ---------------------------------------------------------------------------------------------
// centre of mass and centroidal dynamics (Orin, Goswami & Lee 2013)

/// p_WG, the whole-body centre of mass (fills com and the kinematics).
const Vector3d& centerOfMass(const RobotModel& model, RobotData& data, const ConstVectorRef& q);

/// J_com (3 x nv), ṗ_WG = J_com v (fills J_com, com and J).
const Matrix3Xd& comJacobian(const RobotModel& model, RobotData& data, const ConstVectorRef& q);

/// Centroidal momentum matrix A_G (6 x nv): h_G = [m ṗ_G; k_G] = A_G v, about the CoM in world
/// axes. Also fills com, J_com (= A_G's linear rows / m), I_G and I_com.
const Matrix6Xd& centroidalMomentumMatrix(const RobotModel& model, RobotData& data,
                                          const ConstVectorRef& q);

/// Ȧ_G v, so that ḣ_G = A_G v̇ + Ȧ_G v. Also fills A_G, h_G, com, com_velocity, J_com, I_G, I_com
/// and the kinematics with velocities.
const Vector6d& centroidalMomentumBias(const RobotModel& model, RobotData& data,
                                       const ConstVectorRef& q, const ConstVectorRef& v);

/// The composite rigid-body (locked-joint) rotational inertia about the CoM, in world axes, at
/// pose q: Σ_i R_i I_i R_iᵀ + m_i [c_i − c]×ᵀ [c_i − c]×. This is the MPC's SRBM inertia I
/// (the paper's eq. (2), "expressed in the world frame"). Fills I_com, I_G and com.
const Matrix3d& compositeInertiaAboutCom(const RobotModel& model, RobotData& data,
                                         const ConstVectorRef& q);

/// Everything a whole-body controller needs per tick: forwardKinematics(q, v), all frame
/// placements, J, H, nle, com, J_com, A_G, h_G, Ȧ_G v, I_G, I_com.
void computeAllTerms(const RobotModel& model, RobotData& data, const ConstVectorRef& q,
                     const ConstVectorRef& v);

// ---------------------------------------------------------------------------------------------
// configuration space

/// q_out = q ⊕ v: the base moves along the SE(3) exponential of its body twist (v_B, ω_B)
/// (constant over a unit time; scale v by dt first), the joints add. q_out may alias q.
void integrate(const RobotModel& model, const ConstVectorRef& q, const ConstVectorRef& v,
               Eigen::Ref<Eigen::VectorXd> q_out);

/// v_out = q1 ⊖ q0, the inverse of integrate: integrate(q0, v_out) == q1.
void difference(const RobotModel& model, const ConstVectorRef& q0, const ConstVectorRef& q1,
                Eigen::Ref<Eigen::VectorXd> v_out);

/// Normalizes the base quaternion of q in place (throws std::invalid_argument if it is ~zero).
void normalizeConfiguration(const RobotModel& model, Eigen::Ref<Eigen::VectorXd> q);

/// R_WB and p_WB of the base from q.
Placement basePlacement(const ConstVectorRef& q);

/// Writes p_WB and R_WB (as a unit quaternion) into q's base coordinates.
void setBasePlacement(const Placement& X_WB, Eigen::Ref<Eigen::VectorXd> q);

}  // namespace stride::model
