#include "stride/plant/plant.hpp"

#include <ode/ode.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "stride/model/algorithms.hpp"
#include "stride/model/robot_data.hpp"

namespace stride::plant {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// ODE needs one global initialisation and per-thread collision data.
void ensureOdeReady() {
  static std::once_flag once;
  std::call_once(once, [] { dInitODE2(0); });
  thread_local bool allocated = false;
  if (!allocated) {
    dAllocateODEDataForThread(dAllocateMaskAll);
    allocated = true;
  }
}

// ODE's dMatrix3 is 3x4, row-major.
void toOde(const Matrix3d& R, dMatrix3 out) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out[i * 4 + j] = R(i, j);
    out[i * 4 + 3] = 0.0;
  }
}
Matrix3d fromOde(const dReal* R) {
  Matrix3d M;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) M(i, j) = R[i * 4 + j];
  return M;
}
Vector3d vec(const dReal* p) { return {p[0], p[1], p[2]}; }

// a rotation whose z axis is `z` (ODE capsules and cylinders lie along their z axis)
Matrix3d frameWithZ(const Vector3d& z) {
  const Vector3d zz = z.normalized();
  const Vector3d helper = std::abs(zz.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
  const Vector3d y = zz.cross(helper).normalized();
  const Vector3d x = y.cross(zz);
  Matrix3d R;
  R << x, y, zz;
  return R;
}

[[noreturn]] void badSetting(const std::string& field, double value, const std::string& why) {
  std::ostringstream os;
  os << "plant settings: " << field << " = " << value << ": " << why;
  throw std::invalid_argument(os.str());
}

}  // namespace

StepMethod stepMethodFromString(const std::string& name) {
  if (name == "world_step") return StepMethod::kWorldStep;
  if (name == "quick_step") return StepMethod::kQuickStep;
  throw std::invalid_argument("unknown step method '" + name +
                              "' (expected world_step or quick_step)");
}

std::string toString(StepMethod method) {
  return method == StepMethod::kWorldStep ? "world_step" : "quick_step";
}

void validate(const PlantSettings& s) {
  if (!(s.dt > 0.0 && s.dt <= 0.01)) badSetting("dt", s.dt, "must be in (0, 0.01] s");
  if (s.quickstep_iterations < 1)
    badSetting("quickstep_iterations", s.quickstep_iterations, ">= 1");
  if (!(s.joint_erp > 0.0 && s.joint_erp <= 1.0)) badSetting("joint_erp", s.joint_erp, "in (0, 1]");
  if (!(s.joint_cfm >= 0.0)) badSetting("joint_cfm", s.joint_cfm, ">= 0");
  if (!(s.limit_erp > 0.0 && s.limit_erp <= 1.0)) badSetting("limit_erp", s.limit_erp, "in (0, 1]");
  if (!(s.limit_cfm >= 0.0)) badSetting("limit_cfm", s.limit_cfm, ">= 0");
  if (!(s.joint_damping >= 0.0)) badSetting("joint_damping", s.joint_damping, ">= 0");
  const ContactSettings& c = s.contact;
  if (!(c.mu >= 0.0 && c.mu <= 10.0)) badSetting("contact.mu", c.mu, "in [0, 10]");
  if (!(c.stiffness > 0.0)) badSetting("contact.stiffness", c.stiffness, "> 0");
  if (!(c.damping >= 0.0)) badSetting("contact.damping", c.damping, ">= 0");
  if (!(c.surface_layer >= 0.0 && c.surface_layer < 0.01))
    badSetting("contact.surface_layer", c.surface_layer, "in [0, 0.01) m");
  if (c.max_points_per_pair < 1 || c.max_points_per_pair > 32)
    badSetting("contact.max_points_per_pair", c.max_points_per_pair, "in [1, 32]");
  if (!(c.foot_radius > 0.0 && c.foot_radius <= 0.05))
    badSetting("contact.foot_radius", c.foot_radius, "in (0, 0.05] m");
}

// ---------------------------------------------------------------------------------------------
// PlantModel

PlantModel::PlantModel(const model::RobotModel& robot, PlantSettings settings)
    : robot_(&robot), settings_(settings) {
  validate(settings_);
  for (const model::Body& b : robot.bodies()) {
    if (b.parent >= 0 && b.joint_type != model::JointType::kRevolute)
      throw std::invalid_argument("plant: joint '" + b.joint_name +
                                  "' is not revolute; the plant simulates hinge joints only");
  }
  for (int f = 0; f < model::kNumFeet; ++f) {
    const model::FootFrames& ff = robot.foot(f);
    const model::Frame& sole = robot.frame(ff.sole);
    const model::Frame& toe = robot.frame(ff.toe);
    const model::Frame& heel = robot.frame(ff.heel);
    if (toe.body != sole.body || heel.body != sole.body)
      throw std::invalid_argument("plant: toe and heel frames of foot " + std::to_string(f) +
                                  " are not on the sole's body");
    LineFootGeometry& g = feet_[static_cast<size_t>(f)];
    g.body = sole.body;
    g.sole_frame = ff.sole;
    g.heel_B = heel.X_BF.translation;
    g.toe_B = toe.X_BF.translation;
    g.sole_B = sole.X_BF.translation;
    g.up_B = sole.X_BF.rotation.col(2);
    g.l_heel = ff.l_heel;
    g.l_toe = ff.l_toe;
  }
}

// ---------------------------------------------------------------------------------------------
// Plant

struct Plant::Impl {
  dWorldID world{};
  dJointGroupID contact_group{};
  std::vector<dBodyID> bodies;   // by model body index
  std::vector<dJointID> hinges;  // by actuated joint index
  std::vector<int> joint_body;   // body of each actuated joint
  struct RobotGeom {
    dGeomID geom{};
    int body{-1};
    int foot{-1};  // 0, 1 for the line feet, -1 otherwise
  };
  std::vector<RobotGeom> geoms;  // collided with the terrain in this fixed order
  dGeomID terrain{};
  dHeightfieldDataID heightfield{};
  dGeomID ray{};
  std::vector<dContactGeom> contact_buffer;
  std::vector<dJointFeedback> feedback;  // one per possible foot contact point
  struct FootContactRecord {
    int foot{-1};
    const dJointFeedback* fb{};
    Vector3d position{Vector3d::Zero()};
    Vector3d normal{Vector3d::UnitZ()};
  };
  std::vector<FootContactRecord> foot_contacts;
  std::vector<double> motor_target, motor_kd;  // implicit PD of the last step (kd = 0: off)
  model::RobotData data;
  explicit Impl(const model::RobotModel& robot) : data(robot) {}
};

Plant::Plant(const PlantModel& model, const Terrain& terrain)
    : model_(&model), terrain_(&terrain), impl_(std::make_unique<Impl>(model.robot())) {
  ensureOdeReady();
  const model::RobotModel& robot = model.robot();
  const PlantSettings& s = model.settings();
  Impl& w = *impl_;

  w.world = dWorldCreate();
  const Vector3d& g = robot.gravity();
  dWorldSetGravity(w.world, g.x(), g.y(), g.z());
  dWorldSetERP(w.world, s.joint_erp);
  dWorldSetCFM(w.world, s.joint_cfm);
  dWorldSetContactSurfaceLayer(w.world, s.contact.surface_layer);
  dWorldSetAutoDisableFlag(w.world, 0);
  dWorldSetQuickStepNumIterations(w.world, s.quickstep_iterations);
  w.contact_group = dJointGroupCreate(0);

  // bodies at the neutral configuration (all joints zero), so that ODE's hinge angles are zero
  // there
  model::forwardKinematics(robot, w.data, robot.neutralConfiguration());
  const int nb = robot.numBodies();
  w.bodies.resize(static_cast<size_t>(nb));
  for (int i = 0; i < nb; ++i) {
    const model::Body& b = robot.body(i);
    const model::Placement& X_WB = w.data.body_placements[static_cast<size_t>(i)];
    dBodyID body = dBodyCreate(w.world);
    dMass m;
    dMassSetZero(&m);
    const Matrix3d& I = b.inertia;
    dMassSetParameters(&m, b.mass, 0, 0, 0, I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2));
    dBodySetMass(body, &m);
    const Vector3d p = X_WB.act(b.com);
    dBodySetPosition(body, p.x(), p.y(), p.z());
    dMatrix3 R;
    toOde(X_WB.rotation, R);
    dBodySetRotation(body, R);
    dBodySetFiniteRotationMode(body, s.finite_rotation ? 1 : 0);
    dBodySetGyroscopicMode(body, s.gyroscopic ? 1 : 0);
    dBodySetDamping(body, 0.0, 0.0);
    w.bodies[static_cast<size_t>(i)] = body;
  }

  // hinges: body1 = child, body2 = parent, so the angle is the child's rotation about the axis
  const int nj = robot.numJoints();
  w.hinges.assign(static_cast<size_t>(nj), nullptr);
  w.joint_body.assign(static_cast<size_t>(nj), -1);
  for (int i = 1; i < nb; ++i) {
    const model::Body& b = robot.body(i);
    const model::Placement& X_WB = w.data.body_placements[static_cast<size_t>(i)];
    dJointID h = dJointCreateHinge(w.world, nullptr);
    dJointAttach(h, w.bodies[static_cast<size_t>(i)], w.bodies[static_cast<size_t>(b.parent)]);
    const Vector3d anchor = X_WB.translation;
    const Vector3d axis = X_WB.rotation * b.joint_axis;
    dJointSetHingeAnchor(h, anchor.x(), anchor.y(), anchor.z());
    dJointSetHingeAxis(h, axis.x(), axis.y(), axis.z());
    const int j = b.joint_index;
    dJointSetHingeParam(h, dParamLoStop, robot.jointLowerLimits()(j));
    dJointSetHingeParam(h, dParamHiStop, robot.jointUpperLimits()(j));
    dJointSetHingeParam(h, dParamStopERP, s.limit_erp);
    dJointSetHingeParam(h, dParamStopCFM, s.limit_cfm);
    dJointSetHingeParam(h, dParamBounce, 0.0);
    w.hinges[static_cast<size_t>(j)] = h;
    w.joint_body[static_cast<size_t>(j)] = i;
  }

  // collision geometry: a heel-toe capsule per foot (the line foot), and the URDF shapes elsewhere
  const double r = s.contact.foot_radius;
  for (int f = 0; f < 2; ++f) {
    const LineFootGeometry& fg = model.foot(f);
    const model::Body& b = robot.body(fg.body);
    const Vector3d heel_c = fg.heel_B + r * fg.up_B;
    const Vector3d toe_c = fg.toe_B + r * fg.up_B;
    const double length = (toe_c - heel_c).norm();
    dGeomID geom = dCreateCapsule(nullptr, r, length);
    dGeomSetBody(geom, w.bodies[static_cast<size_t>(fg.body)]);
    const Vector3d mid = 0.5 * (heel_c + toe_c) - b.com;  // ODE offsets are from the CoM
    dGeomSetOffsetPosition(geom, mid.x(), mid.y(), mid.z());
    dMatrix3 R;
    toOde(frameWithZ(toe_c - heel_c), R);
    dGeomSetOffsetRotation(geom, R);
    w.geoms.push_back({geom, fg.body, f});
  }
  if (s.contact.collide_other_bodies) {
    for (int i = 0; i < nb; ++i) {
      if (model.isFoot(i)) continue;
      const model::Body& b = robot.body(i);
      for (const model::CollisionShape& shape : b.collisions) {
        dGeomID geom{};
        Matrix3d R_BG = shape.X_BG.rotation;
        switch (shape.type) {
          case model::CollisionShape::Type::kBox:
            geom = dCreateBox(nullptr, shape.size.x(), shape.size.y(), shape.size.z());
            break;
          case model::CollisionShape::Type::kCylinder:
            geom = dCreateCylinder(nullptr, shape.size.x(), shape.size.y());
            break;
          case model::CollisionShape::Type::kSphere:
            geom = dCreateSphere(nullptr, shape.size.x());
            break;
        }
        dGeomSetBody(geom, w.bodies[static_cast<size_t>(i)]);
        const Vector3d p = shape.X_BG.translation - b.com;
        dGeomSetOffsetPosition(geom, p.x(), p.y(), p.z());
        dMatrix3 R;
        toOde(R_BG, R);
        dGeomSetOffsetRotation(geom, R);
        w.geoms.push_back({geom, i, -1});
      }
    }
  }

  // terrain: an exact plane when flat, else a heightfield sampled from the analytic height
  const TerrainSpec& ts = terrain.spec();
  if (terrain.isFlat()) {
    w.terrain = dCreatePlane(nullptr, 0, 0, 1, 0);
  } else {
    const double width = ts.x_max - ts.x_min;  // along world x
    const double depth = ts.y_max - ts.y_min;  // along world y
    const int nx = static_cast<int>(std::lround(width / ts.resolution)) + 1;
    const int ny = static_cast<int>(std::lround(depth / ts.resolution)) + 1;
    const double cx = 0.5 * (ts.x_min + ts.x_max), cy = 0.5 * (ts.y_min + ts.y_max);
    std::vector<double> heights(static_cast<size_t>(nx) * static_cast<size_t>(ny));
    double h_min = 0.0, h_max = 0.0;
    // ODE heightfields are y-up with samples (i along local x, j along local z); the geom is
    // rotated so that local y is world z and local z is world −y.
    for (int j = 0; j < ny; ++j) {
      const double y = cy + 0.5 * depth - j * depth / (ny - 1);
      for (int i = 0; i < nx; ++i) {
        const double x = cx - 0.5 * width + i * width / (nx - 1);
        const double h = terrain.height(x, y);
        heights[static_cast<size_t>(j) * static_cast<size_t>(nx) + static_cast<size_t>(i)] = h;
        h_min = std::min(h_min, h);
        h_max = std::max(h_max, h);
      }
    }
    w.heightfield = dGeomHeightfieldDataCreate();
    dGeomHeightfieldDataBuildDouble(w.heightfield, heights.data(), 1, width, depth, nx, ny, 1.0,
                                    0.0, 1.0, 0);
    dGeomHeightfieldDataSetBounds(w.heightfield, h_min - 1.0, h_max + 0.01);
    w.terrain = dCreateHeightfield(nullptr, w.heightfield, 1);
    dGeomSetPosition(w.terrain, cx, cy, 0.0);
    Matrix3d R_hf;
    R_hf << 1, 0, 0, 0, 0, -1, 0, 1, 0;
    dMatrix3 R;
    toOde(R_hf, R);
    dGeomSetRotation(w.terrain, R);
  }
  w.ray = dCreateRay(nullptr, 1.0);
  dGeomRaySetClosestHit(w.ray, 1);

  const size_t max_points = static_cast<size_t>(s.contact.max_points_per_pair);
  w.contact_buffer.resize(max_points);
  w.feedback.resize(2 * max_points);
  w.foot_contacts.reserve(2 * max_points);

  w.motor_target.assign(static_cast<size_t>(nj), 0.0);
  w.motor_kd.assign(static_cast<size_t>(nj), 0.0);
  state_.q = robot.neutralConfiguration();
  state_.v = Eigen::VectorXd::Zero(robot.nv());
  state_.tau = Eigen::VectorXd::Zero(nj);
  state_.saturation_per_joint.assign(static_cast<size_t>(nj), 0);
  reset(nominalStandingConfiguration(), Eigen::VectorXd::Zero(robot.nv()));
}

Plant::~Plant() {
  Impl& w = *impl_;
  for (auto& g : w.geoms) dGeomDestroy(g.geom);
  if (w.ray) dGeomDestroy(w.ray);
  if (w.terrain) dGeomDestroy(w.terrain);
  if (w.heightfield) dGeomHeightfieldDataDestroy(w.heightfield);
  dJointGroupDestroy(w.contact_group);
  dWorldDestroy(w.world);
}

void Plant::reset(const Eigen::VectorXd& q_in, const Eigen::VectorXd& v) {
  const model::RobotModel& robot = model_->robot();
  if (q_in.size() != robot.nq() || v.size() != robot.nv())
    throw std::invalid_argument("Plant::reset: q has size " + std::to_string(q_in.size()) +
                                " (expected " + std::to_string(robot.nq()) + "), v has size " +
                                std::to_string(v.size()) + " (expected " +
                                std::to_string(robot.nv()) + ")");
  if (!q_in.allFinite() || !v.allFinite())
    throw std::invalid_argument("Plant::reset: q or v is not finite");
  Eigen::VectorXd q = q_in;
  model::normalizeConfiguration(robot, q);
  Impl& w = *impl_;
  model::forwardKinematics(robot, w.data, q, v);
  for (int i = 0; i < robot.numBodies(); ++i) {
    const model::Body& b = robot.body(i);
    const model::Placement& X_WB = w.data.body_placements[static_cast<size_t>(i)];
    const model::Vector6d& twist = w.data.body_velocities[static_cast<size_t>(i)];  // body axes
    dBodyID body = w.bodies[static_cast<size_t>(i)];
    const Vector3d p = X_WB.act(b.com);
    dBodySetPosition(body, p.x(), p.y(), p.z());
    dMatrix3 R;
    toOde(X_WB.rotation, R);
    dBodySetRotation(body, R);
    const Vector3d v_B = twist.head<3>(), w_B = twist.tail<3>();
    const Vector3d v_com_W = X_WB.rotation * (v_B + w_B.cross(b.com));
    const Vector3d w_W = X_WB.rotation * w_B;
    dBodySetLinearVel(body, v_com_W.x(), v_com_W.y(), v_com_W.z());
    dBodySetAngularVel(body, w_W.x(), w_W.y(), w_W.z());
    dBodySetForce(body, 0, 0, 0);
    dBodySetTorque(body, 0, 0, 0);
  }
  dJointGroupEmpty(w.contact_group);
  state_.tick = 0;
  state_.time = 0.0;
  state_.tau.setZero();
  state_.feet = {};
  state_.disturbance = {};
  state_.max_depth = 0.0;
  state_.other_body_contact = false;
  state_.saturation_total = 0;
  std::fill(state_.saturation_per_joint.begin(), state_.saturation_per_joint.end(), 0);
  readState();
}

Eigen::VectorXd Plant::placeOnGround(Eigen::VectorXd q) const {
  const model::RobotModel& robot = model_->robot();
  model::RobotData& data = impl_->data;
  model::forwardKinematics(robot, data, q);
  double lift = -1e9;
  for (int f = 0; f < 2; ++f) {
    const LineFootGeometry& fg = model_->foot(f);
    const model::Placement& X_WF = data.body_placements[static_cast<size_t>(fg.body)];
    // along the whole heel-toe line: on a crest the middle of the foot is the highest contact
    constexpr int kSamples = 21;
    for (int k = 0; k < kSamples; ++k) {
      const double s = static_cast<double>(k) / (kSamples - 1);
      const Vector3d p = X_WF.act((1.0 - s) * fg.heel_B + s * fg.toe_B);
      lift = std::max(lift, terrain_->height(p.x(), p.y()) - p.z());
    }
  }
  // sink by the surface layer, so that the first step already has its contacts
  q(2) += lift - model_->settings().contact.surface_layer;
  return q;
}

Eigen::VectorXd Plant::nominalStandingConfiguration() const {
  return placeOnGround(model_->robot().nominalConfiguration());
}

PlantCommand Plant::makeCommand() const {
  const int nj = model_->numJoints();
  PlantCommand c;
  c.torque = Eigen::VectorXd::Zero(nj);
  c.q_des = Eigen::VectorXd::Zero(nj);
  c.qd_des = Eigen::VectorXd::Zero(nj);
  c.kp = Eigen::VectorXd::Zero(nj);
  c.kd = Eigen::VectorXd::Zero(nj);
  return c;
}

const PlantState& Plant::step(const PlantCommand& command, const Wrench& disturbance) {
  const model::RobotModel& robot = model_->robot();
  const PlantSettings& s = model_->settings();
  Impl& w = *impl_;
  const int nj = robot.numJoints();

  // joint torques. Without PD (or kd = 0) the torque is applied explicitly, clamped at the effort.
  // With PD the whole law τ = τ_ff + kp (q_des − q) + kd (qd_des − q̇⁺) goes into ODE's hinge motor
  // as a soft velocity constraint: target q̇_t = qd_des + (τ_ff + kp (q_des − q)) / kd, CFM = 1/kd,
  // FMax = effort. The damping is then implicit in q̇⁺ (stable for the 0.3 kg feet at kd·h/I > 2,
  // where an explicit PD diverges) and the effort clamp is exact, inside the solver.
  const auto q_a = state_.q.tail(nj);
  const auto qd_a = state_.v.tail(nj);
  const Eigen::VectorXd& effort = robot.jointEffortLimits();
  for (int j = 0; j < nj; ++j) {
    dJointID h = w.hinges[static_cast<size_t>(j)];
    double tau_ff = command.torque(j);
    const bool implicit_pd = command.pd_enabled && command.kd(j) > 0.0;
    double tau = tau_ff;
    if (command.pd_enabled && !implicit_pd) tau += command.kp(j) * (command.q_des(j) - q_a(j));
    if (implicit_pd) {
      const double kd = command.kd(j) + s.joint_damping;
      const double target = (tau_ff + command.kp(j) * (command.q_des(j) - q_a(j)) +
                             command.kd(j) * command.qd_des(j)) /
                            kd;
      w.motor_target[static_cast<size_t>(j)] = target;
      w.motor_kd[static_cast<size_t>(j)] = kd;
      dJointSetHingeParam(h, dParamVel, std::isfinite(target) ? target : 0.0);
      dJointSetHingeParam(h, dParamFMax, effort(j));
      dJointSetHingeParam(h, dParamCFM, 1.0 / kd);
      continue;
    }
    w.motor_kd[static_cast<size_t>(j)] = 0.0;
    dJointSetHingeParam(h, dParamFMax, 0.0);
    if (!std::isfinite(tau)) tau = 0.0;  // the service rejects non-finite commands before this
    if (std::abs(tau) > effort(j)) {
      tau = std::copysign(effort(j), tau);
      ++state_.saturation_total;
      ++state_.saturation_per_joint[static_cast<size_t>(j)];
    }
    state_.tau(j) = tau;
    dJointAddHingeTorque(h, tau - s.joint_damping * qd_a(j));
  }
  dBodyID torso = w.bodies[0];
  dBodyAddForce(torso, disturbance.force.x(), disturbance.force.y(), disturbance.force.z());
  dBodyAddTorque(torso, disturbance.torque.x(), disturbance.torque.y(), disturbance.torque.z());
  state_.disturbance = disturbance;

  // contacts, robot geometry against the terrain in a fixed order (determinism)
  const ContactSettings& cs = s.contact;
  const double hk = s.dt * cs.stiffness;
  const double erp = hk / (hk + cs.damping);
  const double cfm = 1.0 / (hk + cs.damping);
  w.foot_contacts.clear();
  state_.max_depth = 0.0;
  state_.other_body_contact = false;
  size_t used_feedback = 0;
  for (const Impl::RobotGeom& rg : w.geoms) {
    const int n = dCollide(rg.geom, w.terrain, cs.max_points_per_pair, w.contact_buffer.data(),
                           sizeof(dContactGeom));
    for (int k = 0; k < n; ++k) {
      dContact contact{};
      contact.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
      contact.surface.mu = cs.mu;
      contact.surface.soft_erp = erp;
      contact.surface.soft_cfm = cfm;
      contact.geom = w.contact_buffer[static_cast<size_t>(k)];
      dJointID cj = dJointCreateContact(w.world, w.contact_group, &contact);
      dJointAttach(cj, w.bodies[static_cast<size_t>(rg.body)], nullptr);
      state_.max_depth = std::max(state_.max_depth, static_cast<double>(contact.geom.depth));
      if (rg.foot >= 0 && used_feedback < w.feedback.size()) {
        dJointFeedback* fb = &w.feedback[used_feedback++];
        dJointSetFeedback(cj, fb);
        w.foot_contacts.push_back({rg.foot, fb, vec(contact.geom.pos), vec(contact.geom.normal)});
      } else if (rg.foot < 0) {
        state_.other_body_contact = true;
      }
    }
  }

  if (s.step_method == StepMethod::kWorldStep) {
    dWorldStep(w.world, s.dt);
  } else {
    dRandSetSeed(static_cast<unsigned long>(state_.tick));  // quickstep reorders rows with dRand
    dWorldQuickStep(w.world, s.dt);
  }

  // ground-truth foot wrenches from the contact joints' feedback
  for (int f = 0; f < 2; ++f) state_.feet[static_cast<size_t>(f)] = FootContactState{};
  std::array<double, 2> normal_sum{0.0, 0.0};
  std::array<Vector3d, 2> cop_sum{Vector3d::Zero(), Vector3d::Zero()};
  for (const Impl::FootContactRecord& rec : w.foot_contacts) {
    FootContactState& fc = state_.feet[static_cast<size_t>(rec.foot)];
    const Vector3d f = vec(rec.fb->f1);
    fc.in_contact = true;
    ++fc.points;
    fc.force_W += f;
    const double fn = std::max(0.0, f.dot(rec.normal));
    normal_sum[static_cast<size_t>(rec.foot)] += fn;
    cop_sum[static_cast<size_t>(rec.foot)] += fn * rec.position;
  }
  dJointGroupEmpty(w.contact_group);

  ++state_.tick;
  state_.time = static_cast<double>(state_.tick) * s.dt;
  readState();

  // the motor's torque follows from the new joint rate: τ = kd (q̇_t − q̇⁺), at most the effort
  for (int j = 0; j < nj; ++j) {
    const double kd = w.motor_kd[static_cast<size_t>(j)];
    if (kd <= 0.0) continue;
    double tau = kd * (w.motor_target[static_cast<size_t>(j)] - state_.v(6 + j));
    if (std::abs(tau) >= effort(j) * (1.0 - 1e-6)) {
      tau = std::copysign(effort(j), tau);
      ++state_.saturation_total;
      ++state_.saturation_per_joint[static_cast<size_t>(j)];
    }
    state_.tau(j) = tau + s.joint_damping * state_.v(6 + j);  // the actuator part
  }

  // torques about the sole origins need the sole placement; use the post-step pose
  for (const Impl::FootContactRecord& rec : w.foot_contacts) {
    const LineFootGeometry& fg = model_->foot(rec.foot);
    dBodyID body = w.bodies[static_cast<size_t>(fg.body)];
    const Matrix3d R = fromOde(dBodyGetRotation(body));
    const Vector3d p_F = vec(dBodyGetPosition(body)) + R * (fg.sole_B - robot.body(fg.body).com);
    FootContactState& fc = state_.feet[static_cast<size_t>(rec.foot)];
    fc.torque_W += (rec.position - p_F).cross(vec(rec.fb->f1));
  }
  for (int f = 0; f < 2; ++f) {
    FootContactState& fc = state_.feet[static_cast<size_t>(f)];
    fc.normal_force = normal_sum[static_cast<size_t>(f)];
    if (normal_sum[static_cast<size_t>(f)] > 1e-9)
      fc.cop_W = cop_sum[static_cast<size_t>(f)] / normal_sum[static_cast<size_t>(f)];
    // the middle of the sole line and its velocity v_com + ω × r
    const LineFootGeometry& fg = model_->foot(f);
    dBodyID body = w.bodies[static_cast<size_t>(fg.body)];
    const Matrix3d R = fromOde(dBodyGetRotation(body));
    const Vector3d r = R * (0.5 * (fg.heel_B + fg.toe_B) - robot.body(fg.body).com);
    fc.sole_position_W = vec(dBodyGetPosition(body)) + r;
    fc.sole_velocity_W = vec(dBodyGetLinearVel(body)) + vec(dBodyGetAngularVel(body)).cross(r);
  }
  return state_;
}

void Plant::readState() {
  const model::RobotModel& robot = model_->robot();
  Impl& w = *impl_;
  dBodyID base = w.bodies[0];
  const Matrix3d R = fromOde(dBodyGetRotation(base));
  const dReal* quat = dBodyGetQuaternion(base);
  const Vector3d com_B = robot.body(0).com;
  const Vector3d p_WB = vec(dBodyGetPosition(base)) - R * com_B;
  const Vector3d w_B = R.transpose() * vec(dBodyGetAngularVel(base));
  const Vector3d v_B = R.transpose() * vec(dBodyGetLinearVel(base)) - w_B.cross(com_B);
  state_.q.head<3>() = p_WB;
  state_.q.segment<4>(3) << quat[0], quat[1], quat[2], quat[3];
  state_.v.head<3>() = v_B;
  state_.v.segment<3>(3) = w_B;
  const int nj = robot.numJoints();
  for (int j = 0; j < nj; ++j) {
    state_.q(7 + j) = dJointGetHingeAngle(w.hinges[static_cast<size_t>(j)]);
    state_.v(6 + j) = dJointGetHingeAngleRate(w.hinges[static_cast<size_t>(j)]);
  }
}

std::optional<RayHit> Plant::castRay(const Vector3d& origin, const Vector3d& direction,
                                     double length) const {
  Impl& w = *impl_;
  const Vector3d d = direction.normalized();
  dGeomRaySetLength(w.ray, length);
  dGeomRaySet(w.ray, origin.x(), origin.y(), origin.z(), d.x(), d.y(), d.z());
  dContactGeom hit{};
  const int n = dCollide(w.ray, w.terrain, 1, &hit, sizeof(dContactGeom));
  if (n < 1) return std::nullopt;
  return RayHit{vec(hit.pos), static_cast<double>(hit.depth)};
}

double Plant::mechanicalEnergy() const {
  const Impl& w = *impl_;
  const Vector3d g = model_->robot().gravity();
  double e = 0.0;
  for (size_t i = 0; i < w.bodies.size(); ++i) {
    dBodyID b = w.bodies[i];
    dMass m;
    dBodyGetMass(b, &m);
    const Vector3d v = vec(dBodyGetLinearVel(b));
    const Vector3d om = vec(dBodyGetAngularVel(b));
    const Matrix3d R = fromOde(dBodyGetRotation(b));
    Matrix3d I;
    I << m.I[0], m.I[1], m.I[2], m.I[4], m.I[5], m.I[6], m.I[8], m.I[9], m.I[10];
    const Matrix3d I_W = R * I * R.transpose();
    e += 0.5 * m.mass * v.squaredNorm() + 0.5 * om.dot(I_W * om) -
         m.mass * g.dot(vec(dBodyGetPosition(b)));
  }
  return e;
}

double Plant::bodyMass(int body) const {
  dMass m;
  dBodyGetMass(impl_->bodies.at(static_cast<size_t>(body)), &m);
  return m.mass;
}

Eigen::Matrix3d Plant::bodyInertiaWorld(int body) const {
  dBodyID b = impl_->bodies.at(static_cast<size_t>(body));
  dMass m;
  dBodyGetMass(b, &m);
  Matrix3d I;
  I << m.I[0], m.I[1], m.I[2], m.I[4], m.I[5], m.I[6], m.I[8], m.I[9], m.I[10];
  const Matrix3d R = fromOde(dBodyGetRotation(b));
  return R * I * R.transpose();
}

Eigen::Vector3d Plant::bodyComWorld(int body) const {
  return vec(dBodyGetPosition(impl_->bodies.at(static_cast<size_t>(body))));
}

Eigen::Vector3d Plant::bodyLinearVelocity(int body) const {
  return vec(dBodyGetLinearVel(impl_->bodies.at(static_cast<size_t>(body))));
}

Eigen::Vector3d Plant::bodyAngularVelocity(int body) const {
  return vec(dBodyGetAngularVel(impl_->bodies.at(static_cast<size_t>(body))));
}

}  // namespace stride::plant
