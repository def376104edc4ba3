// Dynamics of the real 24-DoF model: each algorithm checked against another or against finite
// differences, on seeded random states.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "model_test_util.hpp"

namespace stride::model {
namespace {

using test::advance;
using test::humanoid;
using test::RandomStates;

constexpr int kSamples = 10;

// relative error, guarded for small references
double relErr(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / std::max(1.0, b.norm());
}

TEST(Dynamics, MassMatrixIsSymmetricPositiveDefinite) {
  const RobotModel& model = humanoid();
  RobotData data(model);
  RandomStates rs(11);
  for (int k = 0; k < kSamples; ++k) {
    const Eigen::MatrixXd H = crba(model, data, rs.configuration(model));
    EXPECT_LT((H - H.transpose()).norm(), 1e-12);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(H);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 1e-6);
    // the base block is the locked robot's spatial inertia: mass on the diagonal
    EXPECT_NEAR(H(0, 0), model.totalMass(), 1e-9);
    EXPECT_NEAR(H(2, 2), model.totalMass(), 1e-9);
  }
}

TEST(Dynamics, CrbaColumnsEqualRneaOfUnitAccelerations) {
  const RobotModel& model = humanoid();
  RobotData data(model);
  RandomStates rs(12);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.nv());
  for (int k = 0; k < 3; ++k) {
    const Eigen::VectorXd q = rs.configuration(model);
    const Eigen::MatrixXd H = crba(model, data, q);
    const Eigen::VectorXd g = computeGeneralizedGravity(model, data, q);
    for (int c = 0; c < model.nv(); ++c) {
      const Eigen::VectorXd column =
          rnea(model, data, q, zero, Eigen::VectorXd::Unit(model.nv(), c)) - g;
      EXPECT_LT((column - H.col(c)).norm(), 1e-10) << "column " << c;
    }
  }
}

TEST(Dynamics, RneaInvertsForwardDynamics) {
  // RNEA(q, v, H⁻¹(τ − C)) = τ
  const RobotModel& model = humanoid();
  RobotData data(model);
  RandomStates rs(13);
  for (int k = 0; k < kSamples; ++k) {
    const Eigen::VectorXd q = rs.configuration(model);
    const Eigen::VectorXd v = rs.vector(model.nv(), 2.0);
    const Eigen::VectorXd tau = rs.vector(model.nv(), 20.0);
    const Eigen::MatrixXd H = crba(model, data, q);
    const Eigen::VectorXd C = nonlinearEffects(model, data, q, v);
    const Eigen::VectorXd a = H.ldlt().solve(tau - C);
    EXPECT_LT(relErr(rnea(model, data, q, v, a), tau), 1e-10);
  }
}

TEST(Dynamics, PowerIdentityHdotMinusTwoC) {
  // vᵀ(Ḣ − 2C)v = 0 with C v = nle − g, Ḣ by central differences along q ⊕ v t
  const RobotModel& model = humanoid();
  RobotData data(model);
  RandomStates rs(14);
  const double eps = 1e-6;
  for (int k = 0; k < kSamples; ++k) {
    const Eigen::VectorXd q = rs.configuration(model);
    const Eigen::VectorXd v = rs.vector(model.nv(), 2.0);
    const Eigen::MatrixXd H_plus = crba(model, data, advance(model, q, v, eps));
    const Eigen::MatrixXd H_minus = crba(model, data, advance(model, q, v, -eps));
    const Eigen::MatrixXd Hdot = (H_plus - H_minus) / (2 * eps);
    const Eigen::VectorXd Cv =
        nonlinearEffects(model, data, q, v) - computeGeneralizedGravity(model, data, q);
    const double scale = v.dot(Cv);
    EXPECT_NEAR(v.dot(Hdot * v) - 2.0 * v.dot(Cv), 0.0, 1e-6 * std::max(1.0, std::abs(scale)))
        << "vᵀCv = " << scale;
  }
}

TEST(Dynamics, GravityTermIsMinusTheWeightOnTheBase) {
  // generalized gravity: base rows are the robot's weight as a body-frame wrench, g = −Jᵀ... via
  // the CoM: g = −J_comᵀ m a_g
  const RobotModel& model = humanoid();
  RobotData data(model);
  RandomStates rs(15);
  for (int k = 0; k < kSamples; ++k) {
    const Eigen::VectorXd q = rs.configuration(model);
    const Eigen::VectorXd g = computeGeneralizedGravity(model, data, q);
    const Eigen::VectorXd expected =
        -comJacobian(model, data, q).transpose() * (model.totalMass() * model.gravity());
    EXPECT_LT(relErr(g, expected), 1e-10);
  }
}

TEST(Dynamics, ExternalWrenchesEnterAsMinusJacobianTranspose) {
  const RobotModel& model = humanoid();
  RobotData data(model);
  RandomStates rs(16);
  Matrix6Xd J(6, model.nv());
  for (ReferenceFrame ref : {ReferenceFrame::kWorldAligned, ReferenceFrame::kLocal}) {
    const Eigen::VectorXd q = rs.configuration(model);
    const Eigen::VectorXd v = rs.vector(model.nv(), 1.0);
    const Eigen::VectorXd a = rs.vector(model.nv(), 1.0);
    const Eigen::VectorXd tau0 = rnea(model, data, q, v, a);
    std::vector<FrameWrench> wrenches;
    Eigen::VectorXd expected = tau0;
    for (int frame : {model.footFrame(Foot::kRight), model.toeFrame(Foot::kLeft),
                      model.frameIndex("right_hand"), model.baseFrame()}) {
      FrameWrench w;
      w.frame = frame;
      w.wrench = rs.vector(6, 50.0);
      w.reference = ref;
      wrenches.push_back(w);
      frameJacobian(model, data, q, frame, ref, J);
      expected -= J.transpose() * w.wrench;
    }
    EXPECT_LT(relErr(rnea(model, data, q, v, a, wrenches), expected), 1e-10);
  }
}

TEST(Dynamics, FreeFlightConservesMomentumAndEnergy) {
  // RKMK4 rollout of v̇ = H⁻¹(−C), zero joint torques, 0.4 s at 1 ms: the angular momentum about
  // the CoM is constant, the linear momentum grows by m a_g t, and T + V is constant.
  const RobotModel& model = humanoid();
  RobotData data(model);
  RandomStates rs(17);
  Eigen::VectorXd q = rs.configuration(model);
  Eigen::VectorXd v = rs.vector(model.nv(), 1.5);
  const double m = model.totalMass();
  const Vector3d a_g = model.gravity();
  auto accel = [&](const Eigen::VectorXd& qq, const Eigen::VectorXd& vv) -> Eigen::VectorXd {
    const Eigen::MatrixXd H = crba(model, data, qq);
    return H.ldlt().solve(-nonlinearEffects(model, data, qq, vv));
  };
  auto energy = [&](const Eigen::VectorXd& qq, const Eigen::VectorXd& vv) {
    const Eigen::MatrixXd H = crba(model, data, qq);
    return 0.5 * vv.dot(H * vv) - m * a_g.dot(centerOfMass(model, data, qq));
  };
  centroidalMomentumBias(model, data, q, v);
  const Vector6d h0 = data.h_G;
  const double E0 = energy(q, v);
  const double dt = 1e-3;
  const int steps = 400;
  // RKMK4 (Munthe-Kaas): the stages move q along ξ with q(t) = q ⊕ ξ(t), and
  // ξ̇ = dexp⁻¹(v) ≈ v + ½ [ξ, v] + 1/12 [ξ, [ξ, v]] on the base's se(3) (joints commute)
  auto dexpinv = [](const Eigen::VectorXd& xi, const Eigen::VectorXd& vel) {
    auto ad = [](const Vector6d& x, const Vector6d& y) {
      Vector6d out;
      out.head<3>() = x.tail<3>().cross(y.head<3>()) + x.head<3>().cross(y.tail<3>());
      out.tail<3>() = x.tail<3>().cross(y.tail<3>());
      return out;
    };
    Eigen::VectorXd u = vel;
    const Vector6d x = xi.head<6>();
    const Vector6d y = vel.head<6>();
    const Vector6d first = ad(x, y);
    u.head<6>() += 0.5 * first + ad(x, first) / 12.0;
    return u;
  };
  for (int s = 0; s < steps; ++s) {
    const Eigen::VectorXd u1 = v;
    const Eigen::VectorXd a1 = accel(q, v);
    const Eigen::VectorXd xi2 = 0.5 * dt * u1;
    const Eigen::VectorXd v2 = v + 0.5 * dt * a1;
    const Eigen::VectorXd u2 = dexpinv(xi2, v2);
    const Eigen::VectorXd a2 = accel(advance(model, q, xi2, 1.0), v2);
    const Eigen::VectorXd xi3 = 0.5 * dt * u2;
    const Eigen::VectorXd v3 = v + 0.5 * dt * a2;
    const Eigen::VectorXd u3 = dexpinv(xi3, v3);
    const Eigen::VectorXd a3 = accel(advance(model, q, xi3, 1.0), v3);
    const Eigen::VectorXd xi4 = dt * u3;
    const Eigen::VectorXd v4 = v + dt * a3;
    const Eigen::VectorXd u4 = dexpinv(xi4, v4);
    const Eigen::VectorXd a4 = accel(advance(model, q, xi4, 1.0), v4);
    q = advance(model, q, (u1 + 2 * u2 + 2 * u3 + u4) / 6.0, dt);
    v += dt / 6.0 * (a1 + 2 * a2 + 2 * a3 + a4);
  }
  centroidalMomentumBias(model, data, q, v);
  const double t = dt * steps;
  // RKMK4 at 1 ms keeps all three to ~1e-11 here; a first-order error in the integrator's
  // se(3) correction already shows as 1e-7..1e-5, so these bounds test the dynamics, not luck
  EXPECT_LT((data.h_G.tail<3>() - h0.tail<3>()).norm(), 1e-8 * std::max(1.0, h0.tail<3>().norm()))
      << "k_G drifted from " << h0.tail<3>().transpose() << " to "
      << data.h_G.tail<3>().transpose();
  EXPECT_LT((data.h_G.head<3>() - (h0.head<3>() + m * a_g * t)).norm(), 1e-8 * m);
  EXPECT_NEAR(energy(q, v), E0, 1e-8 * std::abs(E0));
}

TEST(Dynamics, CentroidalMomentumRateEqualsGravityInFreeFlight) {
  // ḣ_G = A_G v̇ + Ȧ_G v = [m a_g; 0] when only joint torques act
  const RobotModel& model = humanoid();
  RobotData data(model);
  RandomStates rs(18);
  for (int k = 0; k < kSamples; ++k) {
    const Eigen::VectorXd q = rs.configuration(model);
    const Eigen::VectorXd v = rs.vector(model.nv(), 2.0);
    Eigen::VectorXd tau = rs.vector(model.nv(), 20.0);
    tau.head<6>().setZero();
    const Eigen::MatrixXd H = crba(model, data, q);
    const Eigen::VectorXd a = H.ldlt().solve(tau - nonlinearEffects(model, data, q, v));
    centroidalMomentumBias(model, data, q, v);
    Vector6d expected;
    expected << model.totalMass() * model.gravity(), Vector3d::Zero();
    const Vector6d hdot = data.A_G * a + data.dA_G_v;
    EXPECT_LT((hdot - expected).norm(), 1e-9 * model.totalMass() * 9.81);
  }
}

TEST(Dynamics, ComputeAllTermsAgreesWithTheSeparateCalls) {
  const RobotModel& model = humanoid();
  RobotData all(model), one(model);
  RandomStates rs(19);
  const Eigen::VectorXd q = rs.configuration(model);
  const Eigen::VectorXd v = rs.vector(model.nv(), 2.0);
  computeAllTerms(model, all, q, v);
  EXPECT_LT((all.H - crba(model, one, q)).norm(), 1e-12);
  EXPECT_LT((all.nle - nonlinearEffects(model, one, q, v)).norm(), 1e-12);
  EXPECT_LT((all.dA_G_v - centroidalMomentumBias(model, one, q, v)).norm(), 1e-12);
  EXPECT_LT((all.A_G - one.A_G).norm(), 1e-12);
  EXPECT_LT((all.com - centerOfMass(model, one, q)).norm(), 1e-12);
  EXPECT_LT((all.J - computeJointJacobians(model, one, q)).norm(), 1e-12);
  const int toe = model.toeFrame(Foot::kLeft);
  EXPECT_LT((all.frame_placements[static_cast<std::size_t>(toe)].translation -
             framePlacement(model, one, toe).translation)
                .norm(),
            1e-12);
}

TEST(Dynamics, SizeMismatchThrowsNamingTheArgument) {
  const RobotModel& model = humanoid();
  RobotData data(model);
  const Eigen::VectorXd q_short = Eigen::VectorXd::Zero(24);
  try {
    crba(model, data, q_short);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("q has size 24, expected 25"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(framePlacement(model, data, model.numFrames()), std::out_of_range);
}

}  // namespace
}  // namespace stride::model
