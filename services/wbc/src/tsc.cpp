#include "stride/wbc/tsc.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <iostream>

#include "stride/math/rotation.hpp"

namespace stride::wbc {

namespace {

constexpr int kLinear = 0;   // first row of the linear part of a spatial vector
constexpr int kAngular = 3;  // first row of the angular part

/// Rotation vector e with exp([e]×) = R (the orientation error of R = R_d R_actᵀ).
Eigen::Vector3d rotationError(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

Eigen::Matrix3d yawRotation(double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

qp::QpSettings solverSettings(const TscSettings& s) {
  qp::QpSettings qs;
  qs.max_iterations = s.qp_max_iterations;
  qs.primal_tolerance = s.qp_tolerance;
  qs.dual_tolerance = s.qp_tolerance;
  qs.gap_tolerance = s.qp_tolerance;
  qs.check_convexity = false;  // P is PSD by construction (sums of AᵀA and positive diagonals)
  return qs;
}

}  // namespace

const char* toString(TscStatus status) {
  switch (status) {
    case TscStatus::kSolved:
      return "solved";
    case TscStatus::kQpFailed:
      return "qp_failed";
    case TscStatus::kInvalidState:
      return "invalid_state";
  }
  return "unknown";
}

TscWorkspace::TscWorkspace(const model::RobotModel& model, const TscSettings& settings)
    : data(model),
      q(model.neutralConfiguration()),
      v(Eigen::VectorXd::Zero(model.nv())),
      J_base(6, model.nv()),
      J_contact(12, model.nv()),
      task_A(kTorsoTaskDim, model.nv()),
      task_b(kTorsoTaskDim) {
  const int nv = model.nv(), nj = model.numJoints();
  for (auto& J : J_foot) J.setZero(6, nv);
  J_base.setZero();
  J_contact.setZero();
  for (int feet = 1; feet <= 2; ++feet) {
    const qp::QpDimensions dims{nv + nj + 6 * feet, nv + 7 * feet, math::kLineFootConeRows * feet};
    problem[feet - 1] = qp::DenseQpProblem(dims);
    problem[feet - 1].x_lower.setConstant(-qp::kInf);
    problem[feet - 1].x_upper.setConstant(qp::kInf);
    if (settings.qp_solver == TscSettings::QpSolver::kActiveSet) {
      active_set_solver[feet - 1].emplace(dims, solverSettings(settings));
    } else {
      interior_point_solver[feet - 1].emplace(dims, solverSettings(settings));
    }
  }
  solution.qdd.setZero(nv);
  solution.tau.setZero(nj);
}

TaskSpaceController::TaskSpaceController(const model::RobotModel& model, TscSettings settings)
    : model_(model), settings_(std::move(settings)), nv_(model.nv()), nj_(model.numJoints()) {
  if (nj_ != kNumJoints)
    throw std::invalid_argument("TaskSpaceController: the model has " + std::to_string(nj_) +
                                " joints, the TSC expects " + std::to_string(kNumJoints));
  // the heel/toe geometry is a fact of the model; both feet are alike
  settings_.contact.l_h = model.lHeel(model::Foot::kRight);
  settings_.contact.l_t = model.lToe(model::Foot::kRight);
  const ContactSettings& contact = settings_.contact;
  cone_ = math::lineFootCone(
      {.mu = contact.mu, .l_t = contact.l_t, .l_h = contact.l_h, .F_z_max = contact.F_z_max});
  if (settings_.q_nominal_from_model)
    settings_.q_nominal = model.nominalConfiguration().tail(kNumJoints);
  hip_pitch_ = {model.jointIndex("right_hip_pitch"), model.jointIndex("left_hip_pitch")};
  shoulder_pitch_ = {model.jointIndex("right_shoulder_pitch"),
                     model.jointIndex("left_shoulder_pitch")};
}

int TaskSpaceController::numVariables(ContactState c) const {
  return nv_ + nj_ + 6 * numStanceFeet(c);
}

bool TaskSpaceController::updateState(const Eigen::Ref<const Eigen::VectorXd>& q,
                                      const Eigen::Ref<const Eigen::VectorXd>& v,
                                      TscWorkspace& ws) const {
  ws.state_valid = false;
  if (q.size() != model_.nq() || v.size() != nv_ || !q.allFinite() || !v.allFinite()) {
    ++ws.invalid_states;
    return false;
  }
  const double quat_norm = q.segment<4>(3).norm();
  if (std::abs(quat_norm - 1.0) > 1e-3) {
    ++ws.invalid_states;
    return false;
  }
  ws.q = q;
  ws.q.segment<4>(3) /= quat_norm;
  ws.v = v;
  model::computeAllTerms(model_, ws.data, ws.q, ws.v);
  for (int f = 0; f < model::kNumFeet; ++f) {
    const int frame = model_.footFrame(static_cast<model::Foot>(f));
    model::getFrameJacobian(model_, ws.data, frame, model::ReferenceFrame::kWorldAligned,
                            ws.J_foot[f]);
    ws.Jdot_v_foot[f] =
        model::frameJdotQdot(model_, ws.data, frame, model::ReferenceFrame::kWorldAligned);
    ws.X_WF[f] = ws.data.frame_placements[static_cast<std::size_t>(frame)];
  }
  model::getFrameJacobian(model_, ws.data, model_.baseFrame(), model::ReferenceFrame::kWorldAligned,
                          ws.J_base);
  ws.Jdot_v_base = model::frameJdotQdot(model_, ws.data, model_.baseFrame(),
                                        model::ReferenceFrame::kWorldAligned);
  ws.state_valid = true;
  return true;
}

void TaskSpaceController::postureReference(
    const Eigen::Ref<const Eigen::VectorXd>& q_joints,
    Eigen::Ref<Eigen::Matrix<double, kNumJoints, 1>> q_des) const {
  q_des = settings_.q_nominal;
  // the shoulder pitch follows the opposite hip pitch (Section III-H's arm-swing heuristic)
  for (int side = 0; side < 2; ++side) {
    const int hip = hip_pitch_[1 - side];
    const int shoulder = shoulder_pitch_[side];
    q_des(shoulder) = settings_.q_nominal(shoulder) +
                      settings_.arm_swing_gain * (q_joints(hip) - settings_.q_nominal(hip));
  }
}

TscReference TaskSpaceController::standingReference(const TscWorkspace& ws,
                                                    double com_height) const {
  TscReference ref;
  ref.contact = ContactState::kDoubleSupport;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector2d heading = Eigen::Vector2d::Zero();
  for (int f = 0; f < 2; ++f) {
    const model::Placement& X = ws.X_WF[f];
    center += X.act(Eigen::Vector3d(-settings_.contact.l_h, 0.0, 0.0));
    center += X.act(Eigen::Vector3d(settings_.contact.l_t, 0.0, 0.0));
    heading += X.rotation.col(0).head<2>();
  }
  center /= 4.0;
  ref.com_position = Eigen::Vector3d(center.x(), center.y(), center.z() + com_height);
  ref.torso_rotation = yawRotation(std::atan2(heading.y(), heading.x()));
  ref.wrench_follows_com_task = true;
  const double weight = model_.totalMass() * -model_.gravity().z();
  for (auto& u : ref.foot_wrench) {
    u.setZero();
    u(2) = 0.5 * weight;
  }
  return ref;
}

void TaskSpaceController::addTask(qp::DenseQpProblem& p, const Eigen::Ref<const Eigen::MatrixXd>& A,
                                  const Eigen::Ref<const Eigen::VectorXd>& rhs,
                                  double weight) const {
  // weight · ½‖A q̈ − rhs‖²  →  P_q̈q̈ += weight AᵀA,  q_q̈ −= weight Aᵀ rhs
  p.P.topLeftCorner(nv_, nv_).noalias() += weight * A.transpose() * A;
  p.q.head(nv_).noalias() -= weight * A.transpose() * rhs;
}

void TaskSpaceController::buildProblem(const TscReference& ref, TscWorkspace& ws,
                                       qp::DenseQpProblem& p) const {
  const TscSettings& s = settings_;
  const model::RobotData& d = ws.data;
  p.P.setZero();
  p.q.setZero();
  p.A.setZero();
  p.b.setZero();
  p.G.setZero();

  // regularization: Q_q̈ ‖q̈‖², R_τ ‖τ‖²
  p.P.diagonal().head(nv_).setConstant(s.Q_qdd);
  p.P.diagonal().segment(nv_, nj_).setConstant(s.R_tau);

  // torso task, linear rows on the CoM: A_t = J_com, Ȧ_t q̇ = (Ȧ_G v)_lin / m
  {
    auto A = ws.task_A.topRows<3>();
    auto b = ws.task_b.head<3>();
    A = d.J_com;
    const Eigen::Vector3d bias = d.dA_G_v.head<3>() / model_.totalMass();
    const Eigen::Vector3d cmd = ref.com_acceleration +
                                s.K_P_t.head<3>().cwiseProduct(ref.com_position - d.com) +
                                s.K_D_t.head<3>().cwiseProduct(ref.com_velocity - d.com_velocity);
    b = cmd - bias;
    addTask(p, A, b, s.Q_t);
    ws.wrench_ref = ref.foot_wrench;
    if (ref.wrench_follows_com_task) {
      // the commanded centroidal wrench [m (ṙ_CoM − g); −K_D_CM k_G] about the CoM, distributed
      // over the stance feet by the minimum-norm solution of Σ_f X_f u_f = W
      Vector6d W;
      W.head<3>() = model_.totalMass() * (cmd - model_.gravity());
      W.tail<3>() = -s.K_D_CM * d.h_G.tail<3>();
      Eigen::Matrix<double, 6, 12> X = Eigen::Matrix<double, 6, 12>::Zero();
      const int ns = numStanceFeet(ref.contact);
      int k = 0;
      for (int f = 0; f < 2; ++f) {
        if (!inStance(ref.contact, f)) continue;
        auto Xf = X.middleCols<6>(6 * k++);
        Xf.topLeftCorner<3, 3>().setIdentity();
        Xf.bottomRightCorner<3, 3>().setIdentity();
        Xf.bottomLeftCorner<3, 3>() = math::skew(ws.X_WF[f].translation - d.com);
      }
      if (ns == 1) X.rightCols<6>().setZero();
      // weighted minimum norm, min uᵀ D u. A line foot has no moment about its heel-toe line
      // (its x axis), so that roll moment costs 10⁴ times more than a force and the moment about
      // the CoM along it comes from the normal-force split; its pitch and yaw moments (ankle,
      // friction along the line) cost as forces do. With every moment axis as costly as roll, the
      // split also carried the pitch and yaw parts: at a stop, with the feet side by side, it
      // asked a foot for −400 N and the R_u term lifted that foot (start_stop.yaml: 3.4 body
      // weights at its landing; 2.2 with this weighting).
      Eigen::Matrix<double, 12, 12> D_inv = Eigen::Matrix<double, 12, 12>::Zero();
      for (int j = 0; j < 2; ++j) {
        const int f = ns == 2 ? j : (inStance(ref.contact, 0) ? 0 : 1);
        const Eigen::Matrix3d& R = ws.X_WF[f].rotation;
        D_inv.block<3, 3>(6 * j, 6 * j).setIdentity();
        D_inv.block<3, 3>(6 * j + 3, 6 * j + 3) =
            R * Eigen::Vector3d(1e-4, 1.0, 1.0).asDiagonal() * R.transpose();
      }
      const Eigen::Matrix<double, 6, 12> XD = X * D_inv;
      const Eigen::Matrix<double, 6, 6> XDXt = XD * X.transpose();
      const Eigen::Matrix<double, 12, 1> u = XD.transpose() * XDXt.ldlt().solve(W);
      k = 0;
      for (int f = 0; f < 2; ++f) {
        ws.wrench_ref[f].setZero();
        if (inStance(ref.contact, f)) ws.wrench_ref[f] = u.segment<6>(6 * k++);
      }
    }
  }
  // torso task, angular rows; the gains act in the desired torso axes (roll, pitch, yaw)
  {
    auto A = ws.task_A.topRows<3>();
    auto b = ws.task_b.head<3>();
    const Eigen::Matrix3d& R_WB = d.body_placements[0].rotation;
    const Eigen::Matrix3d& R_d = ref.torso_rotation;
    const Eigen::Vector3d omega = ws.J_base.bottomRows<3>() * ws.v;
    const Eigen::Vector3d e = rotationError(R_d * R_WB.transpose());
    const Eigen::Vector3d cmd =
        ref.torso_omega_dot + R_d * s.K_P_t.tail<3>().cwiseProduct(R_d.transpose() * e) +
        R_d * s.K_D_t.tail<3>().cwiseProduct(R_d.transpose() * (ref.torso_omega - omega));
    A = ws.J_base.bottomRows<3>();
    b = cmd - ws.Jdot_v_base.segment<3>(kAngular);
    addTask(p, A, b, s.Q_t);
  }
  // swing-foot task: position, pitch about the foot's lateral axis and yaw about world z
  const int sw = swingFoot(ref.contact);
  if (sw >= 0) {
    const model::Placement& X = ws.X_WF[sw];
    const model::Matrix6Xd& J = ws.J_foot[sw];
    const Vector6d twist = J * ws.v;
    auto A = ws.task_A.topRows<kSwingTaskDim>();
    auto b = ws.task_b.head<kSwingTaskDim>();
    A.topRows<3>() = J.topRows<3>();
    b.head<3>() = ref.swing.acceleration +
                  s.K_P_sw.head<3>().cwiseProduct(ref.swing.position - X.translation) +
                  s.K_D_sw.head<3>().cwiseProduct(ref.swing.velocity - twist.head<3>()) -
                  ws.Jdot_v_foot[sw].head<3>();
    // R_d = R_z(ψ^d) R_y(θ^d): the landing yaw and the pitch of the foothold's surface
    const Eigen::Matrix3d R_yaw = yawRotation(ref.swing.yaw);
    const Eigen::Matrix3d R_d =
        R_yaw * Eigen::AngleAxisd(ref.swing.pitch, Eigen::Vector3d::UnitY()).toRotationMatrix();
    const Eigen::Vector3d e = rotationError(R_d * X.rotation.transpose());
    const Eigen::Vector3d omega_d =
        ref.swing.yaw_rate * Eigen::Vector3d::UnitZ() + ref.swing.pitch_rate * R_yaw.col(1);
    const Eigen::Vector3d omega_dot_d = ref.swing.yaw_acceleration * Eigen::Vector3d::UnitZ();
    const std::array<Eigen::Vector3d, 2> axes{X.rotation.col(1), Eigen::Vector3d::UnitZ()};
    for (int k = 0; k < 2; ++k) {
      const Eigen::Vector3d& a = axes[k];
      A.row(3 + k).noalias() = a.transpose() * J.bottomRows<3>();
      b(3 + k) = a.dot(omega_dot_d) + s.K_P_sw(3 + k) * a.dot(e) +
                 s.K_D_sw(3 + k) * a.dot(omega_d - twist.tail<3>()) -
                 a.dot(ws.Jdot_v_foot[sw].tail<3>());
    }
    addTask(p, A, b, s.Q_sw);
  }
  // joint posture: q̈_a = K_P_q (q^d − q) − K_D_q q̇ (diagonal, so written straight into P and q)
  postureReference(ws.q.tail(nj_), ws.q_posture);
  for (int j = 0; j < nj_; ++j) {
    const double cmd = s.K_P_q * (ws.q_posture(j) - ws.q(7 + j)) - s.K_D_q * ws.v(6 + j);
    p.P(6 + j, 6 + j) += s.Q_q;
    p.q(6 + j) -= s.Q_q * cmd;
  }
  // centroidal angular momentum damping: k̇_G = A_G,k q̈ + (Ȧ_G v)_k = k̇_G^d − K_D_CM k_G
  {
    auto A = ws.task_A.topRows<3>();
    auto b = ws.task_b.head<3>();
    A = d.A_G.bottomRows<3>();
    b = ref.angular_momentum_rate - s.K_D_CM * d.h_G.tail<3>() - d.dA_G_v.tail<3>();
    addTask(p, A, b, s.Q_CM);
  }

  // equalities: rows [dynamics (nv); contact (6 per stance foot); m_x = 0 (1 per stance foot)]
  p.A.topLeftCorner(nv_, nv_) = d.H;
  for (int j = 0; j < nj_; ++j) p.A(6 + j, nv_ + j) = -1.0;  // −S_aᵀ τ
  p.b.head(nv_) = -d.nle;
  // a known external wrench on the torso (about the whole-body CoM, world axes): its generalized
  // force J_Tᵀ [F; τ + (p_G − p_T) × F] with J_T the torso's world-aligned Jacobian at its origin
  if (ref.external_force.squaredNorm() + ref.external_torque.squaredNorm() > 0.0) {
    const Eigen::Vector3d p_T = d.body_placements[0].translation;
    Vector6d w;
    w.head<3>() = ref.external_force;
    w.tail<3>() = ref.external_torque + (d.com - p_T).cross(ref.external_force);
    p.b.head(nv_).noalias() += ws.J_base.transpose() * w;
  }
  const int ns = numStanceFeet(ref.contact);
  const int contact_row = nv_, mx_row = nv_ + 6 * ns;
  int stance = 0;
  for (int f = 0; f < 2; ++f) {
    if (!inStance(ref.contact, f)) continue;
    const int wo = wrenchOffset(stance);
    const Eigen::Matrix3d& R = ws.X_WF[f].rotation;
    p.A.block(0, wo, nv_, 6) = -ws.J_foot[f].transpose();  // −J_Fᵀ u_F
    // contact rows of this foot: linear rows in W, angular rows in the foot axes, so that the
    // roll row (about the heel-toe line) can be left out for a line foot (contact.roll_free)
    auto Jf = ws.J_contact.middleRows<6>(6 * stance);
    auto rhs_f = ws.contact_rhs.segment<6>(6 * stance);
    Jf.topRows<3>() = ws.J_foot[f].topRows<3>();
    Jf.bottomRows<3>().noalias() = R.transpose() * ws.J_foot[f].bottomRows<3>();
    rhs_f.head<3>() = -ws.Jdot_v_foot[f].head<3>();
    rhs_f.tail<3>().noalias() = -R.transpose() * ws.Jdot_v_foot[f].tail<3>();
    if (s.contact.roll_free) {
      Jf.row(kAngular).setZero();
      rhs_f(kAngular) = 0.0;
    }
    if (ns == 1) {
      p.A.block(contact_row, 0, 6, nv_) = Jf;
      p.b.segment<6>(contact_row) = rhs_f;
    }
    // ^F m_x = x_Fᵀ m_W = 0
    p.A.block<1, 3>(mx_row + stance, wo + kAngular) = R.col(0).transpose();
    // cone rows on ^F u = diag(Rᵀ, Rᵀ) u
    constexpr int kRows = math::kLineFootConeRows;
    auto Gf = p.G.block<kRows, 6>(kRows * stance, wo);
    math::rotateLineFootConeToWorld(cone_, R, Gf);
    p.l.segment<kRows>(kRows * stance).setConstant(-qp::kInf);
    p.u.segment<kRows>(kRows * stance) = cone_.b;
    // R_u ‖u^d − u‖²
    p.P.diagonal().segment<6>(wo).setConstant(s.R_u);
    p.q.segment<6>(wo) = -s.R_u * ws.wrench_ref[f];
    ++stance;
  }
  if (ns == 2) {
    // Both feet fixed close a kinematic loop through two 5-DoF legs: in symmetric stances J_c
    // (12 x nv) loses rank (the legs cannot squeeze along the common hip-pitch axis), and a
    // measured q̇ that is not exactly loop-consistent makes J_c q̈ = −J̇_c q̇ infeasible. The rows
    // are therefore written in the left-singular basis of J_c (an orthogonal change of rows,
    // which keeps the constraint set), and directions with σ < σ_min (and the roll rows left
    // out above) become 0 = 0.
    const auto& Jc = ws.J_contact;
    ws.contact_gram.noalias() = Jc * Jc.transpose();
    ws.contact_eig.compute(ws.contact_gram);
    const auto& U = ws.contact_eig.eigenvectors();
    const auto& lambda = ws.contact_eig.eigenvalues();
    constexpr double kSigmaMin = 1e-4;
    ws.contact_rank = 0;
    for (int i = 0; i < 12; ++i) {
      auto row = p.A.block(contact_row + i, 0, 1, nv_);
      if (lambda(i) > kSigmaMin * kSigmaMin) {
        row.noalias() = U.col(i).transpose() * Jc;
        p.b(contact_row + i) = U.col(i).dot(ws.contact_rhs);
        ++ws.contact_rank;
      } else {
        row.setZero();
        p.b(contact_row + i) = 0.0;
      }
    }
  }
  // bounds: |q̈| ≤ q̈_max, |τ| ≤ τ_max, u free (the cone bounds it)
  p.x_lower.head(nv_).setConstant(-s.qdd_max);
  p.x_upper.head(nv_).setConstant(s.qdd_max);
  p.x_lower.segment(nv_, nj_) = -model_.jointEffortLimits();
  p.x_upper.segment(nv_, nj_) = model_.jointEffortLimits();
}

TscStatus TaskSpaceController::solve(const TscReference& ref, TscWorkspace& ws) const {
  ++ws.ticks;
  if (!ws.state_valid) {
    safeCommand(ws, TscStatus::kInvalidState);
    return ws.solution.status;
  }
  const int k = numStanceFeet(ref.contact) - 1;
  qp::DenseQpProblem& p = ws.problem[static_cast<std::size_t>(k)];
  buildProblem(ref, ws, p);
  const auto slot = static_cast<std::size_t>(k);
  auto& active_set = ws.active_set_solver[slot];
  auto& interior_point = ws.interior_point_solver[slot];
  const qp::QpStatus status = active_set ? active_set->solve(p) : interior_point->solve(p);
  const qp::QpResult& r = active_set ? active_set->result() : interior_point->result();
  TscSolution& out = ws.solution;
  out.qp_status = status;
  out.qp_algorithm = r.algorithm;
  if (active_set && r.algorithm != qp::QpAlgorithm::kActiveSet) ++ws.qp_fallbacks;
  out.qp_iterations = r.iterations;
  out.qp_active_constraints = r.active_constraints;
  out.qp_objective = r.objective;
  out.qp_solve_time_s = r.solve_time_s;
  if (status != qp::QpStatus::kSolved || !r.x.allFinite()) {
    ++ws.qp_failures;
    dumpProblem(p, r, ws);
    safeCommand(ws, TscStatus::kQpFailed);
    return out.status;
  }
  out.status = TscStatus::kSolved;
  out.qdd = r.x.head(nv_);
  out.tau = r.x.segment(nv_, nj_);
  out.joint_damping = 0.0;
  int stance = 0;
  for (int f = 0; f < 2; ++f) {
    if (inStance(ref.contact, f)) {
      out.foot_wrench[f] = r.x.segment<6>(wrenchOffset(stance++));
    } else {
      out.foot_wrench[f].setZero();
    }
  }
  return out.status;
}

void TaskSpaceController::safeCommand(TscWorkspace& ws, TscStatus why) const {
  TscSolution& out = ws.solution;
  out.status = why;
  out.qdd.setZero();
  for (auto& u : out.foot_wrench) u.setZero();
  out.joint_damping = settings_.safety.damping_kd;
  if (ws.state_valid) {
    // gravity compensation of the joints, clamped at the model's efforts
    const Eigen::VectorXd& g = model::computeGeneralizedGravity(model_, ws.data, ws.q);
    out.tau =
        g.tail(nj_).cwiseMax(-model_.jointEffortLimits()).cwiseMin(model_.jointEffortLimits());
  } else {
    out.tau.setZero();
  }
}

void TaskSpaceController::dumpProblem(const qp::DenseQpProblem& p, const qp::QpResult& result,
                                      TscWorkspace& ws) const {
  if (settings_.safety.qp_dump_dir.empty() || ws.qp_dumps >= settings_.safety.max_qp_dumps) return;
  ++ws.qp_dumps;
  const std::filesystem::path path = std::filesystem::path(settings_.safety.qp_dump_dir) /
                                     ("stride_wbc_qp_failure_" + std::to_string(::getpid()) + "_" +
                                      std::to_string(ws.ticks) + ".json");
  try {
    qp::writeProblemFile(path, p, &result, "wbc_tsc_failure");
    ws.last_dump_path = path.string();
    std::cerr << "stride-wbc: QP " << qp::toString(result.status) << " at tick " << ws.ticks << " ("
              << result.message << "), problem written to " << path.string() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "stride-wbc: QP " << qp::toString(result.status)
              << " and the problem could not be written: " << e.what() << "\n";
  }
}

}  // namespace stride::wbc
