#include "stride/wbc/settings.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace stride::wbc {

TscSettings TscSettings::paperDefaults() {
  TscSettings s;
  // Table II.
  s.K_P_t << 100, 100, 100, 10, 10, 20;
  s.K_D_t << 30, 30, 50, 50, 50, 50;
  s.K_P_sw << 350, 350, 560, 70, 70;
  s.K_D_sw << 10, 10, 17, 7, 7;
  // bent-knee stance: hip pitch −0.4, knee 0.9, ankle −0.45 rad; arms hanging.
  s.q_nominal.setZero();
  for (int leg = 0; leg < 2; ++leg) {
    s.q_nominal(5 * leg + 2) = -0.4;
    s.q_nominal(5 * leg + 3) = 0.9;
    s.q_nominal(5 * leg + 4) = -0.45;
  }
  return s;
}

namespace {

class Reader {
 public:
  Reader(const YAML::Node& root, std::string origin) : root_(root), origin_(std::move(origin)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& value,
                         const std::string& why) const {
    throw SettingsError(origin_ + ": key '" + key + "' value '" + value + "': " + why);
  }

  static std::string show(const YAML::Node& n) {
    if (!n.IsDefined()) return "<missing>";
    if (n.IsScalar()) return n.Scalar();
    std::ostringstream os;
    os << YAML::Dump(n);
    std::string s = os.str();
    for (char& c : s)
      if (c == '\n') c = ' ';
    return s;
  }

  double toDouble(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(key, show(n), "expected a number");
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, show(n), "not a number");
    }
    if (!std::isfinite(v)) fail(key, show(n), "not finite");
    return v;
  }

  YAML::Node find(const std::string& key) const { return lookup(root_, key); }

  // dotted keys address nested maps, e.g. "contact.mu"; const access never inserts
  static YAML::Node lookup(const YAML::Node& node, const std::string& key) {
    if (!node.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const auto dot = key.find('.');
    const YAML::Node child = node[key.substr(0, dot)];
    if (dot == std::string::npos || !child.IsDefined()) return child;
    return lookup(child, key.substr(dot + 1));
  }

  void scalar(const std::string& key, double& out, double lo, double hi) const {
    const YAML::Node n = find(key);
    if (!n.IsDefined()) return;
    const double v = toDouble(n, key);
    if (v < lo || v > hi) {
      std::ostringstream os;
      os << "out of range [" << lo << ", " << hi << "]";
      fail(key, show(n), os.str());
    }
    out = v;
  }

  void integer(const std::string& key, int& out, int lo, int hi) const {
    double v = out;
    scalar(key, v, lo, hi);
    if (v != std::floor(v)) fail(key, show(find(key)), "expected an integer");
    out = static_cast<int>(v);
  }

  void boolean(const std::string& key, bool& out) const {
    const YAML::Node n = find(key);
    if (!n.IsDefined()) return;
    if (!n.IsScalar()) fail(key, show(n), "expected true or false");
    const std::string& v = n.Scalar();
    if (v == "true") {
      out = true;
    } else if (v == "false") {
      out = false;
    } else {
      fail(key, v, "expected true or false");
    }
  }

  void text(const std::string& key, std::string& out) const {
    const YAML::Node n = find(key);
    if (!n.IsDefined()) return;
    if (!n.IsScalar()) fail(key, show(n), "expected a string");
    out = n.Scalar();
  }

  template <int N>
  void vector(const std::string& key, Eigen::Matrix<double, N, 1>& out, double lo,
              double hi) const {
    const YAML::Node n = find(key);
    if (!n.IsDefined()) return;
    if (!n.IsSequence() || static_cast<int>(n.size()) != N)
      fail(key, show(n), "expected a list of " + std::to_string(N) + " numbers");
    for (int i = 0; i < N; ++i) {
      const double v = toDouble(n[i], key + "[" + std::to_string(i) + "]");
      if (v < lo || v > hi) {
        std::ostringstream os;
        os << "entry " << i << " out of range [" << lo << ", " << hi << "]";
        fail(key, show(n), os.str());
      }
      out(i) = v;
    }
  }

  void rejectUnknown(const YAML::Node& node, const std::string& prefix,
                     std::initializer_list<const char*> known) const {
    if (!node.IsDefined() || node.IsNull()) return;
    if (!node.IsMap()) fail(prefix.empty() ? "<root>" : prefix, show(node), "expected a map");
    for (const auto& kv : node) {
      const std::string k = kv.first.as<std::string>();
      bool ok = false;
      for (const char* name : known) ok = ok || k == name;
      if (!ok) fail(prefix.empty() ? k : prefix + "." + k, show(kv.second), "unknown key");
    }
  }

  const YAML::Node& root() const { return root_; }

 private:
  YAML::Node root_;
  std::string origin_;
};

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

TscSettings parseTscSettings(const std::string& yaml_text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw SettingsError(origin + ": not valid YAML: " + e.what());
  }
  TscSettings s = TscSettings::paperDefaults();
  if (root.IsNull()) return s;
  const Reader r(root, origin);
  r.rejectUnknown(root, "", {"K_P_t",
                             "K_D_t",
                             "K_P_sw",
                             "K_D_sw",
                             "K_P_q",
                             "K_D_q",
                             "K_D_CM",
                             "Q_t",
                             "Q_sw",
                             "Q_q",
                             "Q_qdd",
                             "Q_CM",
                             "R_tau",
                             "R_u",
                             "qdd_max",
                             "contact",
                             "swing",
                             "safety",
                             "q_nominal",
                             "arm_swing_gain",
                             "standing_com_height",
                             "qp"});
  const YAML::Node& c = root;
  r.rejectUnknown(c["contact"], "contact", {"mu", "F_z_max", "roll_free"});
  r.rejectUnknown(c["swing"], "swing", {"height"});
  r.rejectUnknown(c["safety"], "safety",
                  {"state_stale_s", "damping_kd", "qp_dump_dir", "max_qp_dumps"});
  r.rejectUnknown(c["qp"], "qp", {"solver", "max_iterations", "tolerance"});

  r.vector("K_P_t", s.K_P_t, 0.0, 1e6);
  r.vector("K_D_t", s.K_D_t, 0.0, 1e6);
  r.vector("K_P_sw", s.K_P_sw, 0.0, 1e6);
  r.vector("K_D_sw", s.K_D_sw, 0.0, 1e6);
  r.scalar("K_P_q", s.K_P_q, 0.0, 1e6);
  r.scalar("K_D_q", s.K_D_q, 0.0, 1e6);
  r.scalar("K_D_CM", s.K_D_CM, 0.0, 1e6);
  r.scalar("Q_t", s.Q_t, 0.0, 1e6);
  r.scalar("Q_sw", s.Q_sw, 0.0, 1e6);
  r.scalar("Q_q", s.Q_q, 0.0, 1e6);
  r.scalar("Q_qdd", s.Q_qdd, 1e-12, 1e6);  // keeps the Hessian positive definite in q̈
  r.scalar("Q_CM", s.Q_CM, 0.0, 1e6);
  r.scalar("R_tau", s.R_tau, 1e-14, 1e6);
  r.scalar("R_u", s.R_u, 1e-12, 1e6);
  r.scalar("qdd_max", s.qdd_max, 1e-3, 1e6);
  r.scalar("contact.mu", s.contact.mu, 1e-3, 10.0);
  r.scalar("contact.F_z_max", s.contact.F_z_max, 1e-3, 1e6);
  r.boolean("contact.roll_free", s.contact.roll_free);
  r.scalar("swing.height", s.swing.height, 0.0, 1.0);
  r.scalar("safety.state_stale_s", s.safety.state_stale_s, 1e-4, 60.0);
  r.scalar("safety.damping_kd", s.safety.damping_kd, 0.0, 1e4);
  r.text("safety.qp_dump_dir", s.safety.qp_dump_dir);
  r.integer("safety.max_qp_dumps", s.safety.max_qp_dumps, 0, 1000000);
  if (r.find("q_nominal").IsDefined()) {
    r.vector("q_nominal", s.q_nominal, -kInf, kInf);
    s.q_nominal_from_model = false;
  }
  r.scalar("arm_swing_gain", s.arm_swing_gain, -10.0, 10.0);
  r.scalar("standing_com_height", s.standing_com_height, -kInf, 5.0);
  {
    std::string solver =
        s.qp_solver == TscSettings::QpSolver::kActiveSet ? "active_set" : "interior_point";
    r.text("qp.solver", solver);
    if (solver == "active_set") {
      s.qp_solver = TscSettings::QpSolver::kActiveSet;
    } else if (solver == "interior_point") {
      s.qp_solver = TscSettings::QpSolver::kInteriorPoint;
    } else {
      r.fail("qp.solver", solver, "expected active_set or interior_point");
    }
  }
  r.integer("qp.max_iterations", s.qp_max_iterations, 1, 1000000);
  r.scalar("qp.tolerance", s.qp_tolerance, 1e-14, 1.0);
  return s;
}

TscSettings loadTscSettings(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw SettingsError(path + ": cannot open the settings file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parseTscSettings(buffer.str(), path);
}

}  // namespace stride::wbc
