#include "stride/mpc/mpc.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "stride/math/rotation.hpp"
#include "stride/mpc/warm_start.hpp"
#include "stride/qp/problem_file.hpp"

namespace stride::mpc {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// weight that pins an unused δc_2 to zero, and a tiny regularization of a used δc
constexpr double kUnusedStepWeight = 1e3;
constexpr double kStepRegularization = 1e-6;

// structural nonzeros of A, B and A_c, wide enough for both discretizations (the rotational
// rows couple to everything through r × F and E(Θ)⁻¹ I_W(Θ)⁻¹)
bool isRotationalRow(int i) { return i >= state::kRpy && i < state::kRpyRate + 3; }
bool inPatternA(int i, int j) {
  if (i == j || isRotationalRow(i)) return true;
  return i < 3 && j == i + 3;  // ṗ = ṗ_c
}
bool inPatternB(int i, int j) {
  if (i < state::kRpy) return j < 3;  // p_c and ṗ_c respond to F only
  return isRotationalRow(i);
}
bool inPatternAc(int i, int j) {
  if (isRotationalRow(i)) return true;
  return i >= state::kFoot && j == i - state::kFoot;
}

double decay(double gamma, int k) { return std::pow(gamma, k); }

bool allFinite(const MpcInput& in) {
  return in.x.allFinite() && in.u_applied.allFinite() && std::isfinite(in.time) &&
         std::isfinite(in.gait.stance_start) && std::isfinite(in.gait.stance_yaw) &&
         std::isfinite(in.command.vx) && std::isfinite(in.command.vy) &&
         std::isfinite(in.command.yaw_rate) && in.terrain.normal.allFinite() &&
         std::isfinite(in.terrain.offset) && in.terrain.normal.z() > 1e-3;
}

// the stage of the touchdown j when it is in the horizon, else -1
int usedStage(const MpcReference& ref, int j) {
  return ref.schedule.touchdowns[static_cast<std::size_t>(j)].stage;
}

// η_k for touchdown j
bool eta(const MpcReference& ref, int j, int k) { return usedStage(ref, j) == k; }

void assemble(const MpcSettings& s, const MpcModel& model, const MpcInput& in, MpcWorkspace& ws,
              bool pattern_pass) {
  const QpLayout& L = ws.layout;
  const int N = L.N;
  const MpcReference& ref = ws.reference;
  const LinearDynamics& lin = ws.linear;
  qp::SparseQpProblem& qp = ws.qp;
  SparseFiller& P = ws.fill_P;
  SparseFiller& A = ws.fill_A;
  SparseFiller& G = ws.fill_G;
  if (pattern_pass) {
    P.beginPattern();
    A.beginPattern();
    G.beginPattern();
  } else {
    P.beginValues(qp.P);
    A.beginValues(qp.A);
    G.beginValues(qp.G);
  }
  const StateVector& x0 = in.x;
  const Vec3 c0 = x0.segment<3>(state::kFoot);
  for (int j = 0; j < kMaxFootsteps; ++j)
    ws.step_used[static_cast<std::size_t>(j)] = usedStage(ref, j) >= 0;

  // ---- cost: Σ γ^k ℓ_k, eq. (cost_function) and (convex_MPC), one γ per group of Table I
  qp.q.setZero();
  for (int k = 0; k < N; ++k) {
    const int iu = L.u(k);
    const ControlVector& ud = ref.u_d[static_cast<std::size_t>(k)];
    for (int i = 0; i < 3; ++i) {
      const double wF = s.R_F(i) * decay(s.gamma_F, k);
      const double wm = s.R_m(i) * decay(s.gamma_m, k);
      P.add(iu + i, iu + i, wF);
      P.add(iu + 3 + i, iu + 3 + i, wm);
      qp.q(iu + i) = -wF * ud(control::kForce + i);
      qp.q(iu + 3 + i) = -wm * ud(control::kMoment + i);
    }
  }
  for (int k = 1; k <= N; ++k) {
    const int ix = L.x(k);
    const StateVector& xd = ref.x_d[static_cast<std::size_t>(k)];
    for (int i = 0; i < 3; ++i) {
      const double w[4] = {s.Q_p(i) * decay(s.gamma_p, k), s.Q_v(i) * decay(s.gamma_v, k),
                           s.Q_Theta(i) * decay(s.gamma_Theta, k),
                           s.Q_Theta_dot(i) * decay(s.gamma_Theta_dot, k)};
      for (int g = 0; g < 4; ++g) {
        const int idx = 3 * g + i;
        P.add(ix + idx, ix + idx, w[g]);
        qp.q(ix + idx) = -w[g] * xd(idx);
      }
    }
    // ||c^d − c − δc||²_{R_c} of the touchdown whose new foot first shows in x_k (R_c in the
    // landing foot's yaw frame); c + δc is x_{k_j + 1}'s foot by eq. (discrete_dynamics)
    Mat3 W = Mat3::Zero();
    Vec3 c_d = Vec3::Zero();
    for (int j = 0; j < kMaxFootsteps; ++j) {
      if (usedStage(ref, j) >= 0 && usedStage(ref, j) + 1 == k) {
        const Mat3 Rz =
            math::rpyToRotation(Vec3(0, 0, ref.landing_yaw[static_cast<std::size_t>(j)]));
        W = Rz * s.R_c.asDiagonal() * Rz.transpose();
        c_d = ref.c_d[static_cast<std::size_t>(j)];
      }
    }
    const Vec3 Wc = W * c_d;
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) P.add(ix + state::kFoot + a, ix + state::kFoot + b, W(a, b));
      qp.q(ix + state::kFoot + a) = -Wc(a);
    }
  }
  for (int j = 0; j < kMaxFootsteps; ++j) {
    const double w =
        ws.step_used[static_cast<std::size_t>(j)] ? kStepRegularization : kUnusedStepWeight;
    for (int i = 0; i < 3; ++i) P.add(L.dc(j) + i, L.dc(j) + i, w);
  }

  // ---- equalities
  int row = 0;
  // eq. (discrete_dynamics): x_{k+1} − A x_k − B u_k − η_k A_c δc = d   (x_0 = x(t) moves right)
  const StateVector Ax0_d = lin.A * x0 + lin.d;
  for (int k = 0; k < N; ++k) {
    for (int i = 0; i < kNx; ++i) A.add(row + i, L.x(k + 1) + i, 1.0);
    if (k >= 1) {
      for (int i = 0; i < kNx; ++i)
        for (int jj = 0; jj < kNx; ++jj)
          if (inPatternA(i, jj)) A.add(row + i, L.x(k) + jj, -lin.A(i, jj));
    }
    for (int i = 0; i < kNx; ++i)
      for (int jj = 0; jj < kNu; ++jj)
        if (inPatternB(i, jj)) A.add(row + i, L.u(k) + jj, -lin.B(i, jj));
    for (int j = 0; j < kMaxFootsteps; ++j) {
      const bool active = eta(ref, j, k);
      for (int i = 0; i < kNx; ++i)
        for (int jj = 0; jj < 3; ++jj)
          if (inPatternAc(i, jj))
            A.add(row + i, L.dc(j) + jj, active ? -lin.A(i, state::kFoot + jj) : 0.0);
    }
    qp.b.segment<kNx>(row) = k == 0 ? Ax0_d : lin.d;
    row += kNx;
  }
  // m_x = 0 in the yaw frame of the foot carrying u_k: cos ψ m_x + sin ψ m_y = 0
  for (int k = 0; k < N; ++k) {
    const double yaw = ref.stage_foot_yaw[static_cast<std::size_t>(k)];
    A.add(row, L.u(k) + control::kMoment + 0, std::cos(yaw));
    A.add(row, L.u(k) + control::kMoment + 1, std::sin(yaw));
    qp.b(row) = 0.0;
    ++row;
  }
  // eq. (terrain_plane): A_P (c + δc_1) = b_P, A_P (c + δc_1 + δc_2) = b_P
  const Vec3& n = in.terrain.normal;
  const double b_rel = in.terrain.offset - n.dot(c0);
  for (int i = 0; i < 3; ++i) A.add(row, L.dc(0) + i, n(i));
  qp.b(row) = ws.step_used[0] ? b_rel : 0.0;
  ++row;
  for (int i = 0; i < 3; ++i) A.add(row, L.dc(0) + i, ws.step_used[1] ? n(i) : 0.0);
  for (int i = 0; i < 3; ++i) A.add(row, L.dc(1) + i, n(i));
  qp.b(row) = ws.step_used[1] ? b_rel : 0.0;
  ++row;

  // ---- inequalities
  row = 0;
  // line-foot CWC, eq. (CWC_constraint), in the yaw frame of the foot carrying u_k
  math::LineFootConeRows A_world;
  for (int k = 0; k < N; ++k) {
    math::rotateLineFootConeToWorld(ws.cone, ref.stage_foot_yaw[static_cast<std::size_t>(k)],
                                    A_world);
    for (int r = 0; r < math::kLineFootConeRows; ++r) {
      for (int c = 0; c < kNu; ++c) G.add(row + r, L.u(k) + c, A_world(r, c));
      qp.l(row + r) = -kInf;
      qp.u(row + r) = ws.cone.b(r);
    }
    row += math::kLineFootConeRows;
  }
  // eq. (step_size) in the yaw frame of the foot the step starts from, and the leg-crossing guard:
  // the landing foot ends on its own side of that foot by at least w_min
  for (int j = 0; j < kMaxFootsteps; ++j) {
    const double yaw =
        j == 0 ? math::unwrapNear(in.gait.stance_yaw, x0(state::kRpy + 2)) : ref.landing_yaw[0];
    const double cy = std::cos(yaw), sy = std::sin(yaw);
    const bool used = ws.step_used[static_cast<std::size_t>(j)];
    G.add(row, L.dc(j) + 0, cy);
    G.add(row, L.dc(j) + 1, sy);
    qp.l(row) = -s.dc_max.x();
    qp.u(row) = s.dc_max.x();
    ++row;
    G.add(row, L.dc(j) + 0, -sy);
    G.add(row, L.dc(j) + 1, cy);
    qp.l(row) = -s.dc_max.y();
    qp.u(row) = s.dc_max.y();
    ++row;
    G.add(row, L.dc(j) + 2, 1.0);
    qp.l(row) = -s.dc_max_z;
    qp.u(row) = s.dc_max_z;
    ++row;
    const int landing = ref.schedule.touchdowns[static_cast<std::size_t>(j)].foot;
    const double side = landing == kLeftFoot ? 1.0 : -1.0;
    G.add(row, L.dc(j) + 0, -side * sy);
    G.add(row, L.dc(j) + 1, side * cy);
    qp.l(row) = used ? s.w_min : -kInf;
    qp.u(row) = kInf;
    ++row;
  }
  // eq. (leg_extension), big-M form: |R_zᵀ (c_{k+1} − p_{c,k})|_{x/y} ≤ r_max + (1 − η_k) M_b for
  // k = 1..N_le, where c_{k+1} = c_k + η_k δc is the foot that carries u_k
  for (int k = 1; k <= L.N_le; ++k) {
    const double yaw = ref.stage_foot_yaw[static_cast<std::size_t>(k)];
    const Eigen::Matrix2d RzT =
        math::rpyToRotation(Vec3(0, 0, yaw)).topLeftCorner<2, 2>().transpose();
    const bool touchdown = eta(ref, 0, k) || eta(ref, 1, k);
    const Vec2 bound = s.r_max + Vec2::Constant(touchdown ? 0.0 : s.M_b);
    for (int a = 0; a < 2; ++a) {
      for (int b = 0; b < 2; ++b) {
        G.add(row + a, L.x(k + 1) + state::kFoot + b, RzT(a, b));
        G.add(row + a, L.x(k) + state::kPos + b, -RzT(a, b));
      }
      qp.l(row + a) = -bound(a);
      qp.u(row + a) = bound(a);
    }
    row += 2;
  }
  (void)model;
}

}  // namespace

std::string_view toString(MpcStatus status) {
  switch (status) {
    case MpcStatus::kSolved:
      return "solved";
    case MpcStatus::kShiftedPrevious:
      return "shifted_previous";
    case MpcStatus::kHoldControl:
      return "hold_control";
    case MpcStatus::kInvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

int MpcPlan::stageAt(double t) const {
  if (N <= 0) return 0;
  const int k = static_cast<int>(std::floor((t - start_time) / T_s + 1e-9));
  return std::clamp(k, 0, N - 1);
}

int MpcPlan::stageAt(double t, int stance_foot) const {
  const int k = stageAt(t);
  if (N <= 0 || stage_foot[static_cast<std::size_t>(k)] == stance_foot) return k;
  for (int d = 1; d < N; ++d) {
    if (k + d < N && stage_foot[static_cast<std::size_t>(k + d)] == stance_foot) return k + d;
    if (k - d >= 0 && stage_foot[static_cast<std::size_t>(k - d)] == stance_foot) return k - d;
  }
  return k;
}

void SparseFiller::finishPattern(Eigen::SparseMatrix<double>& matrix, int rows, int cols) {
  matrix.resize(rows, cols);
  matrix.setFromTriplets(triplets_.begin(), triplets_.end());
  matrix.makeCompressed();
  slots_.resize(triplets_.size());
  const int* outer = matrix.outerIndexPtr();
  const int* inner = matrix.innerIndexPtr();
  for (std::size_t t = 0; t < triplets_.size(); ++t) {
    const int col = triplets_[t].col();
    const int* begin = inner + outer[col];
    const int* end = inner + outer[col + 1];
    const int* it = std::lower_bound(begin, end, triplets_[t].row());
    slots_[t] = static_cast<int>(it - inner);
  }
  triplets_.clear();
  triplets_.shrink_to_fit();
  pattern_pass_ = false;
  cursor_ = slots_.size();
}

void SparseFiller::beginValues(Eigen::SparseMatrix<double>& matrix) {
  values_ = matrix.valuePtr();
  std::fill(values_, values_ + matrix.nonZeros(), 0.0);
  cursor_ = 0;
}

MpcWorkspace::MpcWorkspace(const MpcSettings& settings, const MpcModel& model) {
  validateMpcSettings(settings);
  layout.N = settings.N;
  layout.N_le = std::min(settings.N_le, settings.N - 1);
  cone = math::lineFootCone(
      {.mu = settings.mu, .l_t = model.l_t, .l_h = model.l_h, .F_z_max = settings.F_z_max});
  const qp::QpDimensions dims{layout.numVariables(), layout.numEqualities(),
                              layout.numInequalities()};
  qp = qp::SparseQpProblem(dims);
  // a representative input gives the pattern (values do not matter, only the call sequence)
  MpcInput probe;
  probe.x(state::kPos + 2) = model.com_height;
  probe.u_applied(control::kForce + 2) = model.mass * model.gravity;
  buildReference(settings, model, probe, reference);
  linearizeDiscrete(model, probe.x, probe.u_applied, settings.T_s, linear);
  assemble(settings, model, probe, *this, true);
  fill_P.finishPattern(qp.P, dims.n, dims.n);
  fill_A.finishPattern(qp.A, dims.n_eq, dims.n);
  fill_G.finishPattern(qp.G, dims.n_ineq, dims.n);
  qp.x_lower.resize(0);
  qp.x_upper.resize(0);
  qp::QpSettings qs;
  qs.max_iterations = settings.qp_max_iterations;
  qs.primal_tolerance = settings.qp_tolerance;
  qs.dual_tolerance = settings.qp_tolerance;
  qs.gap_tolerance = settings.qp_tolerance;
  qs.warm_start = settings.warm_start;
  qs.check_convexity = false;  // P is diagonal plus PSD 3x3 foot blocks by construction
  solver = qp::SparseQpSolver(qp, qs);
  if (settings.qp_solver == QpSolverKind::kRiccati) {
    // z = [u_0, x_1, u_1, x_2, …, u_{N−1}, x_N, δc_1, δc_2]: the δc are the parameters
    qp::StageStructure stages;
    stages.nx = kNx;
    stages.nu = kNu;
    stages.np = 3 * kMaxFootsteps;
    for (int k = 0; k < layout.N; ++k) {
      stages.u_start.push_back(layout.u(k));
      stages.x_start.push_back(layout.x(k + 1));
    }
    stages.p_start = layout.dc(0);
    if (const std::string error = solver.setStageStructure(stages); !error.empty()) {
      throw std::logic_error("MPC QP: the Riccati path does not fit its pattern: " + error);
    }
  }
  previous.valid = false;
  resizeWarmPoint(layout, warm.point);
}

void assembleMpcQp(const MpcSettings& settings, const MpcModel& model, const MpcInput& input,
                   MpcWorkspace& ws) {
  buildReference(settings, model, input, ws.reference);
  const ControlVector& u_t = input.u_applied;
  if (settings.discretization == Discretization::kZeroOrderHold) {
    linearizeZeroOrderHold(model, input.x, u_t, settings.T_s, ws.linear);
  } else {
    linearizeDiscrete(model, input.x, u_t, settings.T_s, ws.linear);
  }
  // the observer's unmodeled accelerations act over every stage
  ws.linear.d.segment<3>(state::kVel) += settings.T_s * ws.unmodeled_linear_accel;
  ws.linear.d.segment<3>(state::kRpyRate) += settings.T_s * ws.unmodeled_rpy_accel;
  // a known external wrench about the CoM: p̈ += F_ext / M, Θ̈ += E⁻¹ I_W⁻¹ τ_ext (eq. nonlin_dyn)
  if (input.external_force.squaredNorm() + input.external_torque.squaredNorm() > 0.0) {
    const Vec3 rpy = input.x.segment<3>(state::kRpy);
    const Mat3 R = math::rpyToRotation(rpy);
    const Mat3 I_W = R * model.inertia_B * R.transpose();
    ws.linear.d.segment<3>(state::kVel) += settings.T_s * input.external_force / model.mass;
    ws.linear.d.segment<3>(state::kRpyRate) +=
        settings.T_s * (math::worldOmegaToRpyRate(rpy) * I_W.ldlt().solve(input.external_torque));
  }
  assemble(settings, model, input, ws, false);
}

namespace {

// Integrates the gap between the measured rates and the previous plan's prediction of them
// (skipped across touchdowns, where the plan's stage boundary and the real touchdown differ).
void updateDisturbanceObserver(const MpcSettings& s, const MpcInput& in, MpcWorkspace& ws) {
  const MpcPlan& prev = ws.previous;
  if (s.disturbance_gain <= 0.0 || !prev.valid || prev.status != MpcStatus::kSolved) return;
  const double dt = in.time - prev.start_time;
  if (dt <= 1e-6 || dt > prev.T_s + 1e-9) return;
  if (prev.gait.stance_start != in.gait.stance_start) return;
  const double a = dt / prev.T_s;
  const StateVector predicted = (1.0 - a) * prev.x[0] + a * prev.x[1];
  const StateVector gap = in.x - predicted;
  ws.unmodeled_linear_accel += s.disturbance_gain * gap.segment<3>(state::kVel) / dt;
  ws.unmodeled_rpy_accel += s.disturbance_gain * gap.segment<3>(state::kRpyRate) / dt;
}

}  // namespace

double constraintViolation(const MpcWorkspace& ws, const Eigen::VectorXd& z) {
  const qp::SparseQpProblem& qp = ws.qp;
  double v = (qp.A * z - qp.b).lpNorm<Eigen::Infinity>();
  const Eigen::VectorXd Gz = qp.G * z;
  for (Eigen::Index i = 0; i < Gz.size(); ++i) {
    v = std::max(v, qp.l(i) - Gz(i));
    v = std::max(v, Gz(i) - qp.u(i));
  }
  return v;
}

namespace {

void fillCommon(const MpcSettings& s, const MpcInput& in, const MpcReference& ref, MpcPlan& plan) {
  plan.start_time = in.time;
  plan.T_s = s.T_s;
  plan.N = s.N;
  plan.gait = in.gait;
  plan.terrain = in.terrain;
  plan.stance_end = in.gait.stance_start + s.T_st;
  for (int k = 0; k < s.N; ++k)
    plan.stage_foot[static_cast<std::size_t>(k)] = ref.stage_foot[static_cast<std::size_t>(k)];
}

// the previous plan shifted to start at `now`, or a hold of u_t when there is none
MpcStatus fallback(const MpcSettings& s, const MpcInput& in, MpcWorkspace& ws, MpcPlan& plan,
                   MpcStatus failure_kind) {
  const MpcPlan& prev = ws.previous;
  if (prev.valid && prev.N == s.N) {
    const int shift =
        std::max(0, static_cast<int>(std::lround((in.time - prev.start_time) / prev.T_s)));
    MpcPlan shifted = prev;
    for (int k = 0; k <= s.N; ++k) {
      shifted.x[static_cast<std::size_t>(k)] =
          prev.x[static_cast<std::size_t>(std::min(k + shift, s.N))];
    }
    for (int k = 0; k < s.N; ++k) {
      const auto from = static_cast<std::size_t>(std::min(k + shift, s.N - 1));
      shifted.u[static_cast<std::size_t>(k)] = prev.u[from];
      shifted.stage_foot[static_cast<std::size_t>(k)] = prev.stage_foot[from];
    }
    shifted.start_time = prev.start_time + shift * prev.T_s;
    int kept = 0;
    for (int j = 0; j < prev.footstep_count; ++j) {
      if (prev.footsteps[static_cast<std::size_t>(j)].touchdown_time > in.time) {
        shifted.footsteps[static_cast<std::size_t>(kept)] =
            prev.footsteps[static_cast<std::size_t>(j)];
        shifted.footsteps[static_cast<std::size_t>(kept)].stage -= shift;
        ++kept;
      }
    }
    shifted.footstep_count = kept;
    plan = shifted;
    plan.status =
        failure_kind == MpcStatus::kInvalidInput ? failure_kind : MpcStatus::kShiftedPrevious;
  } else {
    fillCommon(s, in, ws.reference, plan);
    for (int k = 0; k <= s.N; ++k) plan.x[static_cast<std::size_t>(k)] = in.x;
    for (int k = 0; k < s.N; ++k) plan.u[static_cast<std::size_t>(k)] = in.u_applied;
    plan.footstep_count = 0;
    plan.status = failure_kind == MpcStatus::kInvalidInput ? failure_kind : MpcStatus::kHoldControl;
  }
  plan.degraded = true;
  plan.valid = true;
  return plan.status;
}

}  // namespace

MpcStatus runMpc(const MpcSettings& s, const MpcModel& model, const MpcInput& in, MpcWorkspace& ws,
                 MpcPlan& plan) {
  const auto t_begin = std::chrono::steady_clock::now();
  ++ws.iterations_run;
  if (!allFinite(in)) {
    const MpcStatus st = fallback(s, in, ws, plan, MpcStatus::kInvalidInput);
    plan.qp_status = qp::QpStatus::kInvalidInput;
    plan.iterations = 0;
    plan.solve_time_s = 0.0;
    ws.previous = plan;
    return st;
  }
  updateDisturbanceObserver(s, in, ws);
  assembleMpcQp(s, model, in, ws);
  const bool touchdown = ws.warm.valid && in.gait.stance_start != ws.warm.stance_start;
  // the warm start's policy (docs/mpc.md): from the previous answer moved onto this QP's stages,
  // except on the tick after a touchdown, where it stalls and the cold start needs 4 fewer
  // iterations (bench_mpc's BM_MpcWalkingSequenceWarm)
  const bool warm = s.warm_start && ws.warm.valid && !ws.warm.touchdown && in.time > ws.warm.time;
  ws.solver.settings().warm_start = warm;
  if (warm) {
    shiftPreviousSolution(ws.layout, ws.solver.result(), (in.time - ws.warm.time) / s.T_s,
                          touchdown, ws.warm.point);
    ws.solver.setWarmStart(ws.warm.point.x, ws.warm.point.y_eq, ws.warm.point.z_ineq);
  }
  const qp::QpStatus qs = ws.solver.solve(ws.qp);
  ws.warm.valid = qs == qp::QpStatus::kSolved;
  ws.warm.time = in.time;
  ws.warm.stance_start = in.gait.stance_start;
  ws.warm.touchdown = touchdown;
  const qp::QpResult& res = ws.solver.result();

  MpcStatus status = MpcStatus::kSolved;
  if (qs == qp::QpStatus::kSolved) {
    const QpLayout& L = ws.layout;
    const Eigen::VectorXd& z = res.x;
    fillCommon(s, in, ws.reference, plan);
    plan.x[0] = in.x;
    for (int k = 0; k < s.N; ++k) {
      plan.u[static_cast<std::size_t>(k)] = z.segment<kNu>(L.u(k));
      plan.x[static_cast<std::size_t>(k + 1)] = z.segment<kNx>(L.x(k + 1));
    }
    const Vec3 c0 = in.x.segment<3>(state::kFoot);
    Vec3 foot = c0;
    plan.footstep_count = 0;
    double liftoff = in.gait.stance_start;
    for (int j = 0; j < kMaxFootsteps; ++j) {
      const auto js = static_cast<std::size_t>(j);
      const ScheduledTouchdown& td = ws.reference.schedule.touchdowns[js];
      if (td.stage < 0) break;
      foot += z.segment<3>(L.dc(j));
      PlannedFootstep& f = plan.footsteps[js];
      f.foot = td.foot;
      f.position = foot;
      f.yaw = ws.reference.landing_yaw[js];
      f.touchdown_time = td.time;
      f.liftoff_time = liftoff;
      f.stage = td.stage;
      liftoff = td.time;
      ++plan.footstep_count;
    }
    plan.status = MpcStatus::kSolved;
    plan.degraded = false;
    plan.valid = true;
  } else {
    ++ws.solver_failures;
    status = fallback(s, in, ws, plan, MpcStatus::kShiftedPrevious);
    if (ws.failure_dumps < s.max_failure_dumps) {
      const std::filesystem::path dir = s.failure_dump_dir.empty()
                                            ? std::filesystem::temp_directory_path() / "stride-mpc"
                                            : std::filesystem::path(s.failure_dump_dir);
      try {
        std::filesystem::create_directories(dir);
        ws.last_dump = dir / ("mpc_failure_" + std::to_string(ws.solver_failures) + ".json");
        qp::writeProblemFile(ws.last_dump, ws.qp, &res, "mpc_failure");
        ++ws.failure_dumps;
      } catch (const std::exception&) {
        ws.last_dump.clear();  // a failed dump must not take the controller down
      }
    }
  }
  plan.qp_status = qs;
  plan.iterations = res.iterations;
  plan.solve_time_s = res.solve_time_s;
  plan.objective = res.objective;
  plan.primal_residual = res.primal_residual;
  plan.dual_residual = res.dual_residual;
  plan.total_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_begin).count();
  if (status == MpcStatus::kSolved) ws.previous = plan;
  return status;
}

}  // namespace stride::mpc
