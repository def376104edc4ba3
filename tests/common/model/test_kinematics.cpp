// Kinematics of the real model against finite differences along q ⊕ v t, on seeded random states.
#include <gtest/gtest.h>

#include "model_test_util.hpp"

namespace stride::model {
namespace {

using test::advance;
using test::humanoid;
using test::RandomStates;
using test::rotationLog;

constexpr double kEps = 1e-6;  // central differences: truncation ~ε², round-off ~1e-16/ε

// the frames every controller uses, plus one per limb end and the base
std::vector<int> checkedFrames(const RobotModel& model) {
  std::vector<int> frames;
  for (Foot f : {Foot::kRight, Foot::kLeft}) {
    frames.push_back(model.footFrame(f));
    frames.push_back(model.toeFrame(f));
    frames.push_back(model.heelFrame(f));
  }
  frames.push_back(model.frameIndex("right_hand"));
  frames.push_back(model.frameIndex("left_lower_arm"));
  frames.push_back(model.baseFrame());
  return frames;
}

// [ṗ_WF; ω] of a frame by central differences, in world (or frame) axes
Vector6d finiteDifferenceVelocity(const RobotModel& model, RobotData& data,
                                  const Eigen::VectorXd& q, const Eigen::VectorXd& v, int frame,
                                  ReferenceFrame ref) {
  forwardKinematics(model, data, advance(model, q, v, kEps));
  const Placement plus = framePlacement(model, data, frame);
  forwardKinematics(model, data, advance(model, q, v, -kEps));
  const Placement minus = framePlacement(model, data, frame);
  forwardKinematics(model, data, q);
  const Placement now = framePlacement(model, data, frame);
  Vector6d out;
  out.head<3>() = (plus.translation - minus.translation) / (2 * kEps);
  out.tail<3>() = rotationLog(plus.rotation * minus.rotation.transpose()) / (2 * kEps);
  if (ref == ReferenceFrame::kLocal) {
    out.head<3>() = now.rotation.transpose() * out.head<3>().eval();
    out.tail<3>() = now.rotation.transpose() * out.tail<3>().eval();
  }
  return out;
}

TEST(Kinematics, FrameJacobiansMatchFiniteDifferences) {
  const RobotModel& model = humanoid();
  RobotData data(model);
  RandomStates rs(21);
  Matrix6Xd J(6, model.nv());
  for (int k = 0; k < 4; ++k) {
    const Eigen::VectorXd q = rs.configuration(model);
    for (int frame : checkedFrames(model)) {
      for (ReferenceFrame ref : {ReferenceFrame::kWorldAligned, ReferenceFrame::kLocal}) {
        frameJacobian(model, data, q, frame, ref, J);
        // column by column: each dof's unit motion
        for (int c = 0; c < model.nv(); ++c) {
          const Eigen::VectorXd e = Eigen::VectorXd::Unit(model.nv(), c);
          const Vector6d fd = finiteDifferenceVelocity(model, data, q, e, frame, ref);
          EXPECT_LT((J.col(c) - fd).norm(), 1e-7)
              << model.frame(frame).name << " column " << c << " ref " << static_cast<int>(ref);
        }
      }
    }
  }
}

TEST(Kinematics, FrameVelocityIsJacobianTimesV) {
  const RobotModel& model = humanoid();
  RobotData data(model);
  RandomStates rs(22);
  Matrix6Xd J(6, model.nv());
  for (int k = 0; k < 5; ++k) {
    const Eigen::VectorXd q = rs.configuration(model);
    const Eigen::VectorXd v = rs.vector(model.nv(), 2.0);
    for (int frame : checkedFrames(model)) {
      for (ReferenceFrame ref : {ReferenceFrame::kWorldAligned, ReferenceFrame::kLocal}) {
        frameJacobian(model, data, q, frame, ref, J);
        forwardKinematics(model, data, q, v);
        EXPECT_LT((frameVelocity(model, data, frame, ref) - J * v).norm(), 1e-12);
        // the controller's path: one FK(q, v), then Jacobians from it
        Matrix6Xd J_from_fk(6, model.nv());
        computeJointJacobians(model, data);
        getFrameJacobian(model, data, frame, ref, J_from_fk);
        EXPECT_LT((J_from_fk - J).norm(), 1e-14);
      }
    }
  }
}

TEST(Kinematics, JdotVMatchesFiniteDifferencesOfJv) {
  // world-aligned: J̇v = d/dt (J(q(t)) v) at v̇ = 0 along q(t) = q ⊕ v t.
  // local: R_WFᵀ times the world-aligned one, i.e. d/dt(J_local v) + [ω_F × v_F; 0].
  const RobotModel& model = humanoid();
  RobotData data(model);
  RandomStates rs(23);
  Matrix6Xd J_plus(6, model.nv()), J_minus(6, model.nv()), J_local(6, model.nv());
  for (int k = 0; k < 5; ++k) {
    const Eigen::VectorXd q = rs.configuration(model);
    const Eigen::VectorXd v = rs.vector(model.nv(), 2.0);
    for (int frame : checkedFrames(model)) {
      for (ReferenceFrame ref : {ReferenceFrame::kWorldAligned, ReferenceFrame::kLocal}) {
        frameJacobian(model, data, advance(model, q, v, kEps), frame, ref, J_plus);
        frameJacobian(model, data, advance(model, q, v, -kEps), frame, ref, J_minus);
        Vector6d expected = (J_plus - J_minus) * v / (2 * kEps);
        forwardKinematics(model, data, q, v);
        if (ref == ReferenceFrame::kLocal) {
          const Vector6d vel = frameVelocity(model, data, frame, ReferenceFrame::kLocal);
          expected.head<3>() += vel.tail<3>().cross(vel.head<3>());
        }
        const Vector6d jdot_v = frameJdotQdot(model, data, frame, ref);
        EXPECT_LT((jdot_v - expected).norm(), 1e-6 * std::max(1.0, expected.norm()))
            << model.frame(frame).name << " ref " << static_cast<int>(ref) << "\n"
            << jdot_v.transpose() << "\n"
            << expected.transpose();
      }
    }
  }
}

TEST(Kinematics, ComJacobianMatchesFiniteDifferences) {
  const RobotModel& model = humanoid();
  RobotData data(model);
  RandomStates rs(24);
  for (int k = 0; k < 5; ++k) {
    const Eigen::VectorXd q = rs.configuration(model);
    const Matrix3Xd J_com = comJacobian(model, data, q);
    for (int c = 0; c < model.nv(); ++c) {
      const Eigen::VectorXd e = Eigen::VectorXd::Unit(model.nv(), c);
      const Vector3d plus = centerOfMass(model, data, advance(model, q, e, kEps));
      const Vector3d minus = centerOfMass(model, data, advance(model, q, e, -kEps));
      EXPECT_LT((J_com.col(c) - (plus - minus) / (2 * kEps)).norm(), 1e-8) << "column " << c;
    }
  }
}

TEST(Kinematics, CentroidalMomentumMatrixSumsTheBodiesMomenta) {
  // h_G = Σ_i [m_i ċ_i; R_i I_i R_iᵀ ω_i + (c_i − c) × m_i ċ_i], with each body's twist from
  // its own frame's velocity
  const RobotModel& model = humanoid();
  RobotData data(model);
  RandomStates rs(25);
  for (int k = 0; k < 5; ++k) {
    const Eigen::VectorXd q = rs.configuration(model);
    const Eigen::VectorXd v = rs.vector(model.nv(), 2.0);
    const Matrix6Xd A_G = centroidalMomentumMatrix(model, data, q);
    const Vector3d c = data.com;
    forwardKinematics(model, data, q, v);
    Vector6d h = Vector6d::Zero();
    for (int i = 0; i < model.numBodies(); ++i) {
      const Body& body = model.body(i);
      const int frame = model.frameIndex(body.name);
      const Placement X = framePlacement(model, data, frame);
      const Vector6d twist = frameVelocity(model, data, frame, ReferenceFrame::kWorldAligned);
      const Vector3d c_i = X.act(body.com);
      const Vector3d cdot_i = twist.head<3>() + twist.tail<3>().cross(c_i - X.translation);
      h.head<3>() += body.mass * cdot_i;
      h.tail<3>() += X.rotation * body.inertia * X.rotation.transpose() * twist.tail<3>() +
                     (c_i - c).cross(body.mass * cdot_i);
    }
    EXPECT_LT((A_G * v - h).norm(), 1e-10 * std::max(1.0, h.norm()));
    // the linear rows are m J_com
    EXPECT_LT((A_G.topRows<3>() - model.totalMass() * data.J_com).norm(), 1e-10);
  }
}

TEST(Kinematics, CentroidalBiasMatchesFiniteDifferencesOfAgV) {
  const RobotModel& model = humanoid();
  RobotData data(model);
  RandomStates rs(26);
  for (int k = 0; k < 5; ++k) {
    const Eigen::VectorXd q = rs.configuration(model);
    const Eigen::VectorXd v = rs.vector(model.nv(), 2.0);
    const Vector6d plus = centroidalMomentumMatrix(model, data, advance(model, q, v, kEps)) * v;
    const Vector6d minus = centroidalMomentumMatrix(model, data, advance(model, q, v, -kEps)) * v;
    const Vector6d expected = (plus - minus) / (2 * kEps);
    const Vector6d bias = centroidalMomentumBias(model, data, q, v);
    EXPECT_LT((bias - expected).norm(), 1e-6 * std::max(1.0, expected.norm()))
        << bias.transpose() << "\n"
        << expected.transpose();
    EXPECT_LT((data.h_G - data.A_G * v).norm(), 1e-12);
    EXPECT_LT((data.com_velocity - data.J_com * v).norm(), 1e-12);
  }
}

TEST(Kinematics, CompositeInertiaAboutComIsTheLockedRobotsInertia) {
  const RobotModel& model = humanoid();
  RobotData data(model);
  RandomStates rs(27);
  for (int k = 0; k < 5; ++k) {
    const Eigen::VectorXd q = rs.configuration(model);
    const Vector3d c = centerOfMass(model, data, q);
    Matrix3d expected = Matrix3d::Zero();
    for (int i = 0; i < model.numBodies(); ++i) {
      const Body& body = model.body(i);
      const Placement& X = data.body_placements[static_cast<std::size_t>(i)];
      const Vector3d d = X.act(body.com) - c;
      expected += X.rotation * body.inertia * X.rotation.transpose() +
                  body.mass * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose());
    }
    const Matrix3d I = compositeInertiaAboutCom(model, data, q);
    EXPECT_LT((I - expected).norm(), 1e-12);
    EXPECT_LT((I - I.transpose()).norm(), 1e-14);
    // the base's angular columns of A_G: a locked robot spinning with ω_B has k_G = I R_WB ω_B
    centroidalMomentumMatrix(model, data, q);
    const Matrix3d R_WB = data.body_placements[0].rotation;
    EXPECT_LT((data.A_G.block<3, 3>(3, 3) - I * R_WB).norm(), 1e-12);
  }
}

TEST(Kinematics, IntegrateAndDifferenceAreInverse) {
  const RobotModel& model = humanoid();
  RandomStates rs(28);
  for (int k = 0; k < 10; ++k) {
    const Eigen::VectorXd q = rs.configuration(model);
    const Eigen::VectorXd v = rs.vector(model.nv(), 1.0);
    Eigen::VectorXd q1(model.nq()), v_back(model.nv());
    integrate(model, q, v, q1);
    EXPECT_NEAR(q1.segment<4>(3).norm(), 1.0, 1e-14);
    difference(model, q, q1, v_back);
    EXPECT_LT((v_back - v).norm(), 1e-10);
  }
  // a pure base translation in body axes moves p by R_WB v_B
  Eigen::VectorXd q = rs.configuration(model);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(model.nv());
  v.head<3>() = Vector3d(0.1, -0.2, 0.3);
  Eigen::VectorXd q1(model.nq());
  integrate(model, q, v, q1);
  EXPECT_LT((q1.head<3>() - q.head<3>() - basePlacement(q).rotation * v.head<3>()).norm(), 1e-14);
}

}  // namespace
}  // namespace stride::model
