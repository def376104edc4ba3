#include "stride/plant/scenario.hpp"

#include <cmath>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "stride/app/config.hpp"
#include "stride/math/rotation.hpp"
#include "stride/model/algorithms.hpp"

namespace stride::plant {
namespace {

constexpr double kDeg = M_PI / 180.0;
using app::Bounds;
using app::ConfigNode;

Bounds closed(double lo, double hi) { return Bounds::closed(lo, hi); }
Bounds openLow(double lo, double hi) { return Bounds{lo, hi, true}; }

/// [lo, hi] with lo < hi.
void readRange(const ConfigNode& node, const char* key, double& lo, double& hi) {
  Eigen::Vector2d r(lo, hi);
  node.read(key, r);
  if (!(r(1) > r(0))) node.fail(key, "expected [min, max] with min < max");
  lo = r(0);
  hi = r(1);
}

void readTerrain(const ConfigNode& node, TerrainSpec& t) {
  std::string type;
  node.read("type", type);
  if (!type.empty()) {
    try {
      t.type = terrainTypeFromString(type);
    } catch (const std::invalid_argument&) {
      node.fail("type", "expected flat, slope, wave_field or rough");
    }
  }
  node.read("seed", t.seed);
  node.read("resolution", t.resolution, closed(0.005, 0.2));
  if (node.has("extent")) {
    const ConfigNode e = node.child("extent");
    readRange(e, "x", t.x_min, t.x_max);
    readRange(e, "y", t.y_min, t.y_max);
  }
  if (node.has("slope")) {
    const ConfigNode s = node.child("slope");
    double deg = t.slope.angle / kDeg;
    s.read("angle_deg", deg, closed(-40.0, 40.0));
    t.slope.angle = deg * kDeg;
    std::string axis(1, t.slope.axis);
    s.read("axis", axis);
    if (axis != "x" && axis != "y") s.fail("axis", "expected x or y");
    t.slope.axis = axis[0];
    s.read("start", t.slope.start);
  }
  if (node.has("wave")) {
    const ConfigNode w = node.child("wave");
    w.read("amplitude", t.wave.amplitude, closed(0.0, 0.5));
    w.read("wavelength", t.wave.wavelength, openLow(0.0, 20.0));
    w.read("start", t.wave.start);
    w.read("ridges", t.wave.ridges, 1, 1000);
  }
  if (node.has("patches")) {
    t.patches.clear();
    for (const ConfigNode& p : node.list("patches")) {
      RoughPatch patch;
      readRange(p, "x", patch.x_min, patch.x_max);
      readRange(p, "y", patch.y_min, patch.y_max);
      p.read("max_height", patch.max_height, closed(0.0, 0.2));
      p.read("cell", patch.cell, closed(0.005, 2.0));
      t.patches.push_back(patch);
    }
  }
  try {
    validate(t);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(node.file() + ": terrain: " + e.what());
  }
}

void readPhysics(const ConfigNode& node, PlantSettings& s) {
  std::string method;
  node.read("step_method", method);
  if (!method.empty()) {
    try {
      s.step_method = stepMethodFromString(method);
    } catch (const std::invalid_argument&) {
      node.fail("step_method", "expected world_step or quick_step");
    }
  }
  node.read("quickstep_iterations", s.quickstep_iterations, 1, 1000);
  node.read("joint_damping", s.joint_damping, closed(0.0, 100.0));
  node.read("joint_erp", s.joint_erp, openLow(0.0, 1.0));
  node.read("joint_cfm", s.joint_cfm, closed(0.0, 1.0));
  node.read("limit_erp", s.limit_erp, openLow(0.0, 1.0));
  node.read("limit_cfm", s.limit_cfm, closed(0.0, 1.0));
  node.read("finite_rotation", s.finite_rotation);
  node.read("mu", s.contact.mu, closed(0.0, 10.0));
  node.read("contact_stiffness", s.contact.stiffness, openLow(0.0, 1e9));
  node.read("contact_damping", s.contact.damping, closed(0.0, 1e7));
  node.read("surface_layer", s.contact.surface_layer, closed(0.0, 0.01));
  node.read("max_points_per_pair", s.contact.max_points_per_pair, 1, 32);
  node.read("foot_radius", s.contact.foot_radius, openLow(0.0, 0.05));
  node.read("collide_other_bodies", s.contact.collide_other_bodies);
}

Scenario readScenario(const app::ConfigFile& file) {
  const ConfigNode root = file.root();
  Scenario sc;
  sc.source = file.path();
  root.read("name", sc.name);
  if (sc.name.empty()) root.fail("name", "missing: every scenario has a name");
  root.read("duration", sc.duration, openLow(0.0, 3600.0));
  root.readEnum("mode", sc.mode,
                {{"lockstep", RunMode::kLockstep}, {"realtime", RunMode::kRealtime}});
  {
    const ConfigNode r = root.child("rates");
    r.read("physics_hz", sc.rates.physics_hz, closed(100.0, 20000.0));
    r.read("state_decimation", sc.rates.state_decimation, 1, 1000);
    r.read("contact_decimation", sc.rates.contact_decimation, 1, 1000);
    r.read("clock_decimation", sc.rates.clock_decimation, 1, 1000);
    r.read("health_hz", sc.rates.health_hz, openLow(0.0, 1000.0));
    r.read("velocity_command_hz", sc.rates.velocity_command_hz, openLow(0.0, 1000.0));
  }
  readPhysics(root.child("physics"), sc.physics);
  sc.physics.dt = 1.0 / sc.rates.physics_hz;
  readTerrain(root.child("terrain"), sc.terrain);
  {
    const ConfigNode ip = root.child("initial_pose");
    ip.read("base_xy", sc.initial_pose.base_xy);
    Eigen::Vector3d rpy_deg = sc.initial_pose.base_rpy / kDeg;
    ip.read("base_rpy_deg", rpy_deg);
    sc.initial_pose.base_rpy = rpy_deg * kDeg;
    ip.read("height_above_ground", sc.initial_pose.height_above_ground, closed(0.0, 5.0));
    ip.read("base_linear_velocity", sc.initial_pose.base_linear_velocity);
    if (ip.has("joints")) {
      const ConfigNode j = ip.child("joints");
      for (const std::string& name : j.keys()) {
        double value = 0.0;
        j.read(name, value);
        sc.initial_pose.joints[name] = value;
      }
    }
  }
  for (const ConfigNode& d : root.list("disturbances")) {
    if (!d.has("start") || !d.has("duration")) d.fail("start", "needs start and duration");
    DisturbanceEvent ev;
    d.read("start", ev.start, closed(0.0, 3600.0));
    d.read("duration", ev.duration, openLow(0.0, 3600.0));
    d.read("force", ev.force);
    d.read("torque", ev.torque);
    sc.disturbances.push_back(ev);
  }
  double last = -1.0;
  for (const ConfigNode& v : root.list("velocity_commands")) {
    VelocityCommandPoint p;
    v.read("time", p.time, closed(0.0, 3600.0));
    v.read("vx", p.vx, closed(-3.0, 3.0));
    v.read("vy", p.vy, closed(-3.0, 3.0));
    v.read("yaw_rate", p.yaw_rate, closed(-3.0, 3.0));
    v.readEnum("gait", p.gait,
               {{"auto", interface::GaitRequest::kAuto},
                {"step", interface::GaitRequest::kStep},
                {"stand", interface::GaitRequest::kStand}});
    if (p.time <= last) v.fail("time", "times must increase");
    last = p.time;
    sc.velocity_commands.push_back(p);
  }
  {
    const ConfigNode f = root.child("failure");
    f.read("torso_height_below", sc.failure.torso_height_below, closed(0.0, 2.0));
    f.read("stop_on_fall", sc.failure.stop_on_fall);
  }
  {
    const ConfigNode h = root.child("height_scan");
    HeightScanSettings& hs = sc.height_scan;
    h.read("enabled", hs.enabled);
    h.read("rate_hz", hs.rate_hz, closed(1.0, 1000.0));
    h.read("noise_std", hs.noise_std, closed(0.0, 0.5));
    h.read("dropout", hs.dropout, closed(0.0, 1.0));
    h.read("seed", hs.seed);
    h.read("sensor_height", hs.sensor_height, closed(0.1, 10.0));
    const ConfigNode fg = h.child("foot_grid");
    fg.read("half_size", hs.foot_half_size, closed(0.0, 1.0));
    fg.read("step", hs.foot_step, closed(0.005, 1.0));
    const ConfigNode ag = h.child("ahead_grid");
    readRange(ag, "x", hs.ahead_x_min, hs.ahead_x_max);
    readRange(ag, "y", hs.ahead_y_min, hs.ahead_y_max);
    ag.read("step", hs.ahead_step, closed(0.005, 1.0));
  }
  {
    const ConfigNode l = root.child("lockstep");
    l.read("ack_from", sc.lockstep.ack_from);
    for (const std::string& a : sc.lockstep.ack_from)
      if (a.empty()) l.fail("ack_from", "expected service names");
    l.read("timeout_s", sc.lockstep.timeout_s, openLow(0.0, 600.0));
    l.read("command_source", sc.lockstep.command_source);
  }
  {
    const ConfigNode r = root.child("realtime");
    double ms = sc.realtime.command_deadline_s * 1e3;
    r.read("command_deadline_ms", ms, openLow(0.0, 10000.0));
    sc.realtime.command_deadline_s = ms * 1e-3;
    r.read("grace_period_s", sc.realtime.grace_period_s, closed(0.0, 60.0));
    r.read("fallback_damping", sc.realtime.fallback_damping, closed(0.0, 1000.0));
  }
  {
    const ConfigNode l = root.child("log");
    l.read("enabled", sc.log.enabled);
    l.read("folder", sc.log.folder);
    l.read("decimation", sc.log.decimation, 1, 100000);
  }
  root.ignore("link_faults");  // read by the services (stride/bus/fault_config.hpp)
  file.finish();
  try {
    validate(sc.physics);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(sc.source + ": " + e.what());
  }
  return sc;
}

}  // namespace

std::string toString(RunMode mode) { return mode == RunMode::kLockstep ? "lockstep" : "realtime"; }

Scenario parseScenario(const std::string& yaml_text, const std::string& source_name) {
  return readScenario(app::ConfigFile::fromString(yaml_text, source_name));
}

Scenario loadScenario(const std::string& path) { return readScenario(app::ConfigFile(path)); }

Eigen::VectorXd initialConfiguration(const Scenario& sc, const Plant& plant) {
  const model::RobotModel& robot = plant.model().robot();
  Eigen::VectorXd q = robot.nominalConfiguration();
  for (const auto& [name, value] : sc.initial_pose.joints) {
    const auto j = robot.findJoint(name);
    if (!j)
      throw ScenarioError(sc.source + ": initial_pose.joints." + name +
                          ": unknown joint (names are the URDF's, e.g. right_knee)");
    const double lo = robot.jointLowerLimits()(*j), hi = robot.jointUpperLimits()(*j);
    if (value < lo || value > hi)
      throw ScenarioError(sc.source + ": initial_pose.joints." + name + " = " +
                          std::to_string(value) + ": outside the joint limits [" +
                          std::to_string(lo) + ", " + std::to_string(hi) + "]");
    q(7 + *j) = value;
  }
  q.head<2>() = sc.initial_pose.base_xy;
  const Eigen::Quaterniond quat = math::rpyToQuaternion(sc.initial_pose.base_rpy);
  q.segment<4>(3) << quat.w(), quat.x(), quat.y(), quat.z();
  q = plant.placeOnGround(q);
  q(2) += sc.initial_pose.height_above_ground;
  return q;
}

Eigen::VectorXd initialVelocity(const Scenario& sc, const Plant& plant) {
  const model::RobotModel& robot = plant.model().robot();
  Eigen::VectorXd v = Eigen::VectorXd::Zero(robot.nv());
  const Eigen::VectorXd q = initialConfiguration(sc, plant);
  const Eigen::Quaterniond quat(q(3), q(4), q(5), q(6));
  v.head<3>() = quat.toRotationMatrix().transpose() * sc.initial_pose.base_linear_velocity;
  return v;
}

}  // namespace stride::plant
