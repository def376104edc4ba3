// The plant's physics on the real URDF: state round trip, mass properties against common/model,
// free-flight energy and momentum, ODE's accelerations against H⁻¹(τ − C), a drop onto flat ground,
// joint-PD standing, torque clamping and bit-identical repetition.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <random>

#include "plant_test_util.hpp"
#include "stride/model/model.hpp"
#include "stride/plant/plant.hpp"
#include "stride/plant/scenario.hpp"
#include "stride/plant/scenario_run.hpp"

namespace stride::plant {
namespace {

using test_support::robotModel;

Terrain flatTerrain() { return Terrain(TerrainSpec{}); }

// A random configuration away from the joint limits, high above the ground.
Eigen::VectorXd randomConfiguration(std::mt19937& rng, double height = 5.0) {
  const model::RobotModel& robot = robotModel();
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd q = robot.neutralConfiguration();
  q.head<3>() << u(rng), u(rng), height;
  Eigen::Quaterniond quat(u(rng), u(rng), u(rng), u(rng));
  quat.normalize();
  q.segment<4>(3) << quat.w(), quat.x(), quat.y(), quat.z();
  for (int j = 0; j < robot.numJoints(); ++j) {
    const double lo = robot.jointLowerLimits()(j), hi = robot.jointUpperLimits()(j);
    const double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
    q(7 + j) = mid + 0.3 * half * u(rng);
  }
  return q;
}

Eigen::VectorXd randomVelocity(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd v(robotModel().nv());
  for (int i = 0; i < v.size(); ++i) v(i) = scale * u(rng);
  return v;
}

TEST(PlantState, ResetRoundTripsConfigurationAndVelocity) {
  // what the plant reports is what it was given: hinge angle signs and the base velocity frame
  const PlantModel pm(robotModel(), PlantSettings{});
  const Terrain terrain = flatTerrain();
  Plant plant(pm, terrain);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(rng);
    const Eigen::VectorXd v = randomVelocity(rng, 1.0);
    plant.reset(q, v);
    const Eigen::VectorXd dq = plant.state().q - q;
    // the quaternion may come back with the opposite sign
    const double sign = plant.state().q.segment<4>(3).dot(q.segment<4>(3)) < 0 ? -1.0 : 1.0;
    EXPECT_LT(dq.head<3>().norm(), 1e-12);
    EXPECT_LT((sign * plant.state().q.segment<4>(3) - q.segment<4>(3)).norm(), 1e-12);
    EXPECT_LT(dq.tail(18).norm(), 1e-9);
    EXPECT_LT((plant.state().v - v).norm(), 1e-9);
  }
}

TEST(PlantState, NominalStandingRestsOnTheGround) {
  const PlantModel pm(robotModel(), PlantSettings{});
  const Terrain terrain = flatTerrain();
  Plant plant(pm, terrain);
  const Eigen::VectorXd q = plant.nominalStandingConfiguration();
  model::RobotData data(robotModel());
  model::forwardKinematics(robotModel(), data, q);
  model::updateFramePlacements(robotModel(), data);
  for (int f = 0; f < 2; ++f)
    for (int frame :
         {robotModel().toeFrame(model::Foot(f)), robotModel().heelFrame(model::Foot(f))})
      EXPECT_NEAR(data.frame_placements[static_cast<size_t>(frame)].translation.z(),
                  -pm.settings().contact.surface_layer, 1e-9);
}

TEST(PlantMassProperties, BodiesMatchTheModelLibrary) {
  // each ODE body carries the model's mass, CoM and inertia; so do the totals (CoM, composite
  // inertia)
  const model::RobotModel& robot = robotModel();
  const PlantModel pm(robot, PlantSettings{});
  const Terrain terrain = flatTerrain();
  Plant plant(pm, terrain);
  std::mt19937 rng(5);
  const Eigen::VectorXd q = randomConfiguration(rng);
  plant.reset(q, Eigen::VectorXd::Zero(robot.nv()));
  model::RobotData data(robot);
  model::forwardKinematics(robot, data, q);
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  for (int i = 0; i < robot.numBodies(); ++i) {
    const model::Body& b = robot.body(i);
    const model::Placement& X = data.body_placements[static_cast<size_t>(i)];
    EXPECT_NEAR(plant.bodyMass(i), b.mass, 1e-12) << b.name;
    EXPECT_LT((plant.bodyComWorld(i) - X.act(b.com)).norm(), 1e-9) << b.name;
    const Eigen::Matrix3d I_W = X.rotation * b.inertia * X.rotation.transpose();
    EXPECT_LT((plant.bodyInertiaWorld(i) - I_W).norm(), 1e-9 * (1.0 + I_W.norm())) << b.name;
    mass += plant.bodyMass(i);
    com += plant.bodyMass(i) * plant.bodyComWorld(i);
  }
  com /= mass;
  EXPECT_NEAR(mass, robot.totalMass(), 1e-9);
  EXPECT_LT((com - model::centerOfMass(robot, data, q)).norm(), 1e-9);
  Eigen::Matrix3d I_c = Eigen::Matrix3d::Zero();
  for (int i = 0; i < robot.numBodies(); ++i) {
    const Eigen::Vector3d r = plant.bodyComWorld(i) - com;
    I_c += plant.bodyInertiaWorld(i) +
           plant.bodyMass(i) * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  }
  const Eigen::Matrix3d I_model = model::compositeInertiaAboutCom(robot, data, q);
  EXPECT_LT((I_c - I_model).norm(), 1e-9 * I_model.norm());
}

// Free flight, zero torques, no contact, no damping. Gravity only moves the centre of mass along a
// parabola, so the kinetic energy of the motion relative to the CoM, the angular momentum about the
// CoM and the horizontal momentum are conserved, and the vertical momentum falls at m g. (The total
// energy ½mv² + mgz is not a fair measure at h = 1 ms: semi-implicit Euler drifts by m g² h t / 2
// in free fall, 1.2 J/s here, whatever the robot does.) ODE keeps the relative kinetic energy to
// ~1e-5 of itself over 0.6 s; the bound is 1e-4. The joints must stay off their limit stops, which
// are inelastic (a stop takes ~5 % of the energy), so the test asserts that too.
struct BodyMotion {
  double relative_kinetic{0.0};
  Eigen::Vector3d momentum{Eigen::Vector3d::Zero()};
  Eigen::Vector3d angular_momentum{Eigen::Vector3d::Zero()};  // about the CoM
};

BodyMotion bodyMotion(const Plant& plant) {
  const int nb = plant.model().robot().numBodies();
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero(), p = Eigen::Vector3d::Zero();
  for (int i = 0; i < nb; ++i) {
    mass += plant.bodyMass(i);
    com += plant.bodyMass(i) * plant.bodyComWorld(i);
    p += plant.bodyMass(i) * plant.bodyLinearVelocity(i);
  }
  com /= mass;
  const Eigen::Vector3d v_com = p / mass;
  BodyMotion m;
  m.momentum = p;
  for (int i = 0; i < nb; ++i) {
    const Eigen::Vector3d dv = plant.bodyLinearVelocity(i) - v_com;
    const Eigen::Vector3d w = plant.bodyAngularVelocity(i);
    const Eigen::Matrix3d I = plant.bodyInertiaWorld(i);
    m.relative_kinetic += 0.5 * plant.bodyMass(i) * dv.squaredNorm() + 0.5 * w.dot(I * w);
    m.angular_momentum += plant.bodyMass(i) * (plant.bodyComWorld(i) - com).cross(dv) + I * w;
  }
  return m;
}

TEST(PlantFreeFlight, ConservesEnergyAndMomentum) {
  const model::RobotModel& robot = robotModel();
  const PlantModel pm(robot, PlantSettings{});
  const Terrain terrain = flatTerrain();
  Plant plant(pm, terrain);
  std::mt19937 rng(3);
  plant.reset(randomConfiguration(rng, 20.0), randomVelocity(rng, 0.5));
  const BodyMotion m0 = bodyMotion(plant);
  ASSERT_GT(m0.relative_kinetic, 0.1);
  const PlantCommand zero = plant.makeCommand();
  double worst_energy = 0.0, worst_angular = 0.0, worst_lateral = 0.0, worst_vertical = 0.0;
  for (int k = 0; k < 600; ++k) {
    const PlantState& s = plant.step(zero);
    ASSERT_FALSE(s.feet[0].in_contact || s.feet[1].in_contact || s.other_body_contact);
    for (int j = 0; j < robot.numJoints(); ++j) {
      ASSERT_GT(s.q(7 + j), robot.jointLowerLimits()(j) + 0.02) << robot.jointNames()[j];
      ASSERT_LT(s.q(7 + j), robot.jointUpperLimits()(j) - 0.02) << robot.jointNames()[j];
    }
    const BodyMotion m = bodyMotion(plant);
    worst_energy = std::max(worst_energy, std::abs(m.relative_kinetic - m0.relative_kinetic));
    worst_angular = std::max(worst_angular, (m.angular_momentum - m0.angular_momentum).norm());
    worst_lateral = std::max(worst_lateral, (m.momentum - m0.momentum).head<2>().norm());
    worst_vertical =
        std::max(worst_vertical,
                 std::abs(m.momentum.z() - (m0.momentum.z() - robot.totalMass() * 9.81 * s.time)));
  }
  EXPECT_LT(worst_energy, 1e-4 * m0.relative_kinetic) << "energy drift " << worst_energy << " J";
  EXPECT_LT(worst_angular, 1e-3 * m0.angular_momentum.norm() + 1e-6);
  EXPECT_LT(worst_lateral, 1e-9);
  EXPECT_LT(worst_vertical, 1e-9);
}

TEST(PlantFreeFlight, AScenarioPushActsAboutTheWholeBodyCentreOfMass) {
  // docs/plant.md: a scenario's wrench is about the whole-body CoM p_G; ODE takes it at the torso
  // body's CoM p_T, so ScenarioRun adds (p_G - p_T) x F. In free flight (3 m up, at rest) the
  // paper's push (-50 N, 20 N m) for 0.2 s changes the momentum by F t and the angular momentum
  // about the CoM by tau t = 4 N m s exactly; without the moment the torso's 0.14 m above p_G
  // would add about -1.4 N m s.
  const model::RobotModel& robot = robotModel();
  Scenario sc = loadScenario(std::string(STRIDE_SOURCE_DIR) + "/deploy/scenarios/push_paper.yaml");
  sc.name = "free_flight_push";
  sc.duration = 0.2;
  sc.log.enabled = false;
  sc.initial_pose.height_above_ground = 3.0;
  sc.disturbances = {
      DisturbanceEvent{0.0, 0.2, Eigen::Vector3d(-50, 0, 0), Eigen::Vector3d(0, 20, 0)}};
  const PlantModel pm(robot, sc.physics);
  ScenarioRun run(sc, pm);
  const BodyMotion m0 = bodyMotion(run.plant());
  const PlantCommand zero = run.plant().makeCommand();
  int ticks = 0;
  while (!run.finished()) {
    const PlantState& s = run.step(zero);
    ASSERT_FALSE(s.feet[0].in_contact || s.feet[1].in_contact || s.other_body_contact);
    ++ticks;
  }
  ASSERT_EQ(ticks, 200);
  const BodyMotion m = bodyMotion(run.plant());
  const Eigen::Vector3d dk = m.angular_momentum - m0.angular_momentum;
  const Eigen::Vector3d dp = m.momentum - m0.momentum;
  std::printf("free-flight push: dk_G = (%.4f, %.4f, %.4f) N m s, dp_x = %.4f N s\n", dk.x(),
              dk.y(), dk.z(), dp.x());
  EXPECT_NEAR(dp.x(), -50.0 * 0.2, 0.01 * 10.0);
  EXPECT_LT((dk - Eigen::Vector3d(0, 20.0 * 0.2, 0)).norm(), 0.05 * 4.0);
}

// The cross-check of issue 3: random torques in free flight; ODE (maximal coordinates, constraint
// forces from its LCP) against common/model (reduced coordinates, v̇ = H⁻¹(τ − C)).
// ODE's acceleration is the finite difference (v_{k+1} − v_k)/h after one warm-up step (ODE keeps
// J v = 0 at the previous pose, so its first step misses the J̇ v term). The semi-implicit Euler
// step makes the difference O(h); at h = 0.1 ms we require 0.5 % of ‖v̇‖∞ on every component with
// the exact solver (it achieves 0.16 %), 5 % with the default 40 quickstep sweeps (2.6 %: projected
// Gauss-Seidel leaves residual constraint error).
void crossCheck(StepMethod method, double tolerance, int iterations) {
  const model::RobotModel& robot = robotModel();
  PlantSettings settings;
  settings.dt = 1e-4;
  settings.step_method = method;
  settings.quickstep_iterations = iterations;
  const PlantModel pm(robot, settings);
  const Terrain terrain = flatTerrain();
  Plant plant(pm, terrain);
  model::RobotData data(robot);
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  for (int trial = 0; trial < 8; ++trial) {
    plant.reset(randomConfiguration(rng), randomVelocity(rng, 1.0));
    PlantCommand cmd = plant.makeCommand();
    for (int j = 0; j < robot.numJoints(); ++j) cmd.torque(j) = 2.0 * u(rng);
    plant.step(cmd);  // warm-up
    const Eigen::VectorXd q1 = plant.state().q, v1 = plant.state().v;
    plant.step(cmd);
    const Eigen::VectorXd a_ode = (plant.state().v - v1) / settings.dt;
    Eigen::VectorXd tau = Eigen::VectorXd::Zero(robot.nv());
    tau.tail(robot.numJoints()) = cmd.torque;
    model::crba(robot, data, q1);
    model::nonlinearEffects(robot, data, q1, v1);
    const Eigen::VectorXd a_model = data.H.ldlt().solve(tau - data.nle);
    const double scale = a_model.cwiseAbs().maxCoeff();
    const double err = (a_ode - a_model).cwiseAbs().maxCoeff() / scale;
    worst = std::max(worst, err);
    EXPECT_LT(err, tolerance) << "trial " << trial << "\nODE:   " << a_ode.transpose()
                              << "\nmodel: " << a_model.transpose();
  }
  ::testing::Test::RecordProperty("worst_relative_error", std::to_string(worst));
}

TEST(PlantCrossCheck, OdeAccelerationsMatchModelDynamicsWorldStep) {
  crossCheck(StepMethod::kWorldStep, 5e-3, 50);
}

TEST(PlantCrossCheck, OdeAccelerationsMatchModelDynamicsQuickStep) {
  crossCheck(StepMethod::kQuickStep, 5e-2, PlantSettings{}.quickstep_iterations);
}

TEST(PlantContact, DropOntoFlatGroundNeitherBouncesNorSinks) {
  // dropped from 5 cm with the joint PD holding the nominal posture; the feet touch down at about
  // 1 m/s, then stay down (no flight phase), and come to rest with millimetre penetration
  const model::RobotModel& robot = robotModel();
  const PlantModel pm(robot, PlantSettings{});
  const Terrain terrain = flatTerrain();
  Plant plant(pm, terrain);
  Eigen::VectorXd q = plant.nominalStandingConfiguration();
  q(2) += 0.05;
  plant.reset(q, Eigen::VectorXd::Zero(robot.nv()));
  const PlantCommand pd = test_support::nominalJointPd(plant);
  double max_depth = 0.0;
  int touchdown_tick = -1, airborne_after_touchdown = 0;
  for (int k = 0; k < 2000; ++k) {
    const PlantState& s = plant.step(pd);
    const bool both = s.feet[0].in_contact && s.feet[1].in_contact;
    const bool none = !s.feet[0].in_contact && !s.feet[1].in_contact;
    if (touchdown_tick < 0 && both) touchdown_tick = k;
    if (touchdown_tick >= 0 && none) ++airborne_after_touchdown;
    max_depth = std::max(max_depth, s.max_depth);
  }
  ASSERT_GE(touchdown_tick, 80);  // free fall of 5 cm takes 101 ms
  ASSERT_LE(touchdown_tick, 120);
  EXPECT_EQ(airborne_after_touchdown, 0) << "the robot bounced off the ground";
  EXPECT_LT(max_depth, 0.005) << "impact penetration";
  // at rest: weight carried, penetration of a millimetre or two, feet not sinking
  const PlantState& s = plant.state();
  const double fz = s.feet[0].force_W.z() + s.feet[1].force_W.z();
  EXPECT_NEAR(fz, robot.totalMass() * 9.81, 0.05 * robot.totalMass() * 9.81);
  EXPECT_GT(s.max_depth, 0.0003);
  EXPECT_LT(s.max_depth, 0.0025);
  model::RobotData data(robot);
  model::forwardKinematics(robot, data, s.q);
  model::updateFramePlacements(robot, data);
  for (int f = 0; f < 2; ++f) {
    const double z_heel =
        data.frame_placements[static_cast<size_t>(robot.heelFrame(model::Foot(f)))].translation.z();
    EXPECT_GT(z_heel, -0.0025) << "foot " << f << " sank";
    EXPECT_LT(z_heel, 0.001) << "foot " << f << " lifted";
  }
}

TEST(PlantContact, JointPdHoldsTheNominalPoseForFiveSeconds) {
  const model::RobotModel& robot = robotModel();
  const PlantModel pm(robot, PlantSettings{});
  const Terrain terrain = flatTerrain();
  Plant plant(pm, terrain);
  const PlantCommand pd = test_support::nominalJointPd(plant);
  const double z0 = plant.state().q(2);
  double fz_sum = 0.0;
  int fz_n = 0;
  for (int k = 0; k < 5000; ++k) {
    const PlantState& s = plant.step(pd);
    ASSERT_TRUE(s.feet[0].in_contact && s.feet[1].in_contact) << "t = " << s.time;
    const Eigen::Vector3d rpy = test::rpyOf(s.q);
    ASSERT_LT(std::abs(rpy.y()), 0.06) << "pitch at t = " << s.time;
    ASSERT_LT(std::abs(rpy.x()), 0.01) << "roll at t = " << s.time;
    ASSERT_NEAR(s.q(2), z0, 0.01) << "height at t = " << s.time;
    if (k >= 4000) {
      fz_sum += s.feet[0].force_W.z() + s.feet[1].force_W.z();
      ++fz_n;
    }
  }
  EXPECT_NEAR(fz_sum / fz_n, robot.totalMass() * 9.81, 0.01 * robot.totalMass() * 9.81);
  EXPECT_LT((plant.state().q.tail(18) - pd.q_des).cwiseAbs().maxCoeff(), 0.06);
  EXPECT_LT(plant.state().q.head<2>().norm(), 0.02) << "the feet slid";
  EXPECT_EQ(plant.state().saturation_total, 0u);
}

TEST(PlantContact, AJointPdSofterThanGravityTipsOver) {
  // docs/plant.md: with kp = 150 N m/rad the ankle-knee-hip chain is softer than gravity's
  // destabilising stiffness (m g h ≈ 150 N m/rad) and the robot tips over within about 2 s, where
  // kp = 400 (the test above) stands. The stand-in controllers of the tests rely on that margin.
  const model::RobotModel& robot = robotModel();
  const PlantModel pm(robot, PlantSettings{});
  const Terrain terrain = flatTerrain();
  Plant plant(pm, terrain);
  const PlantCommand soft = test_support::nominalJointPd(plant, 150.0, 8.0);
  const double z0 = plant.state().q(2);
  double tipped_at = -1.0, pitch_then = 0.0;
  for (int k = 0; k < 3000 && tipped_at < 0.0; ++k) {
    const PlantState& s = plant.step(soft);
    const double pitch = test::rpyOf(s.q).y();
    if (std::abs(pitch) > 0.3 || s.q(2) < z0 - 0.1) {
      tipped_at = s.time;
      pitch_then = pitch;
    }
  }
  std::printf("kp 150: tipped (|pitch| > 0.3 rad or base 10 cm down) at t = %.3f s, pitch %.3f\n",
              tipped_at, pitch_then);
  EXPECT_GT(tipped_at, 0.0) << "a joint PD with kp 150 stood 3 s";
  EXPECT_LT(tipped_at, 2.5);
}

TEST(PlantTorque, CommandedTorquesAreClampedAtTheEffortsAndCounted) {
  const model::RobotModel& robot = robotModel();
  const PlantModel pm(robot, PlantSettings{});
  const Terrain terrain = flatTerrain();
  Plant plant(pm, terrain);
  PlantCommand cmd = plant.makeCommand();
  cmd.torque.setConstant(1000.0);
  cmd.torque(3) = -5.0;  // right knee within its 144 N m
  plant.step(cmd);
  const PlantState& s = plant.state();
  for (int j = 0; j < robot.numJoints(); ++j) {
    if (j == 3)
      EXPECT_DOUBLE_EQ(s.tau(j), -5.0);
    else
      EXPECT_DOUBLE_EQ(s.tau(j), robot.jointEffortLimits()(j));
  }
  EXPECT_EQ(s.saturation_total, 17u);
  EXPECT_EQ(s.saturation_per_joint[3], 0u);
  // the PD path clamps inside ODE's motor; it is counted too
  PlantCommand pd = test_support::nominalJointPd(plant, 1e5, 10.0);
  pd.q_des.setConstant(1.0);
  plant.step(pd);
  EXPECT_GT(plant.state().saturation_total, 17u);
  for (int j = 0; j < robot.numJoints(); ++j)
    EXPECT_LE(std::abs(plant.state().tau(j)), robot.jointEffortLimits()(j) + 1e-9);
}

class PlantJointLimits : public ::testing::TestWithParam<StepMethod> {};

TEST_P(PlantJointLimits, StopsHoldAtTheFileLimits) {
  // full positive effort on every joint in free flight: each joint runs to its upper stop (so a
  // positive torque increases q, the model's sign) and stays within a few degrees of it
  const model::RobotModel& robot = robotModel();
  PlantSettings settings;
  settings.step_method = GetParam();
  const PlantModel pm(robot, settings);
  const Terrain terrain = flatTerrain();
  Plant plant(pm, terrain);
  Eigen::VectorXd q = robot.nominalConfiguration();
  q(2) = 10.0;
  plant.reset(q, Eigen::VectorXd::Zero(robot.nv()));
  PlantCommand cmd = plant.makeCommand();
  cmd.torque = 0.3 * robot.jointEffortLimits();
  // ODE detects a stop at the start of a step, so a joint passes its limit by up to one step's
  // travel (the 0.28 kg foot reaches ~300 rad/s here: 0.26 rad), and the stop (ERP 0.2) then pulls
  // it back within ~20 steps
  double worst_overshoot = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const PlantState& s = plant.step(cmd);
    for (int j = 0; j < robot.numJoints(); ++j)
      worst_overshoot = std::max(worst_overshoot, s.q(7 + j) - robot.jointUpperLimits()(j));
  }
  EXPECT_LT(worst_overshoot, 0.3);
  for (int j = 0; j < robot.numJoints(); ++j)
    EXPECT_NEAR(plant.state().q(7 + j), robot.jointUpperLimits()(j), 0.02) << robot.jointNames()[j];
}
INSTANTIATE_TEST_SUITE_P(BothSteppers, PlantJointLimits,
                         ::testing::Values(StepMethod::kWorldStep, StepMethod::kQuickStep));

TEST(PlantDeterminism, SameCommandsGiveBitIdenticalTrajectories) {
  // two plants, the same commands (PD plus a varying feed-forward and a push): identical bits
  const model::RobotModel& robot = robotModel();
  for (StepMethod method : {StepMethod::kWorldStep, StepMethod::kQuickStep}) {
    PlantSettings settings;
    settings.step_method = method;
    const PlantModel pm(robot, settings);
    const Terrain terrain = flatTerrain();
    Plant a(pm, terrain), b(pm, terrain);
    PlantCommand cmd = test_support::nominalJointPd(a);
    Wrench push;
    for (int k = 0; k < 1500; ++k) {
      for (int j = 0; j < robot.numJoints(); ++j) cmd.torque(j) = 3.0 * std::sin(0.01 * k + j);
      push.force.x() = (k > 300 && k < 800) ? -50.0 : 0.0;
      push.torque.y() = (k > 300 && k < 800) ? 20.0 : 0.0;
      const PlantState& sa = a.step(cmd, push);
      const PlantState& sb = b.step(cmd, push);
      ASSERT_EQ(0, std::memcmp(sa.q.data(), sb.q.data(), sizeof(double) * sa.q.size())) << k;
      ASSERT_EQ(0, std::memcmp(sa.v.data(), sb.v.data(), sizeof(double) * sa.v.size())) << k;
      ASSERT_EQ(0, std::memcmp(sa.tau.data(), sb.tau.data(), sizeof(double) * sa.tau.size())) << k;
    }
  }
}

}  // namespace
}  // namespace stride::plant
