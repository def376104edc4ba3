// Unit tests of the MPC formulation (the paper's Sec. III): linearization, line-foot CWC,
// references, the assembled QP and the returned plans.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "stride/math/rotation.hpp"
#include "stride/mpc/mpc.hpp"
#include "stride/qp/problem_file.hpp"
#include "stride/qp/solver.hpp"
#include "test_support.hpp"

namespace stride::mpc {
namespace {

using testing::midStanceInput;
using testing::standingInput;
using testing::testModel;

// The QP's relative tolerance (1e-6) times the scale of its rows (forces of a few hundred N).
constexpr double kViolationTolerance = 1e-6 * (1.0 + 300.0);

double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

// A random operating point away from the E(Θ) singularity.
void randomOperatingPoint(std::mt19937& rng, const MpcModel& model, StateVector& x,
                          ControlVector& u) {
  for (int i = 0; i < kNx; ++i) x(i) = uniform(rng, -0.5, 0.5);
  x(state::kPos + 2) = uniform(rng, 0.4, 0.8);
  x(state::kRpy + 1) = uniform(rng, -0.8, 0.8);
  x(state::kRpy + 2) = uniform(rng, -3.0, 3.0);
  for (int i = 0; i < kNu; ++i) u(i) = uniform(rng, -40.0, 40.0);
  u(control::kForce + 2) = uniform(rng, 0.0, 3.0 * model.mass * model.gravity);
}

TEST(SrbLinearization, JacobiansMatchCentralDifferencesOfTheNonlinearDynamics) {
  const MpcModel model = testModel();
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    StateVector x;
    ControlVector u;
    randomOperatingPoint(rng, model, x, u);
    StateMatrix dfdx;
    InputMatrix dfdu;
    srbJacobians(model, x, u, dfdx, dfdu);
    const double h = 1e-6;
    for (int j = 0; j < kNx; ++j) {
      StateVector xp = x, xm = x;
      xp(j) += h;
      xm(j) -= h;
      const StateVector fd = (srbDynamics(model, xp, u) - srbDynamics(model, xm, u)) / (2 * h);
      const double scale = 1.0 + fd.lpNorm<Eigen::Infinity>();
      EXPECT_LT((fd - dfdx.col(j)).lpNorm<Eigen::Infinity>(), 1e-6 * scale)
          << "trial " << trial << " column x(" << j << ")";
    }
    for (int j = 0; j < kNu; ++j) {
      ControlVector up = u, um = u;
      up(j) += h;
      um(j) -= h;
      const StateVector fd = (srbDynamics(model, x, up) - srbDynamics(model, x, um)) / (2 * h);
      const double scale = 1.0 + fd.lpNorm<Eigen::Infinity>();
      EXPECT_LT((fd - dfdu.col(j)).lpNorm<Eigen::Infinity>(), 1e-6 * scale)
          << "trial " << trial << " column u(" << j << ")";
    }
  }
}

TEST(SrbLinearization, FootColumnsOfRCrossFAreKept) {
  // a vertical force ahead of the CoM pitches the torso back: ∂Θ̈/∂c must not be zero
  const MpcModel model = testModel();
  MpcInput in = standingInput(model);
  LinearDynamics lin;
  linearizeDiscrete(model, in.x, in.u_applied, 0.04, lin);
  EXPECT_GT((lin.Ac().block<3, 3>(state::kRpyRate, 0).norm()), 1e-3);
  EXPECT_GT((lin.A.block<3, 3>(state::kRpyRate, state::kPos).norm()), 1e-3);
  EXPECT_TRUE((lin.Ac().block<3, 3>(state::kFoot, 0).isIdentity(1e-12)));
}

TEST(SrbLinearization, DiscreteModelIsExactToFirstOrderAtTheOperatingPoint) {
  const MpcModel model = testModel();
  std::mt19937 rng(11);
  const double T_s = 0.04;
  for (int trial = 0; trial < 20; ++trial) {
    StateVector x;
    ControlVector u;
    randomOperatingPoint(rng, model, x, u);
    LinearDynamics lin;
    linearizeDiscrete(model, x, u, T_s, lin);
    const StateVector euler = x + T_s * srbDynamics(model, x, u);
    EXPECT_LT((lin.A * x + lin.B * u + lin.d - euler).lpNorm<Eigen::Infinity>(), 1e-9);
  }
}

TEST(SrbLinearization, ZeroOrderHoldMatchesAFineIntegrationOfTheLinearizedModel) {
  const MpcModel model = testModel();
  std::mt19937 rng(23);
  const double T_s = 0.04;
  for (int trial = 0; trial < 10; ++trial) {
    StateVector x;
    ControlVector u;
    randomOperatingPoint(rng, model, x, u);
    StateMatrix J;
    InputMatrix Ju;
    srbJacobians(model, x, u, J, Ju);
    const StateVector e = srbDynamics(model, x, u) - J * x - Ju * u;
    // a different held control, integrated finely on ẋ = J x + J_u u + e
    ControlVector u_held = u;
    for (int i = 0; i < kNu; ++i) u_held(i) += uniform(rng, -20.0, 20.0);
    StateVector z = x;
    const int steps = 4000;
    for (int i = 0; i < steps; ++i) {
      const auto rate = [&](const StateVector& s) { return StateVector(J * s + Ju * u_held + e); };
      const double h = T_s / steps;
      const StateVector k1 = rate(z), k2 = rate(z + 0.5 * h * k1), k3 = rate(z + 0.5 * h * k2),
                        k4 = rate(z + h * k3);
      z += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    LinearDynamics zoh;
    linearizeZeroOrderHold(model, x, u, T_s, zoh);
    EXPECT_LT((zoh.A * x + zoh.B * u_held + zoh.d - z).lpNorm<Eigen::Infinity>(), 1e-8)
        << "trial " << trial;
  }
}

// The cone's rows themselves are tested in tests/common/math/test_line_foot_cone.cpp; here, that
// the rows the MPC puts on u_k act on the wrench in the yaw frame of the foot carrying it.
TEST(LineFootCone, WorldRowsActOnTheYawFrameWrench) {
  const math::LineFootCone cone =
      math::lineFootCone({.mu = 0.5, .l_t = 0.085, .l_h = 0.05, .F_z_max = 1000.0});
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const double yaw = uniform(rng, -3.0, 3.0);
    ControlVector uW;
    for (int i = 0; i < kNu; ++i) uW(i) = uniform(rng, -50, 50);
    math::LineFootConeRows A_world;
    math::rotateLineFootConeToWorld(cone, yaw, A_world);
    const Mat3 R = math::rpyToRotation(Vec3(0, 0, yaw));
    ControlVector uF;
    uF << R.transpose() * uW.head<3>(), R.transpose() * uW.tail<3>();
    EXPECT_LT((A_world * uW - cone.A * uF).lpNorm<Eigen::Infinity>(), 1e-9);
  }
}

TEST(GaitSchedule, TouchdownsAlternateFeetAndMapToNearestStage) {
  const GaitPhase gait{kRightFoot, 1.0, 0.0};
  const TouchdownSchedule s = scheduleTouchdowns(gait, 1.25, 0.38, 0.04, 14);
  ASSERT_EQ(s.count, 2);
  EXPECT_EQ(s.touchdowns[0].foot, kLeftFoot);
  EXPECT_EQ(s.touchdowns[1].foot, kRightFoot);
  EXPECT_NEAR(s.touchdowns[0].time, 1.38, 1e-12);
  EXPECT_EQ(s.touchdowns[0].stage, 3);   // 0.13 s / 0.04 s = 3.25
  EXPECT_EQ(s.touchdowns[1].stage, 13);  // 0.51 s / 0.04 s = 12.75
  const TouchdownSchedule mid = scheduleTouchdowns(gait, 1.19, 0.38, 0.04, 14);
  EXPECT_EQ(mid.count, 1);                // 0.57 s / 0.04 s rounds to stage 14, beyond N - 1
  EXPECT_EQ(mid.touchdowns[0].stage, 5);  // 0.19 s / 0.04 s = 4.75
  EXPECT_EQ(mid.touchdowns[1].stage, -1);
}

// With com_over_footholds (sensed terrain) the CoM height reference is h_c above the lower of the
// stance foot and the next foothold; without it h_c above the plane under the CoM reference.
TEST(Reference, TheCoMHeightFollowsTheLowerFootOnSensedTerrain) {
  const MpcModel model = testModel();
  const MpcSettings s;
  MpcInput in = midStanceInput(model);
  // an up-slope of 0.3 along x through the stance foot (at z = 0.02)
  in.x(state::kFoot + 2) = 0.02;
  in.terrain.normal = Vec3(-0.3, 0.0, 1.0).normalized();
  in.terrain.offset = in.terrain.normal.dot(Vec3(in.x.segment<3>(state::kFoot)));
  MpcReference plane_ref, feet_ref;
  buildReference(s, model, in, plane_ref);
  in.com_over_footholds = true;
  buildReference(s, model, in, feet_ref);
  const double h_c = plane_ref.h_c;
  ASSERT_GT(plane_ref.c_d[0].z(), 0.02) << "the foothold is up the slope";
  for (int k = 0; k <= s.N; ++k) {
    const Vec3 p = plane_ref.x_d[k].segment<3>(state::kPos);
    EXPECT_NEAR(p.z(), in.terrain.heightAt(p.x(), p.y()) + h_c, 1e-12) << k;
    EXPECT_NEAR(feet_ref.x_d[k](state::kPos + 2), 0.02 + h_c, 1e-12) << k;
  }
  // the footholds themselves stay on the plane
  EXPECT_NEAR(feet_ref.c_d[0].z(), plane_ref.c_d[0].z(), 1e-12);
}

// Checks a plan against the formulation's constraints directly (not through the QP matrices).
void expectPlanSatisfiesConstraints(const MpcSettings& s, const MpcModel& model, const MpcInput& in,
                                    const MpcWorkspace& ws, const MpcPlan& plan, double tol) {
  const LinearDynamics& lin = ws.linear;
  const MpcReference& ref = ws.reference;
  // dynamics, eq. (discrete_dynamics)
  Vec3 foot = in.x.segment<3>(state::kFoot);
  std::array<Vec3, 2> dc{Vec3::Zero(), Vec3::Zero()};
  for (int j = 0; j < plan.footstep_count; ++j) {
    dc[j] = plan.footsteps[j].position - foot;
    foot = plan.footsteps[j].position;
  }
  for (int k = 0; k < s.N; ++k) {
    StateVector next = lin.A * plan.x[k] + lin.B * plan.u[k] + lin.d;
    for (int j = 0; j < plan.footstep_count; ++j) {
      if (plan.footsteps[j].stage == k) next += lin.Ac() * dc[j];
    }
    EXPECT_LT((next - plan.x[k + 1]).lpNorm<Eigen::Infinity>(), tol) << "dynamics at k=" << k;
  }
  // CWC of each u_k in its foot's yaw frame, by heel/toe decomposition
  for (int k = 0; k < s.N; ++k) {
    const Mat3 R = math::rpyToRotation(Vec3(0, 0, ref.stage_foot_yaw[k]));
    ControlVector uF;
    uF << R.transpose() * plan.u[k].head<3>(), R.transpose() * plan.u[k].tail<3>();
    EXPECT_NEAR(uF(3), 0.0, tol) << "m_x at k=" << k;
    const math::HeelToeForces f = math::decomposeHeelToe(uF, model.l_t, model.l_h);
    EXPECT_GE(f.heel.z(), -tol) << k;
    EXPECT_GE(f.toe.z(), -tol) << k;
    EXPECT_LE(std::abs(f.heel.y()), s.mu * f.heel.z() + tol) << k;
    EXPECT_LE(std::abs(f.toe.y()), s.mu * f.toe.z() + tol) << k;
    EXPECT_LE(std::abs(uF(0)), s.mu * uF(2) + tol) << k;
    EXPECT_LE(uF(2), s.F_z_max + tol) << k;
  }
  // footsteps: step size, crossing guard, terrain plane, leg extension
  Vec3 from = in.x.segment<3>(state::kFoot);
  double from_yaw = in.gait.stance_yaw;
  for (int j = 0; j < plan.footstep_count; ++j) {
    const PlannedFootstep& fs = plan.footsteps[j];
    const Mat3 R = math::rpyToRotation(Vec3(0, 0, from_yaw));
    const Vec3 step = R.transpose() * (fs.position - from);
    EXPECT_LE(std::abs(step.x()), s.dc_max.x() + tol);
    EXPECT_LE(std::abs(step.y()), s.dc_max.y() + tol);
    const double side = fs.foot == kLeftFoot ? 1.0 : -1.0;
    EXPECT_GE(side * step.y(), s.w_min - tol) << "leg crossing at footstep " << j;
    EXPECT_NEAR(in.terrain.normal.dot(fs.position), in.terrain.offset, tol);
    if (fs.stage <= s.N_le) {
      const Mat3 Rl = math::rpyToRotation(Vec3(0, 0, fs.yaw));
      const Vec3 r = Rl.transpose() * (fs.position - plan.x[fs.stage].segment<3>(state::kPos));
      EXPECT_LE(std::abs(r.x()), s.r_max.x() + tol) << "leg extension at footstep " << j;
      EXPECT_LE(std::abs(r.y()), s.r_max.y() + tol) << "leg extension at footstep " << j;
    }
    from = fs.position;
    from_yaw = fs.yaw;
  }
}

TEST(Mpc, StandingStillCarriesTheWeightAndStepsInPlace) {
  const MpcModel model = testModel();
  const MpcSettings s;
  MpcWorkspace ws(s, model);
  MpcPlan plan;
  const MpcInput in = standingInput(model);
  ASSERT_EQ(runMpc(s, model, in, ws, plan), MpcStatus::kSolved) << qp::toString(plan.qp_status);
  const double weight = model.mass * model.gravity;
  EXPECT_NEAR(plan.u[0](control::kForce + 2), weight, 0.05 * weight);
  EXPECT_LT(plan.u[0].segment<2>(control::kForce).norm(), 0.05 * weight);
  EXPECT_LT(plan.u[0].segment<3>(control::kMoment).norm(), 1.0);
  ASSERT_GE(plan.footstep_count, 1);
  const Vec3 dc1 = plan.footsteps[0].position - in.x.segment<3>(state::kFoot);
  // no adaptation forward or up: the only step is the in-place step to the left foot's side
  EXPECT_NEAR(dc1.x(), 0.0, 0.02);
  EXPECT_NEAR(dc1.z(), 0.0, 1e-6);
  EXPECT_GE(dc1.y(), s.w_min - 1e-6);
  EXPECT_LE(dc1.y(), s.step_width + 0.02);
  EXPECT_FALSE(plan.degraded);
  EXPECT_LT(constraintViolation(ws, ws.solver.result().x), kViolationTolerance);
  expectPlanSatisfiesConstraints(s, model, in, ws, plan, 1e-5);
}

TEST(Mpc, EveryReturnedSolutionSatisfiesTheConstraints) {
  const MpcModel model = testModel();
  for (const FootholdReference policy :
       {FootholdReference::kCapturePoint, FootholdReference::kHlip}) {
    MpcSettings s;
    s.foothold_reference = policy;
    MpcWorkspace ws(s, model);
    MpcPlan plan;
    std::mt19937 rng(17);
    int solved = 0;
    for (int trial = 0; trial < 30; ++trial) {
      MpcInput in = midStanceInput(model);
      in.gait.stance_start = in.time - uniform(rng, 0.0, 0.37);
      in.gait.stance_foot = trial % 2;
      in.gait.stance_yaw = uniform(rng, -0.3, 0.3);
      in.x.segment<3>(state::kPos) +=
          Vec3(uniform(rng, -0.05, 0.05), uniform(rng, -0.05, 0.05), uniform(rng, -0.03, 0.03));
      in.x.segment<3>(state::kVel) += Vec3(uniform(rng, -0.3, 0.3), uniform(rng, -0.2, 0.2), 0.0);
      in.x.segment<3>(state::kRpy) +=
          Vec3(uniform(rng, -0.1, 0.1), uniform(rng, -0.2, 0.2), uniform(rng, -0.3, 0.3));
      in.x.segment<3>(state::kRpyRate) =
          Vec3(uniform(rng, -0.5, 0.5), uniform(rng, -0.5, 0.5), uniform(rng, -0.3, 0.3));
      in.command = {uniform(rng, -0.3, 0.5), uniform(rng, -0.2, 0.2), uniform(rng, -0.3, 0.3)};
      const double slope = uniform(rng, -0.2, 0.2);
      in.terrain.normal = Vec3(-std::sin(slope), 0.0, std::cos(slope));
      in.terrain.offset = in.terrain.normal.dot(in.x.segment<3>(state::kFoot));
      const MpcStatus st = runMpc(s, model, in, ws, plan);
      if (st != MpcStatus::kSolved) {
        ADD_FAILURE() << "trial " << trial << ": " << toString(st) << " / "
                      << qp::toString(plan.qp_status);
        continue;
      }
      ++solved;
      EXPECT_LT(constraintViolation(ws, ws.solver.result().x), kViolationTolerance)
          << "trial " << trial;
      expectPlanSatisfiesConstraints(s, model, in, ws, plan, 1e-5);
    }
    EXPECT_EQ(solved, 30);
  }
}

TEST(Mpc, SolverFailureReturnsThePreviousPlanShiftedAndDumpsTheQp) {
  const MpcModel model = testModel();
  MpcSettings s;
  const std::filesystem::path dir =
      std::filesystem::path(STRIDE_BINARY_DIR) / "test_output" / "mpc_failure_dump";
  std::filesystem::remove_all(dir);
  s.failure_dump_dir = dir.string();
  MpcWorkspace ws(s, model);
  MpcPlan plan;
  MpcInput in = midStanceInput(model);
  ASSERT_EQ(runMpc(s, model, in, ws, plan), MpcStatus::kSolved);
  const MpcPlan first = plan;
  // a terrain plane 1 m above the stance foot cannot be reached with |δc_z| ≤ 0.3 m: infeasible
  MpcInput bad = in;
  bad.time += 2 * s.T_s;
  bad.terrain = TerrainPlane::flat(1.0);
  EXPECT_EQ(runMpc(s, model, bad, ws, plan), MpcStatus::kShiftedPrevious);
  EXPECT_TRUE(plan.degraded);
  EXPECT_NE(plan.qp_status, qp::QpStatus::kSolved);
  EXPECT_NEAR(plan.start_time, first.start_time + 2 * s.T_s, 1e-12);
  EXPECT_TRUE(plan.u[0].isApprox(first.u[2]));
  EXPECT_TRUE(plan.x[0].isApprox(first.x[2]));
  ASSERT_FALSE(ws.last_dump.empty());
  ASSERT_TRUE(std::filesystem::exists(ws.last_dump));
  const qp::ProblemFile file = qp::readProblemFile(ws.last_dump);
  EXPECT_EQ(file.problem.dimensions().n, ws.layout.numVariables());
  EXPECT_EQ(ws.solver_failures, 1);
}

TEST(Mpc, SolverFailureWithoutAPreviousPlanHoldsTheControlAndDumpsAtMostMaxFailureDumps) {
  // docs/mpc.md "Failure": with no previous plan, a failed QP gives kHoldControl (u_t held on every
  // stage, x(t) on every knot, no footsteps, degraded), and only the first max_failure_dumps
  // failures are written
  const MpcModel model = testModel();
  MpcSettings s;
  s.max_failure_dumps = 2;
  const std::filesystem::path dir =
      std::filesystem::path(STRIDE_BINARY_DIR) / "test_output" / "mpc_failure_dump_limit";
  std::filesystem::remove_all(dir);
  s.failure_dump_dir = dir.string();
  MpcWorkspace ws(s, model);
  MpcPlan plan;
  MpcInput bad = midStanceInput(model);
  bad.terrain = TerrainPlane::flat(1.0);  // out of reach: infeasible (as above)
  for (int attempt = 1; attempt <= 4; ++attempt) {
    SCOPED_TRACE(attempt);
    bad.time += s.T_s;
    ASSERT_EQ(runMpc(s, model, bad, ws, plan), MpcStatus::kHoldControl);
    EXPECT_TRUE(plan.degraded);
    EXPECT_TRUE(plan.valid);
    EXPECT_NE(plan.qp_status, qp::QpStatus::kSolved);
    EXPECT_EQ(plan.footstep_count, 0);
    for (int k = 0; k < s.N; ++k) EXPECT_EQ(plan.u[static_cast<std::size_t>(k)], bad.u_applied);
    for (int k = 0; k <= s.N; ++k) EXPECT_EQ(plan.x[static_cast<std::size_t>(k)], bad.x);
    EXPECT_EQ(ws.solver_failures, attempt);
    EXPECT_EQ(ws.failure_dumps, std::min(attempt, 2));
    if (attempt == 1) {
      // the dump replays: the same solver (sparse interior point on the Riccati stage structure,
      // the MPC's settings; warm start is off) gives the recorded status, iterations and x
      const qp::ProblemFile file = qp::readProblemFile(ws.last_dump);
      ASSERT_TRUE(file.answer.has_value());
      EXPECT_EQ(file.answer->status, plan.qp_status);
      ASSERT_FALSE(s.warm_start);
      qp::QpSettings qs;
      qs.max_iterations = s.qp_max_iterations;
      qs.primal_tolerance = qs.dual_tolerance = qs.gap_tolerance = s.qp_tolerance;
      qs.check_convexity = false;
      qp::SparseQpSolver solver(file.problem, qs);
      if (s.qp_solver == QpSolverKind::kRiccati) {
        qp::StageStructure stages;
        stages.nx = kNx;
        stages.nu = kNu;
        stages.np = 3 * kMaxFootsteps;
        for (int k = 0; k < ws.layout.N; ++k) {
          stages.u_start.push_back(ws.layout.u(k));
          stages.x_start.push_back(ws.layout.x(k + 1));
        }
        stages.p_start = ws.layout.dc(0);
        ASSERT_EQ(solver.setStageStructure(stages), "");
      }
      (void)solver.solve(file.problem);
      const qp::QpResult& again = solver.result();
      EXPECT_EQ(again.status, file.answer->status)
          << qp::toString(again.status) << " vs " << qp::toString(file.answer->status);
      EXPECT_EQ(again.iterations, file.answer->iterations);
      ASSERT_EQ(again.x.size(), file.answer->x.size());
      EXPECT_LE((again.x - file.answer->x).lpNorm<Eigen::Infinity>(),
                1e-9 * (1.0 + file.answer->x.lpNorm<Eigen::Infinity>()));
    }
  }
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    files += entry.path().extension() == ".json" ? 1 : 0;
  EXPECT_EQ(files, 2) << dir;
}

TEST(Mpc, NonFiniteInputIsRejectedWithADegradedPlan) {
  const MpcModel model = testModel();
  const MpcSettings s;
  MpcWorkspace ws(s, model);
  MpcPlan plan;
  MpcInput in = midStanceInput(model);
  in.x(3) = std::nan("");
  EXPECT_EQ(runMpc(s, model, in, ws, plan), MpcStatus::kInvalidInput);
  EXPECT_TRUE(plan.degraded);
  EXPECT_TRUE(plan.u[0].allFinite());
}

TEST(MpcSettingsFile, DeployConfigHoldsTheTableIDefaults) {
  const MpcSettings file =
      loadMpcSettings(std::filesystem::path(STRIDE_SOURCE_DIR) / "deploy/config/mpc.yaml");
  const MpcSettings d;
  EXPECT_EQ(file.N, 14);
  EXPECT_EQ(file.N_le, 3);
  EXPECT_DOUBLE_EQ(file.T_s, 0.04);
  EXPECT_DOUBLE_EQ(file.T_st, 0.38);
  EXPECT_TRUE(file.Q_p.isApprox(d.Q_p));
  // the one departure (docs/mpc.md, "Where stride departs", 6): the pitch weights
  EXPECT_TRUE(d.Q_Theta.isApprox(Vec3(750, 75, 1250)));
  EXPECT_TRUE(d.Q_Theta_dot.isApprox(Vec3(8e2, 2e3, 3e4)));
  EXPECT_TRUE(file.Q_Theta.isApprox(Vec3(750, 750, 1250)));
  EXPECT_TRUE(file.Q_Theta_dot.isApprox(Vec3(8e2, 200, 3e4)));
  EXPECT_TRUE(file.Q_v.isApprox(d.Q_v));
  EXPECT_TRUE(file.R_F.isApprox(d.R_F));
  EXPECT_TRUE(file.R_m.isApprox(d.R_m));
  EXPECT_DOUBLE_EQ(file.gamma_m, 0.5);
  EXPECT_TRUE(file.R_c.isApprox(d.R_c));
  EXPECT_TRUE(file.dc_max.isApprox(Vec2(0.5, 0.4)));
  EXPECT_TRUE(file.r_max.isApprox(Vec2(0.4, 0.3)));
  // the full-robot settings (docs/mpc.md, "On the full robot"): the SRB observer off, the
  // controller's wrench estimate on, the controller's F_z^max; cold start (departure 3)
  EXPECT_DOUBLE_EQ(d.disturbance_gain, 0.3);
  EXPECT_DOUBLE_EQ(file.disturbance_gain, 0.0);
  EXPECT_TRUE(file.use_external_wrench_estimate);
  EXPECT_DOUBLE_EQ(file.F_z_max, 500.0);
  EXPECT_FALSE(file.warm_start);
}

TEST(MpcSettingsFile, BadValuesNameFileKeyAndValue) {
  const std::filesystem::path dir = std::filesystem::path(STRIDE_BINARY_DIR) / "test_output";
  std::filesystem::create_directories(dir);
  const auto expectError = [&](const std::string& text, const std::string& needle) {
    const std::filesystem::path p = dir / "mpc_bad.yaml";
    std::ofstream(p) << text;
    try {
      (void)loadMpcSettings(p);
      ADD_FAILURE() << "no error for: " << text;
    } catch (const MpcConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("mpc_bad.yaml"), std::string::npos) << what;
      EXPECT_NE(what.find(needle), std::string::npos) << what;
    }
  };
  expectError("T_s: -0.04\n", "T_s");
  expectError("N: fourteen\n", "fourteen");
  expectError("Q_p: [1, 2]\n", "Q_p");
  expectError("gamma_F: 1.5\n", "gamma_F");
  expectError("Tsample: 0.04\n", "Tsample");
  expectError("foothold_reference: raibert\n", "raibert");
  expectError("discretization: rk4\n", "rk4");
  expectError("disturbance_gain: 2\n", "disturbance_gain");
  expectError("warm_start: maybe\n", "maybe");
  expectError("qp_solver: qr\n", "qr");
  EXPECT_THROW((void)loadMpcSettings(dir / "does_not_exist.yaml"), MpcConfigError);
}

}  // namespace
}  // namespace stride::mpc
