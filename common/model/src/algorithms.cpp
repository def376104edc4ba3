// Rigid-body algorithms (Featherstone 2008), in body coordinates with [linear; angular] rows.
//
// Notation: X_parent[i] = X_λi is the pose of body i in its parent λ(i); S_i is the motion
// subspace of joint i in body i's frame; v_i, a_i, f_i are body i's twist, spatial acceleration
// and the force it transmits to its parent, all in body i's frame.
#include "stride/model/algorithms.hpp"

#include <stdexcept>
#include <string>

namespace stride::model {

namespace {

// ---------------------------------------------------------------------------------------------
// spatial operations, X = X_AB (pose of B in A)

// motion in A coordinates -> B coordinates: ω_B = Rᵀ ω_A, v_B = Rᵀ (v_A − p × ω_A)
inline Vector6d motionToChild(const Placement& X, const Vector6d& m) {
  Vector6d out;
  out.tail<3>().noalias() = X.rotation.transpose() * m.tail<3>();
  out.head<3>().noalias() =
      X.rotation.transpose() * (m.head<3>() - X.translation.cross(m.tail<3>()));
  return out;
}

// motion in B coordinates -> A coordinates: ω_A = R ω_B, v_A = R v_B + p × ω_A
inline Vector6d motionToParent(const Placement& X, const Vector6d& m) {
  Vector6d out;
  out.tail<3>().noalias() = X.rotation * m.tail<3>();
  out.head<3>().noalias() = X.rotation * m.head<3>();
  out.head<3>() += X.translation.cross(out.tail<3>());
  return out;
}

// force in B coordinates -> A coordinates: f_A = R f_B, τ_A = R τ_B + p × f_A
inline Vector6d forceToParent(const Placement& X, const Vector6d& f) {
  Vector6d out;
  out.head<3>().noalias() = X.rotation * f.head<3>();
  out.tail<3>().noalias() = X.rotation * f.tail<3>();
  out.tail<3>() += X.translation.cross(out.head<3>());
  return out;
}

// spatial cross product for motions: [ω × v' + v × ω'; ω × ω']
inline Vector6d crossMotion(const Vector6d& m, const Vector6d& other) {
  Vector6d out;
  out.head<3>() = m.tail<3>().cross(other.head<3>()) + m.head<3>().cross(other.tail<3>());
  out.tail<3>() = m.tail<3>().cross(other.tail<3>());
  return out;
}

// spatial cross product of a motion with a force: [ω × f; ω × τ + v × f]
inline Vector6d crossForce(const Vector6d& m, const Vector6d& f) {
  Vector6d out;
  out.head<3>() = m.tail<3>().cross(f.head<3>());
  out.tail<3>() = m.tail<3>().cross(f.tail<3>()) + m.head<3>().cross(f.head<3>());
  return out;
}

// the motion subspace S_i of a 1-dof joint, times a rate
inline Vector6d jointMotion(const Body& body, double rate) {
  Vector6d s = Vector6d::Zero();
  if (body.joint_type == JointType::kPrismatic) {
    s.head<3>() = body.joint_axis * rate;
  } else {
    s.tail<3>() = body.joint_axis * rate;
  }
  return s;
}

// S_iᵀ f
inline double jointForce(const Body& body, const Vector6d& f) {
  return body.joint_type == JointType::kPrismatic ? body.joint_axis.dot(f.head<3>())
                                                  : body.joint_axis.dot(f.tail<3>());
}

inline Placement jointPlacement(const Body& body, double position) {
  Placement X;
  if (body.joint_type == JointType::kPrismatic) {
    X.rotation = body.X_PJ.rotation;
    X.translation = body.X_PJ.translation + body.X_PJ.rotation * (body.joint_axis * position);
  } else {
    X.rotation.noalias() =
        body.X_PJ.rotation * Eigen::AngleAxisd(position, body.joint_axis).toRotationMatrix();
    X.translation = body.X_PJ.translation;
  }
  return X;
}

void checkSize(Eigen::Index size, int expected, const char* name) {
  if (size != expected) {
    throw std::invalid_argument(std::string("stride::model: ") + name + " has size " +
                                std::to_string(size) + ", expected " + std::to_string(expected));
  }
}

void checkFrame(const RobotModel& model, int frame) {
  if (frame < 0 || frame >= model.numFrames()) {
    throw std::out_of_range("stride::model: frame index " + std::to_string(frame) +
                            " out of range [0, " + std::to_string(model.numFrames()) + ")");
  }
}

// ---------------------------------------------------------------------------------------------
// passes shared by the public functions

void kinematicsPositions(const RobotModel& model, RobotData& data, const ConstVectorRef& q) {
  checkSize(q.size(), model.nq(), "q");
  const auto& bodies = model.bodies();
  data.X_parent[0] = basePlacement(q);
  data.body_placements[0] = data.X_parent[0];
  for (std::size_t i = 1; i < bodies.size(); ++i) {
    const Body& body = bodies[i];
    data.X_parent[i] = jointPlacement(body, q[body.idx_q]);
    data.body_placements[i] =
        data.body_placements[static_cast<std::size_t>(body.parent)] * data.X_parent[i];
  }
}

// twists and bias accelerations (v̇ = 0), after kinematicsPositions
void kinematicsVelocities(const RobotModel& model, RobotData& data, const ConstVectorRef& v) {
  checkSize(v.size(), model.nv(), "v");
  const auto& bodies = model.bodies();
  data.body_velocities[0] = v.head<6>();
  data.joint_motion[0] = v.head<6>();
  data.body_bias_accelerations[0].setZero();
  for (std::size_t i = 1; i < bodies.size(); ++i) {
    const Body& body = bodies[i];
    const auto parent = static_cast<std::size_t>(body.parent);
    data.joint_motion[i] = jointMotion(body, v[body.idx_v]);
    data.body_velocities[i] =
        motionToChild(data.X_parent[i], data.body_velocities[parent]) + data.joint_motion[i];
    data.body_bias_accelerations[i] =
        motionToChild(data.X_parent[i], data.body_bias_accelerations[parent]) +
        crossMotion(data.body_velocities[i], data.joint_motion[i]);
  }
}

// the columns of data.J, after kinematicsPositions
void fillJointJacobians(const RobotModel& model, RobotData& data) {
  const auto& bodies = model.bodies();
  const Placement& X_WB = data.body_placements[0];
  data.J.leftCols<6>().setZero();
  data.J.block<3, 3>(0, 0) = X_WB.rotation;
  data.J.block<3, 3>(0, 3).noalias() = skew(X_WB.translation) * X_WB.rotation;
  data.J.block<3, 3>(3, 3) = X_WB.rotation;
  for (std::size_t i = 1; i < bodies.size(); ++i) {
    data.J.col(bodies[i].idx_v) =
        motionToParent(data.body_placements[i], jointMotion(bodies[i], 1.0));
  }
}

// data.H, after kinematicsPositions (Featherstone 2008, Table 6.2)
void fillCrba(const RobotModel& model, RobotData& data) {
  const auto& bodies = model.bodies();
  const int n = model.numBodies();
  for (int i = 0; i < n; ++i) {
    data.composite_inertias[static_cast<std::size_t>(i)] = model.bodySpatialInertia(i);
  }
  for (int i = n - 1; i > 0; --i) {
    const auto ui = static_cast<std::size_t>(i);
    data.composite_inertias[static_cast<std::size_t>(bodies[ui].parent)] +=
        data.composite_inertias[ui].expressedIn(data.X_parent[ui]);
  }
  data.H.setZero();
  data.H.topLeftCorner<6, 6>() = data.composite_inertias[0].matrix();
  for (int i = 1; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const Body& body = bodies[ui];
    Vector6d F = data.composite_inertias[ui].apply(jointMotion(body, 1.0));
    const int vi = body.idx_v;
    data.H(vi, vi) = jointForce(body, F);
    // carry F up the tree: H_ij = S_jᵀ X_jiᵀ F
    std::size_t j = ui;
    while (true) {
      F = forceToParent(data.X_parent[j], F);
      j = static_cast<std::size_t>(bodies[j].parent);
      if (j == 0) {
        data.H.block<6, 1>(0, vi) = F;
        data.H.block<1, 6>(vi, 0) = F.transpose();
        break;
      }
      const int vj = bodies[j].idx_v;
      data.H(vj, vi) = data.H(vi, vj) = jointForce(bodies[j], F);
    }
  }
}

// RNEA after kinematicsPositions. v, a may be null (zero); gravity on or off; result into `out`.
void rneaPass(const RobotModel& model, RobotData& data, const ConstVectorRef* v,
              const ConstVectorRef* a, bool with_gravity,
              std::span<const FrameWrench> external_wrenches, Eigen::VectorXd& out) {
  const auto& bodies = model.bodies();
  const std::size_t n = bodies.size();
  if (v != nullptr) checkSize(v->size(), model.nv(), "v");
  if (a != nullptr) checkSize(a->size(), model.nv(), "a");

  // base: gravity enters as a fictitious upward acceleration of the whole tree
  Vector6d& v0 = data.body_velocities[0];
  Vector6d& a0 = data.body_accelerations[0];
  v0 = v != nullptr ? Vector6d(v->head<6>()) : Vector6d::Zero();
  a0 = a != nullptr ? Vector6d(a->head<6>()) : Vector6d::Zero();
  if (with_gravity) {
    a0.head<3>().noalias() -= data.body_placements[0].rotation.transpose() * model.gravity();
  }
  for (std::size_t i = 1; i < n; ++i) {
    const Body& body = bodies[i];
    const auto parent = static_cast<std::size_t>(body.parent);
    const double qd = v != nullptr ? (*v)[body.idx_v] : 0.0;
    const double qdd = a != nullptr ? (*a)[body.idx_v] : 0.0;
    const Vector6d vJ = jointMotion(body, qd);
    data.body_velocities[i] = motionToChild(data.X_parent[i], data.body_velocities[parent]) + vJ;
    data.body_accelerations[i] = motionToChild(data.X_parent[i], data.body_accelerations[parent]) +
                                 jointMotion(body, qdd) + crossMotion(data.body_velocities[i], vJ);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const SpatialInertia& I = model.bodySpatialInertia(static_cast<int>(i));
    data.body_forces[i] = I.apply(data.body_accelerations[i]) +
                          crossForce(data.body_velocities[i], I.apply(data.body_velocities[i]));
    data.body_external_forces[i].setZero();
  }
  // external wrenches, moved to their body's origin and axes
  for (const FrameWrench& w : external_wrenches) {
    checkFrame(model, w.frame);
    const Frame& frame = model.frame(w.frame);
    const auto b = static_cast<std::size_t>(frame.body);
    const Matrix3d R_to_body = w.reference == ReferenceFrame::kWorldAligned
                                   ? Matrix3d(data.body_placements[b].rotation.transpose())
                                   : frame.X_BF.rotation;
    Vector6d f_B;
    f_B.head<3>().noalias() = R_to_body * w.wrench.head<3>();
    f_B.tail<3>().noalias() = R_to_body * w.wrench.tail<3>();
    f_B.tail<3>() += frame.X_BF.translation.cross(f_B.head<3>());
    data.body_external_forces[b] += f_B;
    data.body_forces[b] -= f_B;
  }
  for (std::size_t i = n - 1; i > 0; --i) {
    const Body& body = bodies[i];
    out[body.idx_v] = jointForce(body, data.body_forces[i]);
    data.body_forces[static_cast<std::size_t>(body.parent)] +=
        forceToParent(data.X_parent[i], data.body_forces[i]);
  }
  out.head<6>() = data.body_forces[0];
}

// A_G, com, J_com, I_G, I_com, after kinematicsPositions and fillJointJacobians
void fillCentroidal(const RobotModel& model, RobotData& data) {
  const auto& bodies = model.bodies();
  const int n = model.numBodies();
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    data.composite_inertias_world[ui] =
        model.bodySpatialInertia(i).expressedIn(data.body_placements[ui]);
  }
  for (int i = n - 1; i > 0; --i) {
    const auto ui = static_cast<std::size_t>(i);
    data.composite_inertias_world[static_cast<std::size_t>(bodies[ui].parent)] +=
        data.composite_inertias_world[ui];
  }
  const SpatialInertia& total = data.composite_inertias_world[0];
  data.com = total.com();
  // momentum about the world origin of each dof's unit motion, then moved to the CoM
  for (int c = 0; c < 6; ++c) data.A_G.col(c) = total.apply(data.J.col(c));
  for (int i = 1; i < n; ++i) {
    const int c = bodies[static_cast<std::size_t>(i)].idx_v;
    data.A_G.col(c) =
        data.composite_inertias_world[static_cast<std::size_t>(i)].apply(data.J.col(c));
  }
  for (int c = 0; c < model.nv(); ++c) {
    data.A_G.col(c).tail<3>() -= data.com.cross(data.A_G.col(c).head<3>());
  }
  data.J_com = data.A_G.topRows<3>() / total.mass;
  data.I_com = total.rotationalAboutCom();
  data.I_G.setZero();
  data.I_G.topLeftCorner<3, 3>().diagonal().setConstant(total.mass);
  data.I_G.bottomRightCorner<3, 3>() = data.I_com;
}

// h_G, com_velocity, Ȧ_G v, after kinematicsVelocities and fillCentroidal
void fillCentroidalBias(const RobotModel& model, RobotData& data, const ConstVectorRef& v) {
  data.h_G.noalias() = data.A_G * v;
  data.com_velocity = data.h_G.head<3>() / model.totalMass();
  // ḣ about the world origin at v̇ = 0: Σ I_i a_i + v_i ×* I_i v_i, summed in world axes
  Vector6d hdot_O = Vector6d::Zero();
  for (int i = 0; i < model.numBodies(); ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const SpatialInertia& I = model.bodySpatialInertia(i);
    const Vector6d f = I.apply(data.body_bias_accelerations[ui]) +
                       crossForce(data.body_velocities[ui], I.apply(data.body_velocities[ui]));
    hdot_O += forceToParent(data.body_placements[ui], f);
  }
  // k_G = k_O − c × l, and ċ × l = ċ × m ċ = 0
  data.dA_G_v.head<3>() = hdot_O.head<3>();
  data.dA_G_v.tail<3>() = hdot_O.tail<3>() - data.com.cross(hdot_O.head<3>());
}

inline Placement framePlacementFromBodies(const RobotModel& model, const RobotData& data,
                                          int frame) {
  const Frame& f = model.frame(frame);
  return data.body_placements[static_cast<std::size_t>(f.body)] * f.X_BF;
}

// SE(3) exponential helpers: V(ω) = I + (1 − cos θ)/θ² [ω]× + (θ − sin θ)/θ³ [ω]×²
void se3Coefficients(double theta, double& a, double& b) {
  if (theta < 1e-4) {
    const double t2 = theta * theta;
    a = 0.5 - t2 / 24.0;
    b = 1.0 / 6.0 - t2 / 120.0;
  } else {
    a = (1.0 - std::cos(theta)) / (theta * theta);
    b = (theta - std::sin(theta)) / (theta * theta * theta);
  }
}

}  // namespace

// -----------------------------------------------------------------------------------------------
// RobotData

RobotData::RobotData(const RobotModel& model) {
  const auto nb = static_cast<std::size_t>(model.numBodies());
  const auto nf = static_cast<std::size_t>(model.numFrames());
  const int nv = model.nv();
  X_parent.assign(nb, Placement::Identity());
  body_placements.assign(nb, Placement::Identity());
  body_velocities.assign(nb, Vector6d::Zero());
  body_bias_accelerations.assign(nb, Vector6d::Zero());
  joint_motion.assign(nb, Vector6d::Zero());
  frame_placements.assign(nf, Placement::Identity());
  J = Matrix6Xd::Zero(6, nv);
  H = Eigen::MatrixXd::Zero(nv, nv);
  nle = Eigen::VectorXd::Zero(nv);
  g = Eigen::VectorXd::Zero(nv);
  tau = Eigen::VectorXd::Zero(nv);
  composite_inertias.assign(nb, SpatialInertia{});
  body_accelerations.assign(nb, Vector6d::Zero());
  body_forces.assign(nb, Vector6d::Zero());
  body_external_forces.assign(nb, Vector6d::Zero());
  J_com = Matrix3Xd::Zero(3, nv);
  A_G = Matrix6Xd::Zero(6, nv);
  composite_inertias_world.assign(nb, SpatialInertia{});
  scratch_forces.assign(nb, Vector6d::Zero());
  scratch_v = Eigen::VectorXd::Zero(nv);
}

// -----------------------------------------------------------------------------------------------
// kinematics

void forwardKinematics(const RobotModel& model, RobotData& data, const ConstVectorRef& q) {
  kinematicsPositions(model, data, q);
}

void forwardKinematics(const RobotModel& model, RobotData& data, const ConstVectorRef& q,
                       const ConstVectorRef& v) {
  kinematicsPositions(model, data, q);
  kinematicsVelocities(model, data, v);
}

const std::vector<Placement>& updateFramePlacements(const RobotModel& model, RobotData& data) {
  for (int f = 0; f < model.numFrames(); ++f) {
    data.frame_placements[static_cast<std::size_t>(f)] = framePlacementFromBodies(model, data, f);
  }
  return data.frame_placements;
}

const Placement& framePlacement(const RobotModel& model, RobotData& data, int frame) {
  checkFrame(model, frame);
  Placement& X = data.frame_placements[static_cast<std::size_t>(frame)];
  X = framePlacementFromBodies(model, data, frame);
  return X;
}

Vector6d frameVelocity(const RobotModel& model, const RobotData& data, int frame,
                       ReferenceFrame reference) {
  checkFrame(model, frame);
  const Frame& f = model.frame(frame);
  const auto b = static_cast<std::size_t>(f.body);
  const Vector6d& vb = data.body_velocities[b];
  // in body axes: velocity of the frame origin and the angular velocity
  Vector6d out;
  out.head<3>() = vb.head<3>() + vb.tail<3>().cross(f.X_BF.translation);
  out.tail<3>() = vb.tail<3>();
  const Matrix3d R = reference == ReferenceFrame::kWorldAligned
                         ? data.body_placements[b].rotation
                         : Matrix3d(f.X_BF.rotation.transpose());
  out.head<3>() = R * out.head<3>().eval();
  out.tail<3>() = R * out.tail<3>().eval();
  return out;
}

Vector6d frameJdotQdot(const RobotModel& model, const RobotData& data, int frame,
                       ReferenceFrame reference) {
  checkFrame(model, frame);
  const Frame& f = model.frame(frame);
  const auto b = static_cast<std::size_t>(f.body);
  const Vector6d& vb = data.body_velocities[b];
  const Vector6d& ab = data.body_bias_accelerations[b];
  const Vector3d& p = f.X_BF.translation;
  const auto w = vb.tail<3>();
  // classical acceleration of the frame origin, body axes: v̇ + ω̇ × p + ω × (v + ω × p)
  Vector6d out;
  out.head<3>() = ab.head<3>() + ab.tail<3>().cross(p) + w.cross(vb.head<3>() + w.cross(p));
  out.tail<3>() = ab.tail<3>();
  const Matrix3d R = reference == ReferenceFrame::kWorldAligned
                         ? data.body_placements[b].rotation
                         : Matrix3d(f.X_BF.rotation.transpose());
  out.head<3>() = R * out.head<3>().eval();
  out.tail<3>() = R * out.tail<3>().eval();
  return out;
}

const Matrix6Xd& computeJointJacobians(const RobotModel& model, RobotData& data,
                                       const ConstVectorRef& q) {
  kinematicsPositions(model, data, q);
  fillJointJacobians(model, data);
  return data.J;
}

const Matrix6Xd& computeJointJacobians(const RobotModel& model, RobotData& data) {
  fillJointJacobians(model, data);
  return data.J;
}

void getFrameJacobian(const RobotModel& model, const RobotData& data, int frame,
                      ReferenceFrame reference, Eigen::Ref<Matrix6Xd> J) {
  checkFrame(model, frame);
  checkSize(J.cols(), model.nv(), "J (columns)");
  const Frame& f = model.frame(frame);
  const Placement X_WF = framePlacementFromBodies(model, data, frame);
  const Vector3d& p = X_WF.translation;
  const auto& bodies = model.bodies();
  J.setZero();
  // v_F = v_O + ω × p_WF for each column of the support
  auto setColumn = [&](int c) {
    const auto col = data.J.col(c);
    J.col(c).head<3>() = col.head<3>() + col.tail<3>().cross(p);
    J.col(c).tail<3>() = col.tail<3>();
  };
  for (int b = f.body; b > 0; b = bodies[static_cast<std::size_t>(b)].parent) {
    setColumn(bodies[static_cast<std::size_t>(b)].idx_v);
  }
  for (int c = 0; c < 6; ++c) setColumn(c);
  if (reference == ReferenceFrame::kLocal) {
    // column by column: fixed-size temporaries only
    const Matrix3d Rt = X_WF.rotation.transpose();
    for (int c = 0; c < J.cols(); ++c) {
      const Vector3d lin = Rt * J.col(c).head<3>();
      const Vector3d ang = Rt * J.col(c).tail<3>();
      J.col(c).head<3>() = lin;
      J.col(c).tail<3>() = ang;
    }
  }
}

void frameJacobian(const RobotModel& model, RobotData& data, const ConstVectorRef& q, int frame,
                   ReferenceFrame reference, Eigen::Ref<Matrix6Xd> J) {
  computeJointJacobians(model, data, q);
  getFrameJacobian(model, data, frame, reference, J);
}

// -----------------------------------------------------------------------------------------------
// dynamics

const Eigen::MatrixXd& crba(const RobotModel& model, RobotData& data, const ConstVectorRef& q) {
  kinematicsPositions(model, data, q);
  fillCrba(model, data);
  return data.H;
}

const Eigen::VectorXd& nonlinearEffects(const RobotModel& model, RobotData& data,
                                        const ConstVectorRef& q, const ConstVectorRef& v) {
  kinematicsPositions(model, data, q);
  rneaPass(model, data, &v, nullptr, true, {}, data.nle);
  return data.nle;
}

const Eigen::VectorXd& computeGeneralizedGravity(const RobotModel& model, RobotData& data,
                                                 const ConstVectorRef& q) {
  kinematicsPositions(model, data, q);
  rneaPass(model, data, nullptr, nullptr, true, {}, data.g);
  return data.g;
}

const Eigen::VectorXd& rnea(const RobotModel& model, RobotData& data, const ConstVectorRef& q,
                            const ConstVectorRef& v, const ConstVectorRef& a) {
  kinematicsPositions(model, data, q);
  rneaPass(model, data, &v, &a, true, {}, data.tau);
  return data.tau;
}

const Eigen::VectorXd& rnea(const RobotModel& model, RobotData& data, const ConstVectorRef& q,
                            const ConstVectorRef& v, const ConstVectorRef& a,
                            std::span<const FrameWrench> external_wrenches) {
  kinematicsPositions(model, data, q);
  rneaPass(model, data, &v, &a, true, external_wrenches, data.tau);
  return data.tau;
}

// -----------------------------------------------------------------------------------------------
// centre of mass and centroidal dynamics

const Vector3d& centerOfMass(const RobotModel& model, RobotData& data, const ConstVectorRef& q) {
  kinematicsPositions(model, data, q);
  Vector3d sum = Vector3d::Zero();
  for (int i = 0; i < model.numBodies(); ++i) {
    const Body& body = model.body(i);
    sum += body.mass * data.body_placements[static_cast<std::size_t>(i)].act(body.com);
  }
  data.com = sum / model.totalMass();
  return data.com;
}

const Matrix3Xd& comJacobian(const RobotModel& model, RobotData& data, const ConstVectorRef& q) {
  centroidalMomentumMatrix(model, data, q);
  return data.J_com;
}

const Matrix6Xd& centroidalMomentumMatrix(const RobotModel& model, RobotData& data,
                                          const ConstVectorRef& q) {
  kinematicsPositions(model, data, q);
  fillJointJacobians(model, data);
  fillCentroidal(model, data);
  return data.A_G;
}

const Vector6d& centroidalMomentumBias(const RobotModel& model, RobotData& data,
                                       const ConstVectorRef& q, const ConstVectorRef& v) {
  kinematicsPositions(model, data, q);
  kinematicsVelocities(model, data, v);
  fillJointJacobians(model, data);
  fillCentroidal(model, data);
  fillCentroidalBias(model, data, v);
  return data.dA_G_v;
}

const Matrix3d& compositeInertiaAboutCom(const RobotModel& model, RobotData& data,
                                         const ConstVectorRef& q) {
  kinematicsPositions(model, data, q);
  SpatialInertia total;
  for (int i = 0; i < model.numBodies(); ++i) {
    total +=
        model.bodySpatialInertia(i).expressedIn(data.body_placements[static_cast<std::size_t>(i)]);
  }
  data.com = total.com();
  data.I_com = total.rotationalAboutCom();
  data.I_G.setZero();
  data.I_G.topLeftCorner<3, 3>().diagonal().setConstant(total.mass);
  data.I_G.bottomRightCorner<3, 3>() = data.I_com;
  return data.I_com;
}

void computeAllTerms(const RobotModel& model, RobotData& data, const ConstVectorRef& q,
                     const ConstVectorRef& v) {
  kinematicsPositions(model, data, q);
  kinematicsVelocities(model, data, v);
  updateFramePlacements(model, data);
  fillJointJacobians(model, data);
  fillCrba(model, data);
  fillCentroidal(model, data);
  fillCentroidalBias(model, data, v);
  // rneaPass overwrites body_velocities with the same values and body_accelerations with the
  // gravity-including ones; the bias accelerations used above stay in body_bias_accelerations
  rneaPass(model, data, &v, nullptr, true, {}, data.nle);
}

// -----------------------------------------------------------------------------------------------
// configuration space

Placement basePlacement(const ConstVectorRef& q) {
  if (q.size() < 7) checkSize(q.size(), 7, "q (at least the base)");
  Placement X;
  X.translation = q.head<3>();
  X.rotation = Quaterniond(q[3], q[4], q[5], q[6]).normalized().toRotationMatrix();
  return X;
}

void setBasePlacement(const Placement& X_WB, Eigen::Ref<Eigen::VectorXd> q) {
  if (q.size() < 7) checkSize(q.size(), 7, "q (at least the base)");
  q.head<3>() = X_WB.translation;
  const Quaterniond quat = Quaterniond(X_WB.rotation).normalized();
  q[3] = quat.w();
  q[4] = quat.x();
  q[5] = quat.y();
  q[6] = quat.z();
}

void integrate(const RobotModel& model, const ConstVectorRef& q, const ConstVectorRef& v,
               Eigen::Ref<Eigen::VectorXd> q_out) {
  checkSize(q.size(), model.nq(), "q");
  checkSize(v.size(), model.nv(), "v");
  checkSize(q_out.size(), model.nq(), "q_out");
  const Vector3d p = q.head<3>();
  const Quaterniond quat = Quaterniond(q[3], q[4], q[5], q[6]).normalized();
  const Vector3d v_lin = v.head<3>();
  const Vector3d w = v.segment<3>(3);
  const double theta = w.norm();
  double a = 0, b = 0;
  se3Coefficients(theta, a, b);
  const Matrix3d wx = skew(w);
  const Matrix3d V = Matrix3d::Identity() + a * wx + b * wx * wx;
  const Vector3d p_new = p + quat.toRotationMatrix() * (V * v_lin);
  // quaternion exponential of the body-frame rotation vector
  Quaterniond dq;
  if (theta < 1e-8) {
    dq = Quaterniond(1.0, 0.5 * w.x(), 0.5 * w.y(), 0.5 * w.z());
  } else {
    dq = Quaterniond(Eigen::AngleAxisd(theta, w / theta));
  }
  const Quaterniond q_new = (quat * dq).normalized();
  q_out.head<3>() = p_new;
  q_out[3] = q_new.w();
  q_out[4] = q_new.x();
  q_out[5] = q_new.y();
  q_out[6] = q_new.z();
  const int nj = model.numJoints();
  q_out.tail(nj) = q.tail(nj) + v.tail(nj);
}

void difference(const RobotModel& model, const ConstVectorRef& q0, const ConstVectorRef& q1,
                Eigen::Ref<Eigen::VectorXd> v_out) {
  checkSize(q0.size(), model.nq(), "q0");
  checkSize(q1.size(), model.nq(), "q1");
  checkSize(v_out.size(), model.nv(), "v_out");
  const Quaterniond quat0 = Quaterniond(q0[3], q0[4], q0[5], q0[6]).normalized();
  const Quaterniond quat1 = Quaterniond(q1[3], q1[4], q1[5], q1[6]).normalized();
  Quaterniond dq = quat0.conjugate() * quat1;
  if (dq.w() < 0.0) dq.coeffs() = -dq.coeffs();  // the shorter rotation
  const double sin_half = dq.vec().norm();
  const double theta = 2.0 * std::atan2(sin_half, dq.w());
  const Vector3d w =
      sin_half < 1e-12 ? Vector3d(2.0 * dq.vec()) : Vector3d(dq.vec() * (theta / sin_half));
  const Vector3d p_rel = quat0.toRotationMatrix().transpose() * (q1.head<3>() - q0.head<3>());
  double a = 0, b = 0;
  se3Coefficients(theta, a, b);
  const Matrix3d wx = skew(w);
  const Matrix3d V = Matrix3d::Identity() + a * wx + b * wx * wx;
  v_out.head<3>() = V.inverse() * p_rel;
  v_out.segment<3>(3) = w;
  const int nj = model.numJoints();
  v_out.tail(nj) = q1.tail(nj) - q0.tail(nj);
}

void normalizeConfiguration(const RobotModel& model, Eigen::Ref<Eigen::VectorXd> q) {
  checkSize(q.size(), model.nq(), "q");
  const double norm = q.segment<4>(3).norm();
  if (!(norm > 1e-12)) {
    throw std::invalid_argument("stride::model: the base quaternion of q is zero or not finite");
  }
  q.segment<4>(3) /= norm;
}

}  // namespace stride::model
