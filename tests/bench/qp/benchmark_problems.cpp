#include "benchmark_problems.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <vector>

#include "stride/math/rotation.hpp"
#include "stride/model/model.hpp"

namespace stride::qp::bench {
namespace {

using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;
using math::skew;

// line-foot contact wrench cone in the foot frame (the paper's eq. (CWC1) and the heel/toe
// split for m_z): rows c = [c_F, c_m] with lower ≤ c·[F; m] ≤ upper
struct ConeRow {
  Eigen::Matrix<double, 1, 6> c;
  double lower, upper;
};

std::vector<ConeRow> lineFootCone(double mu, double fz_max, double l_toe, double l_heel) {
  std::vector<ConeRow> rows;
  const auto add = [&](std::initializer_list<double> c, double lo, double up) {
    ConeRow r;
    int i = 0;
    for (double v : c) r.c[i++] = v;
    r.lower = lo;
    r.upper = up;
    rows.push_back(r);
  };
  const double inf = kInf;
  // columns: fx fy fz mx my mz
  add({0, 0, 1, 0, 0, 0}, 0.0, fz_max);  // 0 ≤ F_z ≤ F_z^max
  add({1, 0, -mu, 0, 0, 0}, -inf, 0.0);  // |F_x| ≤ μ F_z
  add({-1, 0, -mu, 0, 0, 0}, -inf, 0.0);
  add({0, 1, -mu, 0, 0, 0}, -inf, 0.0);  // |F_y| ≤ μ F_z
  add({0, -1, -mu, 0, 0, 0}, -inf, 0.0);
  add({0, 0, -l_heel, 0, 1, 0}, -inf, 0.0);  // m_y ≤ F_z l_h
  add({0, 0, -l_toe, 0, -1, 0}, -inf, 0.0);  // −F_z l_t ≤ m_y
  // heel force F^h = (l_t F − ...)/L: |l_t F_y − m_z| ≤ μ (l_t F_z + m_y)
  add({0, l_toe, -mu * l_toe, 0, -mu, -1}, -inf, 0.0);
  add({0, -l_toe, -mu * l_toe, 0, -mu, 1}, -inf, 0.0);
  // toe force: |l_h F_y + m_z| ≤ μ (l_h F_z − m_y)
  add({0, l_heel, -mu * l_heel, 0, mu, 1}, -inf, 0.0);
  add({0, -l_heel, -mu * l_heel, 0, mu, -1}, -inf, 0.0);
  return rows;
}

// a cone row in the foot frame F as a row on the world-frame wrench: ^F u = diag(R_WFᵀ, R_WFᵀ) u
Eigen::Matrix<double, 1, 6> toWorld(const Eigen::Matrix<double, 1, 6>& c, const Matrix3d& R_WF) {
  Eigen::Matrix<double, 1, 6> w;
  w.head<3>() = c.head<3>() * R_WF.transpose();
  w.tail<3>() = c.tail<3>() * R_WF.transpose();
  return w;
}

struct Triplets {
  std::vector<Eigen::Triplet<double>> t;
  void add(int r, int c, double v) {
    if (v != 0.0) t.emplace_back(r, c, v);
  }
  void addBlock(int r, int c, const MatrixXd& m) {
    for (int j = 0; j < m.cols(); ++j)
      for (int i = 0; i < m.rows(); ++i) add(r + i, c + j, m(i, j));
  }
  Eigen::SparseMatrix<double> build(int rows, int cols) const {
    Eigen::SparseMatrix<double> m(rows, cols);
    m.setFromTriplets(t.begin(), t.end());
    m.makeCompressed();
    return m;
  }
};

}  // namespace

SparseQpProblem makeMpcMidstanceQp() {
  // Table I and the paper's constants
  constexpr int N = 14, nx = 15, nu = 6, N_le = 3, k_touchdown = 5;
  constexpr double T_s = 0.04, M = 24.25, g = 9.81, M_b = 10.0;
  constexpr double mu = 0.5, fz_max = 600.0, l_toe = 0.10, l_heel = 0.05;
  const Vector3d dc_max(0.5, 0.4, 0.3), r_max(0.4, 0.3, 0.0);
  const Matrix3d I_B = Vector3d(0.6, 0.5, 0.2).asDiagonal();
  const double slope = 5.0 * M_PI / 180.0;
  // weights (and decay rates) per state / input group
  const Vector3d Q_p(8e2, 2e3, 3e4), Q_v(5e2, 5e3, 5e2), Q_th(750, 75, 1250), Q_w(8e2, 2e3, 3e4);
  const double g_p = 1.0, g_v = 0.9, g_th = 0.8, g_w = 0.8;
  const Vector3d R_F(0.01, 0.01, 0.1), R_m(0.1, 0.1, 0.1), R_c(1e5, 1e6, 0.0);
  const double g_F = 0.7, g_m = 0.5;

  // operating point: mid-stance on the right foot walking at 0.4 m/s on the slope z = tan(α) x
  const Vector3d c(0.0, -0.08, 0.0);
  const Vector3d p(0.01, -0.05, 0.56), v(0.42, -0.06, 0.01);
  const Vector3d theta(0.02, -0.03, 0.05), theta_dot(0.1, 0.15, -0.05);
  const Vector3d F_t(2.0, 8.0, 240.0), m_t(0.0, 0.8, -0.2);
  VectorXd x0(nx);
  x0 << p, v, theta, theta_dot, c;
  const Matrix3d R = math::rpyToRotation(theta);
  const Matrix3d I_W = R * I_B * R.transpose();
  const Matrix3d I_inv = I_W.inverse();
  const Vector3d a_g(0, 0, -g);
  const Vector3d r = c - p;

  // linearization at the operating point (eq. (discrete_dynamics_noStep)); with forward Euler
  // x⁺ = x + T_s f, so d = T_s f(x_t, u_t) − (A − 1) x_t − B u_t
  MatrixXd Jx = MatrixXd::Zero(nx, nx), Ju = MatrixXd::Zero(nx, nu);
  Jx.block<3, 3>(0, 3).setIdentity();
  Jx.block<3, 3>(6, 9).setIdentity();
  Jx.block<3, 3>(9, 0) = I_inv * skew(F_t);    // ∂/∂p of I⁻¹ (c − p) × F
  Jx.block<3, 3>(9, 12) = -I_inv * skew(F_t);  // ∂/∂c
  Ju.block<3, 3>(3, 0) = Matrix3d::Identity() / M;
  Ju.block<3, 3>(9, 0) = I_inv * skew(r);
  Ju.block<3, 3>(9, 3) = I_inv;
  VectorXd f(nx);
  f << v, F_t / M + a_g, theta_dot, I_inv * (r.cross(F_t) + m_t), Vector3d::Zero();
  const MatrixXd A = MatrixXd::Identity(nx, nx) + T_s * Jx;
  const MatrixXd B = T_s * Ju;
  VectorXd u_t(nu);
  u_t << F_t, m_t;
  const VectorXd d = T_s * f - (A - MatrixXd::Identity(nx, nx)) * x0 - B * u_t;
  const MatrixXd A_c = A.rightCols(3);  // effect of δc (the last three columns of A)

  // variable layout [u_0, x_1, …, u_{N−1}, x_N, δc_1, δc_2]
  const auto iu = [](int k) { return k * (nu + nx); };
  const auto ix = [](int k) { return (k - 1) * (nu + nx) + nu; };  // k = 1..N
  const int i_dc1 = N * (nu + nx), i_dc2 = i_dc1 + 3, n = i_dc2 + 3;

  // references: 0.4 m/s forward, nominal height, level torso; the next footstep from a
  // capture-point-like heuristic, then the one after
  const Vector3d v_cmd(0.4, 0.0, 0.0);
  const Vector3d c_ref1(0.20, 0.08, std::tan(slope) * 0.20),
      c_ref2(0.40, -0.08, std::tan(slope) * 0.40);
  const Vector3d foot_normal = math::rpyToRotation(Vector3d(0, -slope, 0)).col(2);
  const Matrix3d R_WF = math::rpyToRotation(Vector3d(0.0, -slope, 0.05));

  SparseQpProblem qp;
  VectorXd q = VectorXd::Zero(n);
  Triplets P, Aeq, G;
  std::vector<double> b, l, u;
  const auto weight = [&](int i, double w, double target) {
    P.add(i, i, w);
    q[i] -= w * target;
  };
  for (int k = 0; k < N; ++k) {
    // stage cost on u_k (decayed), toward the wrench pointing from the stance foot to the CoM
    const double t = (k + 1) * T_s;
    const Vector3d p_ref(p.x() + v_cmd.x() * t, p.y(),
                         0.56 + std::tan(slope) * (p.x() + v_cmd.x() * t));
    const Vector3d foot = k < k_touchdown ? c : c_ref1;
    const Vector3d F_ref = M * g * (p_ref - foot) / (p_ref - foot).z();
    for (int j = 0; j < 3; ++j) {
      weight(iu(k) + j, std::pow(g_F, k) * R_F[j], F_ref[j]);
      weight(iu(k) + 3 + j, std::pow(g_m, k) * R_m[j], 0.0);
    }
    // state cost on x_{k+1}
    const int kx = k + 1;
    for (int j = 0; j < 3; ++j) {
      weight(ix(kx) + j, std::pow(g_p, kx) * Q_p[j], p_ref[j]);
      weight(ix(kx) + 3 + j, std::pow(g_v, kx) * Q_v[j], v_cmd[j]);
      weight(ix(kx) + 6 + j, std::pow(g_th, kx) * Q_th[j], 0.0);
      weight(ix(kx) + 9 + j, std::pow(g_w, kx) * Q_w[j], 0.0);
    }
  }
  for (int j = 0; j < 3; ++j) {
    // ‖c^d − c − δc‖²_{R_c}
    weight(i_dc1 + j, R_c[j], c_ref1[j] - c[j]);
    weight(i_dc2 + j, R_c[j], c_ref2[j] - c_ref1[j]);
  }

  // dynamics (eq. (discrete_dynamics)): x_{k+1} − A x_k − B u_k − η_k A_c δc = d
  int row = 0;
  for (int k = 0; k < N; ++k) {
    Aeq.addBlock(row, ix(k + 1), MatrixXd::Identity(nx, nx));
    Aeq.addBlock(row, iu(k), -B);
    VectorXd rhs = d;
    if (k == 0) {
      rhs += A * x0;
    } else {
      Aeq.addBlock(row, ix(k), -A);
    }
    if (k == k_touchdown) Aeq.addBlock(row, i_dc1, -A_c);
    for (int i = 0; i < nx; ++i) b.push_back(rhs[i]);
    row += nx;
  }
  // m_x = 0 in the foot frame (line contact)
  for (int k = 0; k < N; ++k) {
    const Vector3d mx_row = R_WF.col(0);
    for (int j = 0; j < 3; ++j) Aeq.add(row, iu(k) + 3 + j, mx_row[j]);
    b.push_back(0.0);
    ++row;
  }
  // terrain plane (eq. (terrain_plane)): n·(c + δc_1) = n·c_plane, the plane through c
  for (int j = 0; j < 3; ++j) Aeq.add(row, i_dc1 + j, foot_normal[j]);
  b.push_back(foot_normal.dot(c) - foot_normal.dot(c));
  ++row;
  const int n_eq = row;

  // contact wrench cone per stage (eq. (CWC_constraint))
  const std::vector<ConeRow> cone = lineFootCone(mu, fz_max, l_toe, l_heel);
  row = 0;
  for (int k = 0; k < N; ++k) {
    for (const ConeRow& cr : cone) {
      const auto w = toWorld(cr.c, R_WF);
      for (int j = 0; j < nu; ++j) G.add(row, iu(k) + j, w[j]);
      l.push_back(cr.lower);
      u.push_back(cr.upper);
      ++row;
    }
  }
  // leg extension (eq. (leg_extension)): |c + δc_1 − p_k|_{x,y} ≤ r_max + (1 − η_k) M_b
  for (int k = 1; k <= N_le; ++k) {
    const double eta = (k == k_touchdown) ? 1.0 : 0.0;
    for (int j = 0; j < 2; ++j) {
      G.add(row, i_dc1 + j, 1.0);
      G.add(row, ix(k) + j, -1.0);
      const double bound = r_max[j] + (1.0 - eta) * M_b;
      l.push_back(-bound - c[j]);
      u.push_back(bound - c[j]);
      ++row;
    }
  }
  const int n_ineq = row;

  qp.P = P.build(n, n);
  qp.q = q;
  qp.A = Aeq.build(n_eq, n);
  qp.b = Eigen::Map<const VectorXd>(b.data(), n_eq);
  qp.G = G.build(n_ineq, n);
  qp.l = Eigen::Map<const VectorXd>(l.data(), n_ineq);
  qp.u = Eigen::Map<const VectorXd>(u.data(), n_ineq);
  // step size (eq. (step_size)) as bounds on δc_1, δc_2
  qp.x_lower = VectorXd::Constant(n, -kInf);
  qp.x_upper = VectorXd::Constant(n, kInf);
  for (int j = 0; j < 3; ++j) {
    qp.x_lower[i_dc1 + j] = qp.x_lower[i_dc2 + j] = -dc_max[j];
    qp.x_upper[i_dc1 + j] = qp.x_upper[i_dc2 + j] = dc_max[j];
  }
  return qp;
}

DenseQpProblem makeTscDoubleSupportQp() {
  using model::Foot;
  using model::ReferenceFrame;
  const model::RobotModel robot = model::loadRobotModel(model::defaultModelPath());
  model::RobotData data(robot);
  const int nv = robot.nv(), nj = robot.numJoints();
  const int i_qdd = 0, i_tau = nv, i_u = nv + nj, n = nv + nj + 12;

  // a double-support state of a walk: nominal posture, small seeded velocities
  VectorXd q = robot.nominalConfiguration();
  VectorXd v(nv);
  std::mt19937 rng(5);
  std::normal_distribution<double> gauss(0.0, 0.3);
  for (int i = 0; i < nv; ++i) v[i] = gauss(rng);
  v[0] = 0.4;  // walking forward
  model::computeAllTerms(robot, data, q, v);
  const MatrixXd H = data.H;
  const VectorXd C = data.nle;

  using Vector6dRef = Eigen::Matrix<double, 6, 1>;
  // contact Jacobians at the soles (world-aligned)
  Eigen::Matrix<double, 6, Eigen::Dynamic> J_r(6, nv), J_l(6, nv), J_base(6, nv);
  model::getFrameJacobian(robot, data, robot.footFrame(Foot::kRight), ReferenceFrame::kWorldAligned,
                          J_r);
  model::getFrameJacobian(robot, data, robot.footFrame(Foot::kLeft), ReferenceFrame::kWorldAligned,
                          J_l);
  model::getFrameJacobian(robot, data, robot.baseFrame(), ReferenceFrame::kWorldAligned, J_base);
  // line contact: the foot may roll about its own x axis, so each foot contributes 5 rows
  // (the sole-frame linear rows and the pitch and yaw angular rows), and m_x = 0 below
  const auto soleRows = [&](const Eigen::Matrix<double, 6, Eigen::Dynamic>& J,
                            const Vector6dRef& jdv, Foot foot, MatrixXd& rows, VectorXd& bias) {
    const Matrix3d R_WF = model::framePlacement(robot, data, robot.footFrame(foot)).rotation;
    MatrixXd local(6, nv);
    local.topRows(3) = R_WF.transpose() * J.topRows(3);
    local.bottomRows(3) = R_WF.transpose() * J.bottomRows(3);
    Eigen::Matrix<double, 6, 1> jdv_local;
    jdv_local << R_WF.transpose() * jdv.head<3>(), R_WF.transpose() * jdv.tail<3>();
    rows.resize(5, nv);
    rows << local.topRows(3), local.bottomRows(2);
    bias.resize(5);
    bias << jdv_local.head<3>(), jdv_local.tail<2>();
  };
  MatrixXd Jc_r5, Jc_l5;
  VectorXd b_r5, b_l5;
  soleRows(J_r,
           model::frameJdotQdot(robot, data, robot.footFrame(Foot::kRight),
                                ReferenceFrame::kWorldAligned),
           Foot::kRight, Jc_r5, b_r5);
  soleRows(J_l,
           model::frameJdotQdot(robot, data, robot.footFrame(Foot::kLeft),
                                ReferenceFrame::kWorldAligned),
           Foot::kLeft, Jc_l5, b_l5);
  MatrixXd J_c(12, nv);
  J_c << J_r, J_l;  // wrench rows: u = [F; m] of each foot at its sole, world axes
  const Eigen::Matrix<double, 6, 1> Jdv_base =
      model::frameJdotQdot(robot, data, robot.baseFrame(), ReferenceFrame::kWorldAligned);

  DenseQpProblem qp(QpDimensions{n, nv + 10 + 2, 22});
  // weighted least-squares tasks ½ w ‖J z − r‖² (the paper's ‖·‖²_W = ½ ·ᵀ W ·)
  const auto task = [&](const MatrixXd& J, const VectorXd& r, const VectorXd& w, int col) {
    qp.P.block(col, col, J.cols(), J.cols()) += J.transpose() * w.asDiagonal() * J;
    qp.q.segment(col, J.cols()) -= J.transpose() * w.asDiagonal() * r;
  };
  // torso pose (Table II K_P^t, K_D^t, Q_t = 1): commanded accel from a small pose error
  Eigen::Matrix<double, 6, 1> K_P, K_D, pose_error;
  K_P << 100, 100, 100, 10, 10, 20;
  K_D << 30, 30, 50, 50, 50, 50;
  pose_error << 0.01, -0.005, 0.004, 0.02, -0.03, 0.01;
  const VectorXd torso_vel = J_base * v;
  const VectorXd r_torso = K_P.cwiseProduct(pose_error) - K_D.cwiseProduct(torso_vel) - Jdv_base;
  task(J_base, r_torso, VectorXd::Constant(6, 1.0), i_qdd);
  // centroidal angular momentum: k̇ = −K_D^CM k_G (K_D^CM = 3, Q_CM = 0.3)
  const MatrixXd A_k = data.A_G.bottomRows(3);
  const VectorXd r_k = -3.0 * data.h_G.tail<3>() - data.dA_G_v.tail<3>();
  task(A_k, r_k, VectorXd::Constant(3, 0.3), i_qdd);
  // joint posture to the nominal configuration (K_P/D^q = 1 / 0.2, Q_q = 0.02)
  MatrixXd S = MatrixXd::Zero(nj, nv);
  S.rightCols(nj).setIdentity();
  const VectorXd r_q =
      1.0 * (robot.nominalConfiguration().tail(nj) - q.tail(nj)) - 0.2 * v.tail(nj);
  task(S, r_q, VectorXd::Constant(nj, 0.02), i_qdd);
  // q̈ regularization (Q_q̈ = 0.005), torque (R_τ = 1e-8), wrench tracking (R_u = 0.01)
  task(MatrixXd::Identity(nv, nv), VectorXd::Zero(nv), VectorXd::Constant(nv, 0.005), i_qdd);
  task(MatrixXd::Identity(nj, nj), VectorXd::Zero(nj), VectorXd::Constant(nj, 1e-8), i_tau);
  VectorXd u_ref = VectorXd::Zero(12);
  u_ref[2] = u_ref[8] = 0.5 * robot.totalMass() * 9.81;
  task(MatrixXd::Identity(12, 12), u_ref, VectorXd::Constant(12, 0.01), i_u);

  // H q̈ + C = S_aᵀ τ + J_cᵀ u  and  J_c q̈ + J̇_c v = 0 (the 5 line-contact rows per foot)
  qp.A.block(0, i_qdd, nv, nv) = H;
  qp.A.block(0, i_tau, nv, nj) = -S.transpose();
  qp.A.block(0, i_u, nv, 12) = -J_c.transpose();
  qp.b.head(nv) = -C;
  qp.A.block(nv, i_qdd, 5, nv) = Jc_r5;
  qp.b.segment(nv, 5) = -b_r5;
  qp.A.block(nv + 5, i_qdd, 5, nv) = Jc_l5;
  qp.b.segment(nv + 5, 5) = -b_l5;
  // line-foot cones and m_x = 0, in each sole frame
  const std::vector<ConeRow> cone =
      lineFootCone(0.5, 600.0, robot.lToe(Foot::kRight), robot.lHeel(Foot::kRight));
  for (int f = 0; f < 2; ++f) {
    const Matrix3d R_WF =
        model::framePlacement(robot, data, robot.footFrame(f == 0 ? Foot::kRight : Foot::kLeft))
            .rotation;
    qp.A.block(nv + 10 + f, i_u + 6 * f + 3, 1, 3) = R_WF.col(0).transpose();
    for (int k = 0; k < 11; ++k) {
      qp.G.block(11 * f + k, i_u + 6 * f, 1, 6) = toWorld(cone[k].c, R_WF);
      qp.l[11 * f + k] = cone[k].lower;
      qp.u[11 * f + k] = cone[k].upper;
    }
  }
  // |q̈| ≤ q̈_max = 200, |τ| ≤ τ_max (URDF effort limits)
  qp.x_lower.segment(i_qdd, nv).setConstant(-200.0);
  qp.x_upper.segment(i_qdd, nv).setConstant(200.0);
  qp.x_lower.segment(i_tau, nj) = -robot.jointEffortLimits();
  qp.x_upper.segment(i_tau, nj) = robot.jointEffortLimits();
  qp.P = 0.5 * (qp.P + qp.P.transpose()).eval();
  return qp;
}

}  // namespace stride::qp::bench
