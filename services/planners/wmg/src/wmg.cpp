#include "stride/wmg/wmg.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace stride::wmg {

using planners::LipKnot;
using planners::LipPlan;
using planners::LipState;
using planners::Mat2;
using planners::planarRotation;
using planners::VelocityCommand;

namespace {

constexpr double kUnusedFootholdWeight = 1.0;  // pulls a foothold no sample sees to the nominal

}  // namespace

void cartTable(double d, Eigen::Matrix3d& A, Eigen::Vector3d& B) {
  A << 1.0, d, 0.5 * d * d, 0.0, 1.0, d, 0.0, 0.0, 1.0;
  B << d * d * d / 6.0, 0.5 * d * d, d;
}

int sampleSchedule(const WmgSettings& s, double now, double stance_start,
                   std::array<double, kMaxSamples>& boundaries,
                   std::array<int, kMaxSamples>& stance_of_sample) {
  const double T_ss = (s.T_st - s.T_tr) / s.samples_per_step;
  int count = 0;
  for (int j = 0; count < s.N; ++j) {
    const double tau = stance_start + j * s.T_st;
    for (int m = s.T_tr > 0.0 ? 0 : 1; m <= s.samples_per_step && count < s.N; ++m) {
      const double g = m == s.samples_per_step ? tau + s.T_st : tau + s.T_tr + m * T_ss;
      if (g <= now + s.min_first_sample) continue;
      boundaries[static_cast<std::size_t>(count)] = g;
      stance_of_sample[static_cast<std::size_t>(count)] = j;
      ++count;
    }
  }
  return stance_of_sample[static_cast<std::size_t>(s.N - 1)];
}

WmgPlanner::WmgPlanner(const WmgSettings& settings, const planners::LipModel& model)
    : settings_(settings),
      model_(model),
      n_(2 * settings.N + 2 * kFootholds),
      m_(2 * settings.N + 2 * kFootholds),
      qp_(qp::QpDimensions{n_, 0, m_}),
      solver_(qp::QpDimensions{n_, 0, m_}) {
  validateWmgSettings(settings_);
  if (settings_.h > 0.0) model_.z0 = settings_.h;
  const int N = settings_.N;
  Zs_.setZero(N, 3);
  Zu_.setZero(N, N);
  Vs_.setZero(N, 3);
  Vu_.setZero(N, N);
  w_.setZero(N);
  x_.setZero(n_);
  qp::QpSettings& qs = solver_.settings();
  qs.max_iterations = settings_.qp_max_iterations;
  qs.primal_tolerance = qs.dual_tolerance = qs.gap_tolerance = settings_.qp_tolerance;
  qs.check_convexity = false;  // strictly convex by construction (γ > 0, every foothold weighted)
  // The active set keeps the nonzero pattern of P and G it has seen and grows it (allocating)
  // when a new entry appears; which foothold a sample stands on moves with time, so one solve on
  // a problem with every entry nonzero fixes the pattern here, and no cycle allocates.
  qp_.P.setConstant(1e-3);
  qp_.P.diagonal().array() += 1.0;
  qp_.q.setZero();
  qp_.G.setConstant(1e-3);
  qp_.l.setConstant(-1.0);
  qp_.u.setConstant(1.0);
  (void)solver_.solve(qp_);
}

Vec2 WmgPlanner::foothold(int j) const {
  if (j == 0) return f0_;
  const int N = settings_.N;
  return {x_(2 * N + j - 1), x_(2 * N + kFootholds + j - 1)};
}

Eigen::Vector3d WmgPlanner::axisState(int a, double tau) const {
  const int N = settings_.N;
  // the sample containing τ (extrapolating the first and last ones outside the horizon)
  int i = 0;
  while (i < N - 1 && tau >= t_[static_cast<std::size_t>(i + 1)]) ++i;
  Eigen::Vector3d s = s0_.col(a);
  Eigen::Matrix3d A;
  Eigen::Vector3d B;
  for (int k = 0; k < i; ++k) {
    cartTable(t_[static_cast<std::size_t>(k + 1)] - t_[static_cast<std::size_t>(k)], A, B);
    s = A * s + B * x_(a * N + k);
  }
  cartTable(tau - t_[static_cast<std::size_t>(i)], A, B);
  return A * s + B * x_(a * N + i);
}

Vec2 WmgPlanner::sampleCop(int i) const {
  const int N = settings_.N;
  Vec2 z;
  for (int a = 0; a < 2; ++a) {
    z(a) = Zs_.row(i).dot(s0_.col(a)) + Zu_.row(i).dot(x_.segment(a * N, N));
  }
  return z;
}

bool WmgPlanner::plan(const LipState& x, const VelocityCommand& cmd, LipPlan& out) {
  const auto t_begin = std::chrono::steady_clock::now();
  const WmgSettings& S = settings_;
  const int N = S.N;
  const double t = x.time, h = model_.z0, g = model_.gravity;
  const double T_ss = (S.T_st - S.T_tr) / S.samples_per_step;
  const auto U = [N](int a, int i) { return a * N + i; };
  const auto F = [N](int a, int j) { return 2 * N + a * kFootholds + j - 1; };

  // the horizon on the stance grid
  std::array<double, kMaxSamples> boundaries{};
  const int used = sampleSchedule(S, t, x.stance_start, boundaries, stance_);
  t_[0] = t;
  for (int i = 0; i < N; ++i) {
    t_[static_cast<std::size_t>(i + 1)] = boundaries[static_cast<std::size_t>(i)];
    w_(i) = (t_[static_cast<std::size_t>(i + 1)] - t_[static_cast<std::size_t>(i)]) / T_ss;
  }
  touchdown_[0] = x.stance_start;
  yaw_[0] = x.stance_yaw;
  for (int j = 1; j <= kFootholds; ++j) {
    touchdown_[static_cast<std::size_t>(j)] = x.stance_start + j * S.T_st;
    yaw_[static_cast<std::size_t>(j)] =
        x.heading + cmd.yaw_rate * (touchdown_[static_cast<std::size_t>(j)] - t);
  }
  const auto footOf = [&](int j) {
    return j % 2 == 0 ? x.stance_foot : planners::otherFoot(x.stance_foot);
  };
  f0_ = x.stance_position.head<2>();
  const Vec2 d(0.5 * (model_.l_t - model_.l_h), 0.0);  // centre of the line foot in {F}

  // ĉ_0: the measured CoM and velocity; c̈_0 keeps the CoP where the previous plan had it
  Vec2 z_prev = f0_ + planarRotation(yaw_[0]) * d;
  if (previous_.valid &&
      t <= previous_.start_time + (previous_.knot_count - 1) * previous_.knot_dt) {
    z_prev = previous_.copAt(t).head<2>();
  }
  (void)planners::distanceOutsideFoot(z_prev, f0_, yaw_[0], model_, S.cop_half_width, &z_prev);
  for (int a = 0; a < 2; ++a) {
    s0_(0, a) = x.com(a);
    s0_(1, a) = x.com_velocity(a);
    s0_(2, a) = g / h * (x.com(a) - z_prev(a));
  }

  // prediction rows: ĉ_i = Φ_i ĉ_0 + Γ_i U, z_i = [1, 0, −h/g] ĉ_i, ċ_i = [0, 1, 0] ĉ_i
  {
    Eigen::Matrix3d Phi = Eigen::Matrix3d::Identity(), A;
    Eigen::Vector3d B;
    Eigen::Matrix<double, 3, kMaxSamples> Gamma = Eigen::Matrix<double, 3, kMaxSamples>::Zero();
    const Eigen::RowVector3d cz(1.0, 0.0, -h / g), cv(0.0, 1.0, 0.0);
    for (int i = 0; i < N; ++i) {
      cartTable(t_[static_cast<std::size_t>(i + 1)] - t_[static_cast<std::size_t>(i)], A, B);
      Phi = (A * Phi).eval();
      Gamma.leftCols(N) = (A * Gamma.leftCols(N)).eval();
      Gamma.col(i) += B;
      Zs_.row(i) = cz * Phi;
      Vs_.row(i) = cv * Phi;
      Zu_.row(i) = cz * Gamma.leftCols(N);
      Vu_.row(i) = cv * Gamma.leftCols(N);
    }
  }

  // cost
  qp_.P.setZero();
  qp_.q.setZero();
  for (int i = 0; i < N; ++i) {
    const double wi = w_(i);
    const int sigma = stance_[static_cast<std::size_t>(i)];
    const Vec2 v_ref =
        planarRotation(x.heading + cmd.yaw_rate * (t_[static_cast<std::size_t>(i + 1)] - t)) *
        Vec2(cmd.vx, cmd.vy);
    const Vec2 centre = planarRotation(yaw_[static_cast<std::size_t>(sigma)]) * d;
    for (int a = 0; a < 2; ++a) {
      const auto vi = Vu_.row(i), zi = Zu_.row(i);
      auto Puu = qp_.P.block(U(a, 0), U(a, 0), N, N);
      auto qu = qp_.q.segment(U(a, 0), N);
      // α/2 ‖ċ_i − ċ_ref‖²
      Puu.noalias() += (S.alpha * wi) * vi.transpose() * vi;
      qu += (S.alpha * wi * (Vs_.row(i).dot(s0_.col(a)) - v_ref(a))) * vi.transpose();
      // β/2 ‖z_i − f_σ − R_σ d‖²
      const double e = Zs_.row(i).dot(s0_.col(a)) - centre(a) - (sigma == 0 ? f0_(a) : 0.0);
      Puu.noalias() += (S.beta * wi) * zi.transpose() * zi;
      qu += (S.beta * wi * e) * zi.transpose();
      if (sigma >= 1) {
        const int f = F(a, sigma);
        qp_.P.block(U(a, 0), f, N, 1) -= (S.beta * wi) * zi.transpose();
        qp_.P.block(f, U(a, 0), 1, N) -= (S.beta * wi) * zi;
        qp_.P(f, f) += S.beta * wi;
        qp_.q(f) -= S.beta * wi * e;
      }
      // γ/2 ‖u_i‖²
      qp_.P(U(a, i), U(a, i)) += S.gamma * wi;
    }
  }
  for (int j = used + 1; j <= kFootholds; ++j) {
    // no sample stands on this foothold: pull it to the nominal step from the previous one
    const double side = footOf(j) == planners::kLeftFoot ? 1.0 : -1.0;
    const Vec2 nominal = planarRotation(yaw_[static_cast<std::size_t>(j - 1)]) *
                         Vec2(cmd.vx * S.T_st, side * S.step_width);
    for (int a = 0; a < 2; ++a) {
      const int f = F(a, j);
      qp_.P(f, f) += kUnusedFootholdWeight;
      if (j == 1) {
        qp_.q(f) -= kUnusedFootholdWeight * (f0_(a) + nominal(a));
      } else {
        const int fp = F(a, j - 1);
        qp_.P(fp, fp) += kUnusedFootholdWeight;
        qp_.P(f, fp) -= kUnusedFootholdWeight;
        qp_.P(fp, f) -= kUnusedFootholdWeight;
        qp_.q(f) -= kUnusedFootholdWeight * nominal(a);
        qp_.q(fp) += kUnusedFootholdWeight * nominal(a);
      }
    }
  }

  // constraints
  qp_.G.setZero();
  for (int i = 0; i < N; ++i) {
    const int sigma = stance_[static_cast<std::size_t>(i)];
    const double c = std::cos(yaw_[static_cast<std::size_t>(sigma)]);
    const double s = std::sin(yaw_[static_cast<std::size_t>(sigma)]);
    const auto zi = Zu_.row(i);
    // z_i − f_σ without the variables: the free part of the CoP minus a known foot
    Vec2 k;
    for (int a = 0; a < 2; ++a) k(a) = Zs_.row(i).dot(s0_.col(a)) - (sigma == 0 ? f0_(a) : 0.0);
    const int along = 2 * i, across = 2 * i + 1;
    qp_.G.block(along, U(0, 0), 1, N) = c * zi;
    qp_.G.block(along, U(1, 0), 1, N) = s * zi;
    qp_.G.block(across, U(0, 0), 1, N) = -s * zi;
    qp_.G.block(across, U(1, 0), 1, N) = c * zi;
    if (sigma >= 1) {
      qp_.G(along, F(0, sigma)) = -c;
      qp_.G(along, F(1, sigma)) = -s;
      qp_.G(across, F(0, sigma)) = s;
      qp_.G(across, F(1, sigma)) = -c;
    }
    const double ka = c * k.x() + s * k.y(), kc = -s * k.x() + c * k.y();
    qp_.l(along) = -model_.l_h - ka;
    qp_.u(along) = model_.l_t - ka;
    qp_.l(across) = -S.cop_half_width - kc;
    qp_.u(across) = S.cop_half_width - kc;
  }
  for (int j = 1; j <= kFootholds; ++j) {
    const double c = std::cos(yaw_[static_cast<std::size_t>(j - 1)]);
    const double s = std::sin(yaw_[static_cast<std::size_t>(j - 1)]);
    const double side = footOf(j) == planners::kLeftFoot ? 1.0 : -1.0;
    const int along = 2 * N + 2 * (j - 1), across = along + 1;
    qp_.G(along, F(0, j)) = c;
    qp_.G(along, F(1, j)) = s;
    qp_.G(across, F(0, j)) = -side * s;
    qp_.G(across, F(1, j)) = side * c;
    double ka = 0.0, kc = 0.0;
    if (j == 1) {
      ka = c * f0_.x() + s * f0_.y();
      kc = side * (-s * f0_.x() + c * f0_.y());
    } else {
      qp_.G(along, F(0, j - 1)) = -c;
      qp_.G(along, F(1, j - 1)) = -s;
      qp_.G(across, F(0, j - 1)) = side * s;
      qp_.G(across, F(1, j - 1)) = -side * c;
    }
    qp_.l(along) = -S.dc_max.x() + ka;
    qp_.u(along) = S.dc_max.x() + ka;
    qp_.l(across) = S.w_min + kc;
    qp_.u(across) = S.dc_max.y() + kc;
  }

  const qp::QpStatus status = solver_.solve(qp_);
  const qp::QpResult& r = solver_.result();
  if (status != qp::QpStatus::kSolved) {
    if (previous_.valid &&
        t <= previous_.start_time + (previous_.knot_count - 1) * previous_.knot_dt) {
      out = previous_;
      out.degraded = true;
    } else {
      out.valid = false;
    }
    out.qp_status = status;
    out.iterations = r.iterations;
    return false;
  }
  x_ = r.x;

  // the plan: knots on the stance grid, the first two footholds
  const double dt = planners::knotSpacing(S.T_st);
  out.valid = true;
  out.observation_time = t;
  out.knot_dt = dt;
  out.start_time = planners::knotGridStart(t, x.stance_start, dt);
  out.knot_count = planners::kMaxKnots;
  const double z_ground = x.stance_position.z();
  for (int k = 0; k < planners::kMaxKnots; ++k) {
    const double tau = out.start_time + k * dt;
    const int j = std::clamp(static_cast<int>(std::floor((tau - x.stance_start) / S.T_st + 1e-9)),
                             0, kFootholds);
    const Eigen::Vector3d sx = axisState(0, tau), sy = axisState(1, tau);
    LipKnot& knot = out.knots[static_cast<std::size_t>(k)];
    const Vec2 f = foothold(j);
    knot.com = Vec3(sx(0), sy(0), z_ground + h);
    knot.com_velocity = Vec3(sx(1), sy(1), 0.0);
    knot.com_acceleration = Vec3(sx(2), sy(2), 0.0);
    knot.foot = Vec3(f.x(), f.y(), z_ground);
    // the cart-table's CoP, on this knot's foot (it differs only at a touchdown knot, where the
    // model's continuous CoP is still on the old foot)
    Vec2 cop(sx(0) - h / g * sx(2), sy(0) - h / g * sy(2));
    (void)planners::distanceOutsideFoot(cop, f, yaw_[static_cast<std::size_t>(j)], model_,
                                        S.cop_half_width, &cop);
    knot.cop = Vec3(cop.x(), cop.y(), z_ground);
    knot.stance_foot = footOf(j);
    knot.yaw = x.heading + cmd.yaw_rate * (tau - t);
    knot.yaw_rate = cmd.yaw_rate;
  }
  out.stance_foot = x.stance_foot;
  out.stance_start = x.stance_start;
  out.stance_end = x.stance_start + S.T_st;
  out.stance_position = x.stance_position;
  out.stance_yaw = x.stance_yaw;
  out.footstep_count = planners::kMaxPlanFootsteps;
  for (int j = 1; j <= planners::kMaxPlanFootsteps; ++j) {
    planners::LipFootstep& fs = out.footsteps[static_cast<std::size_t>(j - 1)];
    const Vec2 f = foothold(j);
    fs.foot = footOf(j);
    fs.position = Vec3(f.x(), f.y(), z_ground);
    fs.yaw = yaw_[static_cast<std::size_t>(j)];
    fs.touchdown_time = touchdown_[static_cast<std::size_t>(j)];
    fs.liftoff_time = touchdown_[static_cast<std::size_t>(j - 1)];
  }
  out.qp_status = status;
  out.iterations = r.iterations;
  out.objective = r.objective;
  out.primal_residual = r.primal_residual;
  out.dual_residual = r.dual_residual;
  out.degraded = false;
  out.solve_time_s = r.solve_time_s;
  out.total_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_begin).count();
  previous_ = out;
  return true;
}

}  // namespace stride::wmg
