#include "stride/plant/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "stride/math/rotation.hpp"
#include "stride/model/algorithms.hpp"

namespace stride::plant {
namespace {

// A scenario error is one line (house rule): control characters of the file or of yaml-cpp's
// message (e.g. the newline in "unknown escape character: \n", found by tests/fuzz) are escaped.
ScenarioError oneLineError(const std::string& message) {
  std::string out;
  out.reserve(message.size());
  for (const char c : message) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[u >> 4];
      out += hex[u & 0xf];
    } else {
      out += c;
    }
  }
  return ScenarioError(out);
}

}  // namespace

namespace {

constexpr double kDeg = M_PI / 180.0;

// Walks the YAML tree with the file name and the dotted key path at hand, so that every error
// names both.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key,
                         const std::string& why) const {
    std::ostringstream os;
    os << file_;
    if (node.IsDefined() && node.Mark().line >= 0) os << ":" << node.Mark().line + 1;
    os << ": " << key;
    if (node.IsDefined() && node.IsScalar()) os << " = '" << node.Scalar() << "'";
    os << ": " << why;
    throw oneLineError(os.str());
  }

  void requireMap(const YAML::Node& node, const std::string& key) const {
    if (!node.IsMap()) fail(node, key, "expected a mapping");
  }

  /// Every key of `node` must be in `allowed`.
  void checkKeys(const YAML::Node& node, const std::string& path,
                 const std::set<std::string>& allowed) const {
    requireMap(node, path.empty() ? "<top level>" : path);
    for (const auto& kv : node) {
      const std::string k = kv.first.as<std::string>();
      if (!allowed.count(k)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(kv.first, join(path, k), "unknown key (allowed: " + list + ")");
      }
    }
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  double number(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, key, "expected a number");
    try {
      const double v = node.as<double>();
      if (!std::isfinite(v)) fail(node, key, "not a finite number");
      return v;
    } catch (const YAML::Exception&) {
      fail(node, key, "not a number");
    }
  }

  void readDouble(const YAML::Node& parent, const std::string& path, const std::string& key,
                  double& out, double lo = -INFINITY, double hi = INFINITY,
                  bool lo_open = false) const {
    const YAML::Node n = parent[key];
    if (!n.IsDefined()) return;
    const double v = number(n, join(path, key));
    if (v < lo || v > hi || (lo_open && v == lo)) {
      std::ostringstream os;
      os << "out of range, expected " << (lo_open ? "(" : "[") << lo << ", " << hi << "]";
      fail(n, join(path, key), os.str());
    }
    out = v;
  }

  void readInt(const YAML::Node& parent, const std::string& path, const std::string& key, int& out,
               int lo, int hi) const {
    const YAML::Node n = parent[key];
    if (!n.IsDefined()) return;
    const double v = number(n, join(path, key));
    if (v != std::floor(v) || v < lo || v > hi)
      fail(n, join(path, key),
           "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    out = static_cast<int>(v);
  }

  void readSeed(const YAML::Node& parent, const std::string& path, const std::string& key,
                uint64_t& out) const {
    const YAML::Node n = parent[key];
    if (!n.IsDefined()) return;
    try {
      out = n.as<uint64_t>();
    } catch (const YAML::Exception&) {
      fail(n, join(path, key), "expected a non-negative integer");
    }
  }

  void readBool(const YAML::Node& parent, const std::string& path, const std::string& key,
                bool& out) const {
    const YAML::Node n = parent[key];
    if (!n.IsDefined()) return;
    try {
      out = n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(n, join(path, key), "expected true or false");
    }
  }

  void readString(const YAML::Node& parent, const std::string& path, const std::string& key,
                  std::string& out) const {
    const YAML::Node n = parent[key];
    if (!n.IsDefined()) return;
    if (!n.IsScalar()) fail(n, join(path, key), "expected a string");
    out = n.Scalar();
  }

  template <int N>
  void readVector(const YAML::Node& parent, const std::string& path, const std::string& key,
                  Eigen::Matrix<double, N, 1>& out, double scale = 1.0) const {
    const YAML::Node n = parent[key];
    if (!n.IsDefined()) return;
    if (!n.IsSequence() || n.size() != static_cast<size_t>(N))
      fail(n, join(path, key), "expected a list of " + std::to_string(N) + " numbers");
    for (int i = 0; i < N; ++i)
      out(i) = scale *
               number(n[static_cast<size_t>(i)], join(path, key) + "[" + std::to_string(i) + "]");
  }

  /// [lo, hi] with lo < hi.
  void readRange(const YAML::Node& parent, const std::string& path, const std::string& key,
                 double& lo, double& hi) const {
    Eigen::Vector2d r(lo, hi);
    readVector<2>(parent, path, key, r);
    if (!(r(1) > r(0))) fail(parent[key], join(path, key), "expected [min, max] with min < max");
    lo = r(0);
    hi = r(1);
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

void readTerrain(const Reader& rd, const YAML::Node& node, TerrainSpec& t) {
  const std::string path = "terrain";
  rd.checkKeys(node, path, {"type", "slope", "wave", "patches", "seed", "extent", "resolution"});
  if (node["type"].IsDefined()) {
    std::string type;
    rd.readString(node, path, "type", type);
    try {
      t.type = terrainTypeFromString(type);
    } catch (const std::invalid_argument& e) {
      rd.fail(node["type"], "terrain.type", "expected flat, slope, wave_field or rough");
    }
  }
  rd.readSeed(node, path, "seed", t.seed);
  rd.readDouble(node, path, "resolution", t.resolution, 0.005, 0.2);
  if (const YAML::Node e = node["extent"]; e.IsDefined()) {
    rd.checkKeys(e, "terrain.extent", {"x", "y"});
    rd.readRange(e, "terrain.extent", "x", t.x_min, t.x_max);
    rd.readRange(e, "terrain.extent", "y", t.y_min, t.y_max);
  }
  if (const YAML::Node s = node["slope"]; s.IsDefined()) {
    rd.checkKeys(s, "terrain.slope", {"angle_deg", "axis", "start"});
    double deg = t.slope.angle / kDeg;
    rd.readDouble(s, "terrain.slope", "angle_deg", deg, -40.0, 40.0);
    t.slope.angle = deg * kDeg;
    std::string axis(1, t.slope.axis);
    rd.readString(s, "terrain.slope", "axis", axis);
    if (axis != "x" && axis != "y") rd.fail(s["axis"], "terrain.slope.axis", "expected x or y");
    t.slope.axis = axis[0];
    rd.readDouble(s, "terrain.slope", "start", t.slope.start);
  }
  if (const YAML::Node w = node["wave"]; w.IsDefined()) {
    rd.checkKeys(w, "terrain.wave", {"amplitude", "wavelength", "start", "ridges"});
    rd.readDouble(w, "terrain.wave", "amplitude", t.wave.amplitude, 0.0, 0.5);
    rd.readDouble(w, "terrain.wave", "wavelength", t.wave.wavelength, 0.0, 20.0, true);
    rd.readDouble(w, "terrain.wave", "start", t.wave.start);
    rd.readInt(w, "terrain.wave", "ridges", t.wave.ridges, 1, 1000);
  }
  if (const YAML::Node p = node["patches"]; p.IsDefined()) {
    if (!p.IsSequence()) rd.fail(p, "terrain.patches", "expected a list of patches");
    t.patches.clear();
    for (size_t i = 0; i < p.size(); ++i) {
      const std::string pp = "terrain.patches[" + std::to_string(i) + "]";
      RoughPatch patch;
      rd.checkKeys(p[i], pp, {"x", "y", "max_height", "cell"});
      rd.readRange(p[i], pp, "x", patch.x_min, patch.x_max);
      rd.readRange(p[i], pp, "y", patch.y_min, patch.y_max);
      rd.readDouble(p[i], pp, "max_height", patch.max_height, 0.0, 0.2);
      rd.readDouble(p[i], pp, "cell", patch.cell, 0.005, 2.0);
      t.patches.push_back(patch);
    }
  }
  try {
    validate(t);
  } catch (const std::invalid_argument& e) {
    rd.fail(node, "terrain", e.what());
  }
}

void readPhysics(const Reader& rd, const YAML::Node& node, PlantSettings& s) {
  const std::string path = "physics";
  rd.checkKeys(
      node, path,
      {"step_method", "quickstep_iterations", "joint_damping", "joint_erp", "joint_cfm",
       "limit_erp", "limit_cfm", "finite_rotation", "mu", "contact_stiffness", "contact_damping",
       "surface_layer", "max_points_per_pair", "foot_radius", "collide_other_bodies"});
  if (node["step_method"].IsDefined()) {
    std::string m;
    rd.readString(node, path, "step_method", m);
    try {
      s.step_method = stepMethodFromString(m);
    } catch (const std::invalid_argument&) {
      rd.fail(node["step_method"], "physics.step_method", "expected world_step or quick_step");
    }
  }
  rd.readInt(node, path, "quickstep_iterations", s.quickstep_iterations, 1, 1000);
  rd.readDouble(node, path, "joint_damping", s.joint_damping, 0.0, 100.0);
  rd.readDouble(node, path, "joint_erp", s.joint_erp, 0.0, 1.0, true);
  rd.readDouble(node, path, "joint_cfm", s.joint_cfm, 0.0, 1.0);
  rd.readDouble(node, path, "limit_erp", s.limit_erp, 0.0, 1.0, true);
  rd.readDouble(node, path, "limit_cfm", s.limit_cfm, 0.0, 1.0);
  rd.readBool(node, path, "finite_rotation", s.finite_rotation);
  rd.readDouble(node, path, "mu", s.contact.mu, 0.0, 10.0);
  rd.readDouble(node, path, "contact_stiffness", s.contact.stiffness, 0.0, 1e9, true);
  rd.readDouble(node, path, "contact_damping", s.contact.damping, 0.0, 1e7);
  rd.readDouble(node, path, "surface_layer", s.contact.surface_layer, 0.0, 0.01);
  rd.readInt(node, path, "max_points_per_pair", s.contact.max_points_per_pair, 1, 32);
  rd.readDouble(node, path, "foot_radius", s.contact.foot_radius, 0.0, 0.05, true);
  rd.readBool(node, path, "collide_other_bodies", s.contact.collide_other_bodies);
}

}  // namespace

std::string toString(RunMode mode) { return mode == RunMode::kLockstep ? "lockstep" : "realtime"; }

Scenario parseScenario(const std::string& yaml_text, const std::string& source_name) {
  const Reader rd(source_name);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw oneLineError(source_name + ":" + std::to_string(e.mark.line + 1) +
                        ": not valid YAML: " + e.msg);
  }
  if (!root.IsDefined() || root.IsNull())
    throw oneLineError(source_name + ": empty scenario file");
  rd.checkKeys(
      root, "",
      {"name", "duration", "mode", "rates", "physics", "terrain", "initial_pose", "disturbances",
       "velocity_commands", "failure", "height_scan", "lockstep", "realtime", "log",
       "link_faults"});  // link_faults: read by the services (stride/bus/fault_config.hpp)
  Scenario sc;
  sc.source = source_name;
  rd.readString(root, "", "name", sc.name);
  if (sc.name.empty()) rd.fail(root, "name", "missing: every scenario has a name");
  rd.readDouble(root, "", "duration", sc.duration, 0.0, 3600.0, true);
  if (root["mode"].IsDefined()) {
    std::string m;
    rd.readString(root, "", "mode", m);
    if (m == "lockstep")
      sc.mode = RunMode::kLockstep;
    else if (m == "realtime")
      sc.mode = RunMode::kRealtime;
    else
      rd.fail(root["mode"], "mode", "expected lockstep or realtime");
  }
  if (const YAML::Node r = root["rates"]; r.IsDefined()) {
    rd.checkKeys(r, "rates",
                 {"physics_hz", "state_decimation", "contact_decimation", "clock_decimation",
                  "health_hz", "velocity_command_hz"});
    rd.readDouble(r, "rates", "physics_hz", sc.rates.physics_hz, 100.0, 20000.0);
    rd.readInt(r, "rates", "state_decimation", sc.rates.state_decimation, 1, 1000);
    rd.readInt(r, "rates", "contact_decimation", sc.rates.contact_decimation, 1, 1000);
    rd.readInt(r, "rates", "clock_decimation", sc.rates.clock_decimation, 1, 1000);
    rd.readDouble(r, "rates", "health_hz", sc.rates.health_hz, 0.0, 1000.0, true);
    rd.readDouble(r, "rates", "velocity_command_hz", sc.rates.velocity_command_hz, 0.0, 1000.0,
                  true);
  }
  if (const YAML::Node p = root["physics"]; p.IsDefined()) readPhysics(rd, p, sc.physics);
  sc.physics.dt = 1.0 / sc.rates.physics_hz;
  if (const YAML::Node t = root["terrain"]; t.IsDefined()) readTerrain(rd, t, sc.terrain);

  if (const YAML::Node ip = root["initial_pose"]; ip.IsDefined()) {
    const std::string path = "initial_pose";
    rd.checkKeys(
        ip, path,
        {"base_xy", "base_rpy_deg", "height_above_ground", "joints", "base_linear_velocity"});
    rd.readVector<2>(ip, path, "base_xy", sc.initial_pose.base_xy);
    rd.readVector<3>(ip, path, "base_rpy_deg", sc.initial_pose.base_rpy, kDeg);
    rd.readDouble(ip, path, "height_above_ground", sc.initial_pose.height_above_ground, 0.0, 5.0);
    rd.readVector<3>(ip, path, "base_linear_velocity", sc.initial_pose.base_linear_velocity);
    if (const YAML::Node j = ip["joints"]; j.IsDefined()) {
      rd.requireMap(j, "initial_pose.joints");
      for (const auto& kv : j) {
        const std::string name = kv.first.as<std::string>();
        sc.initial_pose.joints[name] = rd.number(kv.second, "initial_pose.joints." + name);
      }
    }
  }

  if (const YAML::Node d = root["disturbances"]; d.IsDefined()) {
    if (!d.IsSequence()) rd.fail(d, "disturbances", "expected a list");
    for (size_t i = 0; i < d.size(); ++i) {
      const std::string path = "disturbances[" + std::to_string(i) + "]";
      rd.checkKeys(d[i], path, {"start", "duration", "force", "torque"});
      if (!d[i]["start"].IsDefined() || !d[i]["duration"].IsDefined())
        rd.fail(d[i], path, "needs start and duration");
      DisturbanceEvent ev;
      rd.readDouble(d[i], path, "start", ev.start, 0.0, 3600.0);
      rd.readDouble(d[i], path, "duration", ev.duration, 0.0, 3600.0, true);
      rd.readVector<3>(d[i], path, "force", ev.force);
      rd.readVector<3>(d[i], path, "torque", ev.torque);
      sc.disturbances.push_back(ev);
    }
  }
  if (const YAML::Node v = root["velocity_commands"]; v.IsDefined()) {
    if (!v.IsSequence()) rd.fail(v, "velocity_commands", "expected a list");
    double last = -1.0;
    for (size_t i = 0; i < v.size(); ++i) {
      const std::string path = "velocity_commands[" + std::to_string(i) + "]";
      rd.checkKeys(v[i], path, {"time", "vx", "vy", "yaw_rate"});
      VelocityCommandPoint p;
      rd.readDouble(v[i], path, "time", p.time, 0.0, 3600.0);
      rd.readDouble(v[i], path, "vx", p.vx, -3.0, 3.0);
      rd.readDouble(v[i], path, "vy", p.vy, -3.0, 3.0);
      rd.readDouble(v[i], path, "yaw_rate", p.yaw_rate, -3.0, 3.0);
      if (p.time <= last) rd.fail(v[i]["time"], path + ".time", "times must increase");
      last = p.time;
      sc.velocity_commands.push_back(p);
    }
  }
  if (const YAML::Node f = root["failure"]; f.IsDefined()) {
    rd.checkKeys(f, "failure", {"torso_height_below", "stop_on_fall"});
    rd.readDouble(f, "failure", "torso_height_below", sc.failure.torso_height_below, 0.0, 2.0);
    rd.readBool(f, "failure", "stop_on_fall", sc.failure.stop_on_fall);
  }
  if (const YAML::Node h = root["height_scan"]; h.IsDefined()) {
    const std::string path = "height_scan";
    HeightScanSettings& hs = sc.height_scan;
    rd.checkKeys(h, path,
                 {"enabled", "rate_hz", "noise_std", "dropout", "seed", "sensor_height",
                  "foot_grid", "ahead_grid"});
    rd.readBool(h, path, "enabled", hs.enabled);
    rd.readDouble(h, path, "rate_hz", hs.rate_hz, 1.0, 1000.0);
    rd.readDouble(h, path, "noise_std", hs.noise_std, 0.0, 0.5);
    rd.readDouble(h, path, "dropout", hs.dropout, 0.0, 1.0);
    rd.readSeed(h, path, "seed", hs.seed);
    rd.readDouble(h, path, "sensor_height", hs.sensor_height, 0.1, 10.0);
    if (const YAML::Node g = h["foot_grid"]; g.IsDefined()) {
      rd.checkKeys(g, "height_scan.foot_grid", {"half_size", "step"});
      rd.readDouble(g, "height_scan.foot_grid", "half_size", hs.foot_half_size, 0.0, 1.0);
      rd.readDouble(g, "height_scan.foot_grid", "step", hs.foot_step, 0.005, 1.0);
    }
    if (const YAML::Node g = h["ahead_grid"]; g.IsDefined()) {
      rd.checkKeys(g, "height_scan.ahead_grid", {"x", "y", "step"});
      rd.readRange(g, "height_scan.ahead_grid", "x", hs.ahead_x_min, hs.ahead_x_max);
      rd.readRange(g, "height_scan.ahead_grid", "y", hs.ahead_y_min, hs.ahead_y_max);
      rd.readDouble(g, "height_scan.ahead_grid", "step", hs.ahead_step, 0.005, 1.0);
    }
  }
  if (const YAML::Node l = root["lockstep"]; l.IsDefined()) {
    rd.checkKeys(l, "lockstep", {"timeout_s", "command_source", "ack_from"});
    if (const YAML::Node a = l["ack_from"]; a.IsDefined()) {
      if (!a.IsSequence()) rd.fail(a, "lockstep.ack_from", "expected a list of service names");
      for (size_t i = 0; i < a.size(); ++i) {
        if (!a[i].IsScalar() || a[i].Scalar().empty())
          rd.fail(a[i], "lockstep.ack_from[" + std::to_string(i) + "]", "expected a service name");
        sc.lockstep.ack_from.push_back(a[i].Scalar());
      }
    }
    rd.readDouble(l, "lockstep", "timeout_s", sc.lockstep.timeout_s, 0.0, 600.0, true);
    rd.readString(l, "lockstep", "command_source", sc.lockstep.command_source);
  }
  if (const YAML::Node r = root["realtime"]; r.IsDefined()) {
    rd.checkKeys(r, "realtime", {"command_deadline_ms", "grace_period_s", "fallback_damping"});
    double ms = sc.realtime.command_deadline_s * 1e3;
    rd.readDouble(r, "realtime", "command_deadline_ms", ms, 0.0, 10000.0, true);
    sc.realtime.command_deadline_s = ms * 1e-3;
    rd.readDouble(r, "realtime", "grace_period_s", sc.realtime.grace_period_s, 0.0, 60.0);
    rd.readDouble(r, "realtime", "fallback_damping", sc.realtime.fallback_damping, 0.0, 1000.0);
  }
  if (const YAML::Node l = root["log"]; l.IsDefined()) {
    rd.checkKeys(l, "log", {"enabled", "folder", "decimation"});
    rd.readBool(l, "log", "enabled", sc.log.enabled);
    rd.readString(l, "log", "folder", sc.log.folder);
    rd.readInt(l, "log", "decimation", sc.log.decimation, 1, 100000);
  }
  try {
    validate(sc.physics);
  } catch (const std::invalid_argument& e) {
    throw oneLineError(source_name + ": " + e.what());
  }
  return sc;
}

Scenario loadScenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw oneLineError(path + ": cannot open scenario file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseScenario(ss.str(), path);
}

Eigen::VectorXd initialConfiguration(const Scenario& sc, const Plant& plant) {
  const model::RobotModel& robot = plant.model().robot();
  Eigen::VectorXd q = robot.nominalConfiguration();
  for (const auto& [name, value] : sc.initial_pose.joints) {
    const auto j = robot.findJoint(name);
    if (!j)
      throw oneLineError(sc.source + ": initial_pose.joints." + name +
                          ": unknown joint (names are the URDF's, e.g. right_knee)");
    const double lo = robot.jointLowerLimits()(*j), hi = robot.jointUpperLimits()(*j);
    if (value < lo || value > hi)
      throw oneLineError(sc.source + ": initial_pose.joints." + name + " = " +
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
