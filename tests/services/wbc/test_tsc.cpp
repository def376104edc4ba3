// The TSC QP on the real model: its solution satisfies the floating-base dynamics (checked with
// RNEA, an algorithm independent of the CRBA matrix the QP uses), the contact constraints and the
// line-foot cone; the wrenches carry the weight; torques stay within the model's limits; single
// support is feasible; a failed QP falls back to the safe command, is counted and dumped.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdio>
#include <filesystem>

#include "perturbed_ticks.hpp"
#include "stride/qp/problem_file.hpp"
#include "stride/qp/solver.hpp"
#include "tsc_fixture.hpp"

namespace {

using namespace stride::wbc;
using stride::test_support::robotModel;
using stride::wbc::testing::comHeightAboveSoles;
using stride::wbc::testing::standingQ;
using stride::wbc::testing::testSettings;
using stride::wbc::testing::zeroV;
namespace model = stride::model;
namespace qp = stride::qp;

constexpr double kGravity = 9.81;

// Checks every constraint of eq. (TSC) on ws.solution with independent algorithms.
void expectPhysicallyConsistent(const TaskSpaceController& tsc, TscWorkspace& ws,
                                ContactState contact) {
  const model::RobotModel& m = robotModel();
  const TscSolution& sol = ws.solution;
  ASSERT_EQ(sol.status, TscStatus::kSolved);
  // dynamics via RNEA with the contact wrenches as external forces: base rows must vanish and
  // the joint rows must equal τ
  std::vector<model::FrameWrench> wrenches;
  for (int f = 0; f < 2; ++f) {
    if (!inStance(contact, f)) {
      EXPECT_EQ(sol.foot_wrench[f].norm(), 0.0) << "swing foot " << f << " carries a wrench";
      continue;
    }
    wrenches.push_back({m.footFrame(static_cast<model::Foot>(f)), sol.foot_wrench[f],
                        model::ReferenceFrame::kWorldAligned});
  }
  model::RobotData check(m);
  const Eigen::VectorXd& tau_id = model::rnea(m, check, ws.q, ws.v, sol.qdd, wrenches);
  EXPECT_LT(tau_id.head<6>().cwiseAbs().maxCoeff(), 1e-5) << tau_id.head<6>().transpose();
  EXPECT_LT((tau_id.tail(m.numJoints()) - sol.tau).cwiseAbs().maxCoeff(), 1e-5);
  // torque limits and the acceleration bound
  EXPECT_TRUE((sol.tau.cwiseAbs().array() <= m.jointEffortLimits().array() + 1e-9).all());
  EXPECT_LE(sol.qdd.cwiseAbs().maxCoeff(), tsc.settings().qdd_max + 1e-9);
  // contacts: J_F q̈ + J̇_F q̇ = 0, and the cone in the foot frame
  for (int f = 0; f < 2; ++f) {
    if (!inStance(contact, f)) continue;
    const Eigen::Matrix3d& R_WF = ws.X_WF[f].rotation;
    Eigen::Matrix<double, 6, 1> acc = ws.J_foot[f] * sol.qdd + ws.Jdot_v_foot[f];
    acc.tail<3>() = R_WF.transpose() * acc.tail<3>().eval();  // angular rows in foot axes
    if (tsc.settings().contact.roll_free) acc(3) = 0.0;       // a line foot may roll
    EXPECT_LT(acc.cwiseAbs().maxCoeff(), 1e-6)
        << "foot " << f << " accelerates: " << acc.transpose();
    const Eigen::Matrix3d R = ws.X_WF[f].rotation;
    Eigen::Matrix<double, 6, 1> u_F;
    u_F << R.transpose() * sol.foot_wrench[f].head<3>(),
        R.transpose() * sol.foot_wrench[f].tail<3>();
    EXPECT_NEAR(u_F(3), 0.0, 1e-6) << "roll moment on a line foot";
    EXPECT_LE((tsc.cone().A * u_F - tsc.cone().b).maxCoeff(), 1e-6) << u_F.transpose();
  }
  // Newton: Σ F = m (p̈_c − g)
  Eigen::Vector3d total_force = Eigen::Vector3d::Zero();
  for (const auto& u : sol.foot_wrench) total_force += u.head<3>();
  const Eigen::Vector3d com_acc =
      ws.data.J_com * sol.qdd + ws.data.dA_G_v.head<3>() / m.totalMass();
  EXPECT_LT((total_force - m.totalMass() * (com_acc - m.gravity())).norm(), 1e-4);
}

class TscTest : public ::testing::Test {
 protected:
  TscTest() : tsc(robotModel(), testSettings()), ws(robotModel(), tsc.settings()) {}
  TaskSpaceController tsc;
  TscWorkspace ws;
};

TEST_F(TscTest, StandingSolutionIsConsistentAndCarriesTheWeight) {
  ASSERT_TRUE(tsc.updateState(standingQ(), zeroV(), ws));
  const TscReference ref = tsc.standingReference(ws, comHeightAboveSoles(ws));
  ASSERT_EQ(tsc.solve(ref, ws), TscStatus::kSolved) << qp::toString(ws.solution.qp_status);
  expectPhysicallyConsistent(tsc, ws, ContactState::kDoubleSupport);
  // at rest on the nominal pose the robot should barely move: the wrenches sum to the weight
  const double weight = robotModel().totalMass() * kGravity;
  const double fz = ws.solution.foot_wrench[0](2) + ws.solution.foot_wrench[1](2);
  EXPECT_NEAR(fz, weight, 0.02 * weight);
  EXPECT_GT(ws.solution.foot_wrench[0](2), 0.3 * weight);
  EXPECT_GT(ws.solution.foot_wrench[1](2), 0.3 * weight);
  EXPECT_LT(ws.solution.qdd.head<6>().norm(), 1.0);
}

TEST(TscLoop, StandingWithLoopInconsistentVelocityStillSolves) {
  // with both feet held flat (6 contact rows each) the double-support loop has rank 11
  TscSettings settings = testSettings();
  settings.contact.roll_free = false;
  const TaskSpaceController tsc(robotModel(), settings);
  TscWorkspace ws(robotModel(), tsc.settings());
  // a measured q̇ in which the feet move (as from a slightly slipping plant): in the symmetric
  // stance J_c has rank 11, so J_c q̈ = −J̇ q̇ cannot hold exactly; the QP must still solve and meet
  // the contact rows in every direction J_c can act in
  Eigen::VectorXd v = zeroV();
  for (int i = 0; i < v.size(); ++i) v(i) = 0.05 * std::sin(1.7 * i);
  ASSERT_TRUE(tsc.updateState(standingQ(), v, ws));
  const TscReference ref = tsc.standingReference(ws, comHeightAboveSoles(ws));
  ASSERT_EQ(tsc.solve(ref, ws), TscStatus::kSolved) << qp::toString(ws.solution.qp_status);
  EXPECT_EQ(ws.contact_rank, 11);
  Eigen::MatrixXd Jc(12, robotModel().nv());
  Jc << ws.J_foot[0], ws.J_foot[1];
  Eigen::VectorXd rhs(12);
  rhs << -ws.Jdot_v_foot[0], -ws.Jdot_v_foot[1];
  const Eigen::VectorXd best = Jc.completeOrthogonalDecomposition().solve(rhs);
  const double least_squares_residual = (Jc * best - rhs).norm();
  EXPECT_GT(least_squares_residual, 1e-5);  // the state really is inconsistent
  EXPECT_LE((Jc * ws.solution.qdd - rhs).norm(), least_squares_residual + 1e-7);
  // dynamics still hold exactly
  std::vector<model::FrameWrench> wrenches;
  for (int f = 0; f < 2; ++f)
    wrenches.push_back({robotModel().footFrame(static_cast<model::Foot>(f)),
                        ws.solution.foot_wrench[f], model::ReferenceFrame::kWorldAligned});
  model::RobotData check(robotModel());
  const Eigen::VectorXd& tau_id =
      model::rnea(robotModel(), check, ws.q, ws.v, ws.solution.qdd, wrenches);
  EXPECT_LT(tau_id.head<6>().cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_LT((tau_id.tail(robotModel().numJoints()) - ws.solution.tau).cwiseAbs().maxCoeff(), 1e-5);
}

TEST_F(TscTest, SingleSupportIsFeasibleOnEitherFoot) {
  for (const ContactState contact : {ContactState::kRightStance, ContactState::kLeftStance}) {
    ASSERT_TRUE(tsc.updateState(standingQ(), zeroV(), ws));
    TscReference ref = tsc.standingReference(ws, comHeightAboveSoles(ws));
    ref.contact = contact;
    const int stance = contact == ContactState::kRightStance ? 0 : 1;
    const int swing = 1 - stance;
    // CoM over the stance foot, the weight on it, the swing foot lifted by 5 cm
    ref.com_position.head<2>() = ws.X_WF[stance].translation.head<2>();
    ref.foot_wrench[stance] = ref.foot_wrench[0] + ref.foot_wrench[1];
    ref.swing.position = ws.X_WF[swing].translation + Eigen::Vector3d(0, 0, 0.05);
    ref.swing.yaw = 0.0;
    ASSERT_EQ(tsc.solve(ref, ws), TscStatus::kSolved)
        << "stance " << stance << ": " << qp::toString(ws.solution.qp_status);
    EXPECT_EQ(ws.problem[0].q.size(), tsc.numVariables(contact));
    EXPECT_EQ(tsc.numVariables(contact), 48);
    expectPhysicallyConsistent(tsc, ws, contact);
    // the swing foot is commanded upwards
    const Eigen::Vector3d swing_acc =
        (ws.J_foot[swing] * ws.solution.qdd + ws.Jdot_v_foot[swing]).head<3>();
    EXPECT_GT(swing_acc.z(), 0.0);
  }
}

TEST(TscSolvers, ActiveSetAnswersTheControllerQpsAsTheInteriorPointDoes) {
  // the deployed active set and the interior point on the same ticks: standing, either single
  // support, from a moving state; the active set answers itself (no hand-over) and the two agree
  TscSettings active_settings = testSettings();
  active_settings.qp_solver = TscSettings::QpSolver::kActiveSet;
  TscSettings ipm_settings = active_settings;
  ipm_settings.qp_solver = TscSettings::QpSolver::kInteriorPoint;
  const TaskSpaceController active(robotModel(), active_settings);
  const TaskSpaceController ipm(robotModel(), ipm_settings);
  TscWorkspace wa(robotModel(), active.settings()), wi(robotModel(), ipm.settings());
  Eigen::VectorXd v = zeroV();
  for (int i = 0; i < v.size(); ++i) v(i) = 0.1 * std::sin(0.7 * i);
  for (const ContactState contact :
       {ContactState::kDoubleSupport, ContactState::kRightStance, ContactState::kLeftStance}) {
    ASSERT_TRUE(active.updateState(standingQ(), v, wa));
    ASSERT_TRUE(ipm.updateState(standingQ(), v, wi));
    TscReference ref = active.standingReference(wa, comHeightAboveSoles(wa));
    ref.contact = contact;
    const int sw = swingFoot(contact);
    if (sw >= 0) {
      ref.com_position.head<2>() = wa.X_WF[1 - sw].translation.head<2>();
      ref.foot_wrench[1 - sw] = ref.foot_wrench[0] + ref.foot_wrench[1];
      ref.swing.position = wa.X_WF[sw].translation + Eigen::Vector3d(0.03, 0, 0.05);
    }
    ASSERT_EQ(active.solve(ref, wa), TscStatus::kSolved);
    ASSERT_EQ(ipm.solve(ref, wi), TscStatus::kSolved);
    EXPECT_EQ(wa.solution.qp_algorithm, qp::QpAlgorithm::kActiveSet);
    EXPECT_EQ(wi.solution.qp_algorithm, qp::QpAlgorithm::kInteriorPoint);
    EXPECT_LT((wa.solution.tau - wi.solution.tau).cwiseAbs().maxCoeff(), 1e-3)
        << "contact " << static_cast<int>(contact);
    EXPECT_LT((wa.solution.qdd - wi.solution.qdd).cwiseAbs().maxCoeff(), 1e-3);
    // the exact answer is never worse than the interior point's
    EXPECT_LE(wa.solution.qp_objective,
              wi.solution.qp_objective + 1e-6 * (1.0 + std::abs(wi.solution.qp_objective)));
    expectPhysicallyConsistent(active, wa, contact);
  }
  EXPECT_EQ(wa.qp_fallbacks, 0u);
}

TEST(TscSolvers, ActiveSetAnswersAThousandPerturbedTicks) {
  // the perturbed sweep of perturbed_ticks.hpp, every contact state: the active set answers every
  // tick itself and agrees with the interior point. Cone and torque limits become active in many.
  TscSettings active_settings = testSettings();
  TscSettings ipm_settings = active_settings;
  ipm_settings.qp_solver = TscSettings::QpSolver::kInteriorPoint;
  const TaskSpaceController active(robotModel(), active_settings);
  const TaskSpaceController ipm(robotModel(), ipm_settings);
  TscWorkspace wa(robotModel(), active.settings()), wi(robotModel(), ipm.settings());
  const std::vector<stride::wbc::testing::PerturbedTick> ticks =
      stride::wbc::testing::perturbedTicks(active, wa, robotModel(), 1000);
  int compared = 0, with_active_limits = 0;
  double worst_tau = 0.0;
  for (int trial = 0; trial < static_cast<int>(ticks.size()); ++trial) {
    const stride::wbc::testing::PerturbedTick& t = ticks[static_cast<std::size_t>(trial)];
    ASSERT_TRUE(active.updateState(t.q, t.v, wa));
    ASSERT_TRUE(ipm.updateState(t.q, t.v, wi));
    const TscReference& ref = t.ref;
    const TscStatus sa = active.solve(ref, wa);
    const TscStatus si = ipm.solve(ref, wi);
    ASSERT_EQ(sa, TscStatus::kSolved)
        << "trial " << trial << ": " << qp::toString(wa.solution.qp_status);
    ASSERT_EQ(wa.solution.qp_algorithm, qp::QpAlgorithm::kActiveSet) << "trial " << trial;
    if (si != TscStatus::kSolved) continue;  // the interior point may hit its limits; not the point
    ++compared;
    with_active_limits += wa.solution.qp_active_constraints > 0;
    const double dtau = (wa.solution.tau - wi.solution.tau).cwiseAbs().maxCoeff();
    worst_tau = std::max(worst_tau, dtau);
    EXPECT_LT(dtau, 1e-2) << "trial " << trial;
    EXPECT_LE(wa.solution.qp_objective,
              wi.solution.qp_objective + 1e-6 * (1.0 + std::abs(wi.solution.qp_objective)))
        << "trial " << trial;
  }
  EXPECT_EQ(wa.qp_fallbacks, 0u);
  EXPECT_GE(compared, 990);
  EXPECT_GT(with_active_limits, 100);  // the sweep does reach the constraints
  std::printf("compared %d ticks, %d with active inequalities, worst |Δτ| = %.2e Nm\n", compared,
              with_active_limits, worst_tau);
}

TEST_F(TscTest, InfeasibleQpFallsBackCountsAndDumps) {
  TscSettings s = testSettings();
  // the feet can push with 1 N at most while the base may barely accelerate: no q̈ satisfies
  // the dynamics under gravity
  s.contact.F_z_max = 1.0;
  s.qdd_max = 1e-3;
  s.safety.qp_dump_dir =
      (std::filesystem::temp_directory_path() / "stride_wbc_test_dump_infeasible").string();
  std::filesystem::remove_all(s.safety.qp_dump_dir);
  std::filesystem::create_directories(s.safety.qp_dump_dir);
  TaskSpaceController bad(robotModel(), s);
  TscWorkspace w(robotModel(), bad.settings());
  ASSERT_TRUE(bad.updateState(standingQ(), zeroV(), w));
  const TscReference ref = bad.standingReference(w, comHeightAboveSoles(w));
  EXPECT_EQ(bad.solve(ref, w), TscStatus::kQpFailed);
  EXPECT_NE(w.solution.qp_status, qp::QpStatus::kSolved);
  EXPECT_EQ(w.qp_failures, 1u);
  // safe command: joint rows of the gravity term, plus damping
  model::RobotData check(robotModel());
  const Eigen::VectorXd g = model::computeGeneralizedGravity(robotModel(), check, standingQ());
  EXPECT_LT((w.solution.tau - g.tail(robotModel().numJoints())
                                  .cwiseMax(-robotModel().jointEffortLimits())
                                  .cwiseMin(robotModel().jointEffortLimits()))
                .norm(),
            1e-9);
  EXPECT_EQ(w.solution.joint_damping, s.safety.damping_kd);
  // the problem file is there and replayable
  ASSERT_FALSE(w.last_dump_path.empty());
  ASSERT_TRUE(std::filesystem::exists(w.last_dump_path));
  const qp::ProblemFile file = qp::readProblemFile(w.last_dump_path);
  EXPECT_EQ(file.problem.q.size(), tsc.numVariables(ContactState::kDoubleSupport));
  // replayed: the file, solved again by the controller's solver with the controller's settings
  // (tsc.cpp solverSettings), gives the recorded answer: same status and iterations, same x
  ASSERT_TRUE(file.answer.has_value());
  EXPECT_EQ(file.answer->status, w.solution.qp_status);
  const qp::DenseQpProblem replay = qp::toDense(file.problem);
  qp::QpSettings qs;
  qs.max_iterations = s.qp_max_iterations;
  qs.primal_tolerance = qs.dual_tolerance = qs.gap_tolerance = s.qp_tolerance;
  qs.check_convexity = false;
  qp::QpResult again;
  if (s.qp_solver == TscSettings::QpSolver::kActiveSet) {
    qp::ActiveSetQpSolver solver(replay.dimensions(), qs);
    (void)solver.solve(replay);
    again = solver.result();
  } else {
    qp::DenseQpSolver solver(replay.dimensions(), qs);
    (void)solver.solve(replay);
    again = solver.result();
  }
  EXPECT_EQ(again.status, file.answer->status)
      << qp::toString(again.status) << " vs " << qp::toString(file.answer->status);
  EXPECT_EQ(again.iterations, file.answer->iterations);
  ASSERT_EQ(again.x.size(), file.answer->x.size());
  EXPECT_LE((again.x - file.answer->x).lpNorm<Eigen::Infinity>(),
            1e-9 * (1.0 + file.answer->x.lpNorm<Eigen::Infinity>()));
  // a second failure is counted too
  EXPECT_EQ(bad.solve(ref, w), TscStatus::kQpFailed);
  EXPECT_EQ(w.qp_failures, 2u);
}

TEST_F(TscTest, NonFiniteStateIsRejected) {
  Eigen::VectorXd v = zeroV();
  v(7) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(tsc.updateState(standingQ(), v, ws));
  EXPECT_EQ(tsc.solve(TscReference{}, ws), TscStatus::kInvalidState);
  EXPECT_EQ(ws.solution.tau.norm(), 0.0);
  EXPECT_GT(ws.solution.joint_damping, 0.0);
  Eigen::VectorXd q = standingQ();
  q.segment<4>(3) *= 2.0;  // not a unit quaternion
  EXPECT_FALSE(tsc.updateState(q, zeroV(), ws));
  EXPECT_EQ(ws.invalid_states, 2u);
}

TEST_F(TscTest, ShoulderPitchFollowsOppositeHipPitch) {
  const model::RobotModel& m = robotModel();
  Eigen::VectorXd qa = standingQ().tail(m.numJoints());
  const int left_hip = m.jointIndex("left_hip_pitch"), right_hip = m.jointIndex("right_hip_pitch");
  qa(left_hip) += 0.3;
  qa(right_hip) -= 0.1;
  Eigen::Matrix<double, kNumJoints, 1> q_des;
  tsc.postureReference(qa, q_des);
  const double gain = tsc.settings().arm_swing_gain;
  const auto& nominal = tsc.settings().q_nominal;
  EXPECT_NEAR(q_des(m.jointIndex("right_shoulder_pitch")),
              nominal(m.jointIndex("right_shoulder_pitch")) + gain * 0.3, 1e-12);
  EXPECT_NEAR(q_des(m.jointIndex("left_shoulder_pitch")),
              nominal(m.jointIndex("left_shoulder_pitch")) - gain * 0.1, 1e-12);
  EXPECT_EQ(q_des(left_hip), nominal(left_hip));  // legs keep their nominal posture
}

TEST_F(TscTest, TorsoTaskPullsTowardsTheReference) {
  // CoM reference 2 cm ahead: the CoM must accelerate forwards
  ASSERT_TRUE(tsc.updateState(standingQ(), zeroV(), ws));
  TscReference ref = tsc.standingReference(ws, comHeightAboveSoles(ws));
  ref.com_position.x() = ws.data.com.x() + 0.02;
  ASSERT_EQ(tsc.solve(ref, ws), TscStatus::kSolved);
  const Eigen::Vector3d com_acc =
      ws.data.J_com * ws.solution.qdd + ws.data.dA_G_v.head<3>() / robotModel().totalMass();
  EXPECT_GT(com_acc.x(), 0.2);  // 2 m/s² commanded, shared with the other tasks
  expectPhysicallyConsistent(tsc, ws, ContactState::kDoubleSupport);
}

}  // namespace
