#include "stride/perception/settings.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

namespace stride::perception {

namespace {

// One reader for the whole file: every key is looked up through it, so the keys that were never
// read at the end are the unknown ones.
class Reader {
 public:
  Reader(const YAML::Node& root, std::string origin) : root_(root), origin_(std::move(origin)) {}

  [[noreturn]] void fail(const YAML::Node& n, const std::string& key,
                         const std::string& why) const {
    std::ostringstream os;
    os << origin_;
    if (n.IsDefined() && n.Mark().line >= 0) os << ":" << n.Mark().line + 1;
    os << ": " << key << " = '" << show(n) << "': " << why;
    throw SettingsError(os.str());
  }

  static std::string show(const YAML::Node& n) {
    if (!n.IsDefined()) return "<missing>";
    if (n.IsScalar()) return n.Scalar();
    YAML::Emitter e;
    e << YAML::Flow << n;
    return e.c_str();
  }

  YAML::Node find(const std::string& key) {
    used_.insert(key);
    return lookup(root_, key);
  }

  // dotted keys address nested maps; const access never inserts (and a YAML::Node assignment
  // would write into the tree, hence the recursion)
  static YAML::Node lookup(const YAML::Node& node, const std::string& key) {
    if (!node.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const auto dot = key.find('.');
    const YAML::Node child = node[key.substr(0, dot)];
    if (dot == std::string::npos || !child.IsDefined()) return child;
    return lookup(child, key.substr(dot + 1));
  }

  void number(const std::string& key, double& out, double lo, double hi) {
    const YAML::Node n = find(key);
    if (!n.IsDefined()) return;
    if (!n.IsScalar()) fail(n, key, "expected a number");
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, key, "not a number");
    }
    if (!std::isfinite(v)) fail(n, key, "not finite");
    if (v < lo || v > hi) {
      std::ostringstream os;
      os << "out of range [" << lo << ", " << hi << "]";
      fail(n, key, os.str());
    }
    out = v;
  }

  void integer(const std::string& key, int& out, int lo, int hi) {
    double v = out;
    number(key, v, lo, hi);
    if (v != std::floor(v)) fail(find(key), key, "expected an integer");
    out = static_cast<int>(v);
  }

  void text(const std::string& key, std::string& out) {
    const YAML::Node n = find(key);
    if (!n.IsDefined()) return;
    if (!n.IsScalar()) fail(n, key, "expected a string");
    out = n.Scalar();
  }

  // every key of the file must have been read
  void rejectUnknown(const YAML::Node& node, const std::string& prefix) const {
    if (!node.IsMap()) return;
    for (const auto& kv : node) {
      const std::string key = prefix + kv.first.as<std::string>();
      if (kv.second.IsMap()) {
        bool any_leaf = false;
        for (const std::string& u : used_) any_leaf = any_leaf || u.rfind(key + ".", 0) == 0;
        if (!any_leaf) fail(kv.second, key, "unknown key");
        rejectUnknown(kv.second, key + ".");
      } else if (used_.count(key) == 0) {
        fail(kv.second, key, "unknown key");
      }
    }
  }

  const YAML::Node& root() const { return root_; }

 private:
  const YAML::Node root_;
  std::string origin_;
  std::set<std::string> used_;
};

}  // namespace

PerceptionSettings parsePerceptionSettings(const std::string& yaml_text,
                                           const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw SettingsError(source_name + ":" + std::to_string(e.mark.line + 1) +
                        ": not YAML: " + e.msg);
  }
  PerceptionSettings s;
  if (root.IsNull()) return s;
  if (!root.IsMap()) throw SettingsError(source_name + ": expected a map of settings at the top");
  Reader r(root, source_name);
  ElevationMapSettings& m = s.estimator.map;
  r.number("map.resolution", m.resolution, 0.005, 0.5);
  r.integer("map.size", m.size, 8, 1024);
  r.integer("map.grid_factor", m.grid_factor, 1, 16);
  r.number("map.sigma_m", m.sigma_measurement, 1e-6, 1.0);
  r.number("map.sigma_p", m.sigma_process, 0.0, 1.0);
  r.number("map.gate", m.gate, 0.1, 100.0);
  r.integer("map.reset_after", m.reset_after, 1, 1000);
  r.number("map.center_ahead", s.map_center_ahead, -2.0, 2.0);

  SurfaceFitSettings& f = s.estimator.fit;
  std::string model = toString(f.model);
  r.text("fit.model", model);
  try {
    f.model = fitModelFromString(model);
  } catch (const std::invalid_argument&) {
    r.fail(r.find("fit.model"), "fit.model", "expected plane, quadratic or cubic");
  }
  r.number("fit.radius", f.radius, 0.02, 0.5);
  r.number("fit.kernel_sigma", f.kernel_sigma, 0.0, 1.0);
  r.number("fit.tukey_c", f.tukey_c, 1.0, 20.0);
  r.number("fit.sigma_model", f.sigma_model, 0.0, 0.1);
  r.number("fit.misfit_at_radius", f.misfit_at_radius, 0.0, 0.1);
  r.integer("fit.iterations", f.iterations, 1, 50);
  r.integer("fit.min_support_curved", f.min_support_curved, 10, 100000);
  r.integer("fit.min_support_plane", f.min_support_plane, 3, 100000);
  r.number("fit.slope_prior", f.slope_prior, 1e-3, 1e3);
  r.number("fit.curvature_prior", f.curvature_prior, 1e-3, 1e4);
  r.number("fit.cubic_prior", f.cubic_prior, 1e-3, 1e6);

  r.number("landing.step_length", s.landing.step_length, -1.0, 1.0);
  r.number("landing.step_width", s.landing.step_width, 0.0, 1.0);
  r.number("landing.plan_timeout", s.landing.plan_timeout_s, 0.0, 10.0);

  r.number("health.scan_stale", s.health.scan_stale_s, 0.01, 60.0);
  r.number("health.state_stale", s.health.state_stale_s, 0.01, 60.0);
  r.number("health.period", s.health.period_s, 0.05, 60.0);
  r.rejectUnknown(root, "");

  // the cross-field rules (validate) name the key in the same form
  try {
    validate(s.estimator.map);
    validate(s.estimator.fit);
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();  // "map.size = 100: why"
    const std::string key = what.substr(0, what.find(' '));
    r.fail(r.find(key), key, what.substr(what.find(": ") + 2));
  }
  return s;
}

PerceptionSettings loadPerceptionSettings(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw SettingsError(path + ": cannot read the file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parsePerceptionSettings(ss.str(), path);
}

std::string defaultSettingsPath() {
  if (const char* dir = std::getenv("STRIDE_CONFIG_DIR"); dir && *dir)
    return std::string(dir) + "/perception.yaml";
  return std::string(STRIDE_PERCEPTION_CONFIG_DIR) + "/perception.yaml";
}

}  // namespace stride::perception
