#include "stride/mpc/settings.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <functional>
#include <map>
#include <sstream>

namespace stride::mpc {

namespace {

std::string describe(const YAML::Node& node) {
  std::ostringstream os;
  os << node;
  return os.str();
}

[[noreturn]] void fail(const std::string& file, const std::string& key, const std::string& value,
                       const std::string& why) {
  throw MpcConfigError(file + ": key '" + key + "' = '" + value + "': " + why);
}

double readDouble(const YAML::Node& node, const std::string& file, const std::string& key) {
  if (!node.IsScalar()) fail(file, key, describe(node), "expected a number");
  try {
    const double v = node.as<double>();
    if (!std::isfinite(v)) fail(file, key, describe(node), "expected a finite number");
    return v;
  } catch (const YAML::Exception&) {
    fail(file, key, describe(node), "expected a number");
  }
}

template <int Size>
Eigen::Matrix<double, Size, 1> readVector(const YAML::Node& node, const std::string& file,
                                          const std::string& key) {
  if (!node.IsSequence() || node.size() != static_cast<std::size_t>(Size)) {
    fail(file, key, describe(node), "expected a list of " + std::to_string(Size) + " numbers");
  }
  Eigen::Matrix<double, Size, 1> v;
  for (int i = 0; i < Size; ++i) {
    v(i) = readDouble(node[static_cast<std::size_t>(i)], file, key + "[" + std::to_string(i) + "]");
  }
  return v;
}

}  // namespace

MpcSettings loadMpcSettings(const std::filesystem::path& path) {
  const std::string file = path.string();
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    throw MpcConfigError(file + ": cannot open the MPC config file");
  } catch (const YAML::Exception& e) {
    throw MpcConfigError(file + ": malformed YAML: " + e.what());
  }
  MpcSettings s;
  if (root.IsNull()) return s;
  if (!root.IsMap())
    throw MpcConfigError(file + ": expected a map of MPC settings at the top level");

  using Reader = std::function<void(const YAML::Node&, const std::string&)>;
  const auto num = [&](double& out) {
    return Reader(
        [&out, &file](const YAML::Node& n, const std::string& k) { out = readDouble(n, file, k); });
  };
  const auto integer = [&](int& out) {
    return Reader([&out, &file](const YAML::Node& n, const std::string& k) {
      const double v = readDouble(n, file, k);
      if (v != std::floor(v)) fail(file, k, describe(n), "expected an integer");
      out = static_cast<int>(v);
    });
  };
  const auto vec3 = [&](Vec3& out) {
    return Reader([&out, &file](const YAML::Node& n, const std::string& k) {
      out = readVector<3>(n, file, k);
    });
  };
  const auto vec2 = [&](Vec2& out) {
    return Reader([&out, &file](const YAML::Node& n, const std::string& k) {
      out = readVector<2>(n, file, k);
    });
  };
  const std::map<std::string, Reader> readers = {
      {"T_s", num(s.T_s)},
      {"N", integer(s.N)},
      {"N_le", integer(s.N_le)},
      {"T_st", num(s.T_st)},
      {"Q_p", vec3(s.Q_p)},
      {"gamma_p", num(s.gamma_p)},
      {"Q_v", vec3(s.Q_v)},
      {"gamma_v", num(s.gamma_v)},
      {"Q_Theta", vec3(s.Q_Theta)},
      {"gamma_Theta", num(s.gamma_Theta)},
      {"Q_Theta_dot", vec3(s.Q_Theta_dot)},
      {"gamma_Theta_dot", num(s.gamma_Theta_dot)},
      {"R_F", vec3(s.R_F)},
      {"gamma_F", num(s.gamma_F)},
      {"R_m", vec3(s.R_m)},
      {"gamma_m", num(s.gamma_m)},
      {"R_c", vec3(s.R_c)},
      {"dc_max", vec2(s.dc_max)},
      {"dc_max_z", num(s.dc_max_z)},
      {"r_max", vec2(s.r_max)},
      {"M_b", num(s.M_b)},
      {"w_min", num(s.w_min)},
      {"mu", num(s.mu)},
      {"F_z_max", num(s.F_z_max)},
      {"h_c", num(s.h_c)},
      {"step_width", num(s.step_width)},
      {"foothold_reference", Reader([&s, &file](const YAML::Node& n, const std::string& k) {
         const std::string v = n.IsScalar() ? n.as<std::string>() : describe(n);
         if (v == "capture_point") {
           s.foothold_reference = FootholdReference::kCapturePoint;
         } else if (v == "hlip") {
           s.foothold_reference = FootholdReference::kHlip;
         } else {
           fail(file, k, v, "expected 'capture_point' or 'hlip'");
         }
       })},
      {"discretization", Reader([&s, &file](const YAML::Node& n, const std::string& k) {
         const std::string v = n.IsScalar() ? n.as<std::string>() : describe(n);
         if (v == "forward_euler") {
           s.discretization = Discretization::kForwardEuler;
         } else if (v == "zero_order_hold") {
           s.discretization = Discretization::kZeroOrderHold;
         } else {
           fail(file, k, v, "expected 'forward_euler' or 'zero_order_hold'");
         }
       })},
      {"disturbance_gain", num(s.disturbance_gain)},
      {"qp_max_iterations", integer(s.qp_max_iterations)},
      {"qp_tolerance", num(s.qp_tolerance)},
      {"warm_start", Reader([&s, &file](const YAML::Node& n, const std::string& k) {
         try {
           s.warm_start = n.as<bool>();
         } catch (const YAML::Exception&) {
           fail(file, k, describe(n), "expected true or false");
         }
       })},
      {"failure_dump_dir", Reader([&s, &file](const YAML::Node& n, const std::string& k) {
         if (!n.IsScalar()) fail(file, k, describe(n), "expected a path");
         s.failure_dump_dir = n.as<std::string>();
       })},
      {"max_failure_dumps", integer(s.max_failure_dumps)},
      {"rate_hz", num(s.rate_hz)},
      {"input_timeout_s", num(s.input_timeout_s)},
  };
  for (const auto& entry : root) {
    const std::string key = entry.first.as<std::string>();
    const auto it = readers.find(key);
    if (it == readers.end()) fail(file, key, describe(entry.second), "unknown key");
    it->second(entry.second, key);
  }
  validateMpcSettings(s, file);
  return s;
}

void validateMpcSettings(const MpcSettings& s, const std::string& source) {
  const auto require = [&](bool ok, const std::string& key, double value, const std::string& why) {
    if (!ok) {
      std::ostringstream os;
      os << value;
      fail(source, key, os.str(), why);
    }
  };
  require(s.T_s > 0.0, "T_s", s.T_s, "must be > 0");
  require(s.N >= 2 && s.N <= kMaxHorizon, "N", s.N, "must be in [2, 31]");
  require(s.N_le >= 0 && s.N_le < s.N, "N_le", s.N_le, "must be in [0, N)");
  require(s.T_st > s.T_s, "T_st", s.T_st, "must exceed T_s");
  for (const auto& [key, gamma] :
       {std::pair{"gamma_p", s.gamma_p}, std::pair{"gamma_v", s.gamma_v},
        std::pair{"gamma_Theta", s.gamma_Theta}, std::pair{"gamma_Theta_dot", s.gamma_Theta_dot},
        std::pair{"gamma_F", s.gamma_F}, std::pair{"gamma_m", s.gamma_m}}) {
    require(gamma > 0.0 && gamma <= 1.0, key, gamma, "a decay rate must be in (0, 1]");
  }
  for (const auto& [key, w] :
       {std::pair{"Q_p", s.Q_p}, std::pair{"Q_v", s.Q_v}, std::pair{"Q_Theta", s.Q_Theta},
        std::pair{"Q_Theta_dot", s.Q_Theta_dot}, std::pair{"R_F", s.R_F}, std::pair{"R_m", s.R_m},
        std::pair{"R_c", s.R_c}}) {
    require(w.minCoeff() >= 0.0, key, w.minCoeff(), "weights must be >= 0");
  }
  require(s.R_F.minCoeff() > 0.0, "R_F", s.R_F.minCoeff(), "force weights must be > 0");
  require(s.R_m.minCoeff() > 0.0, "R_m", s.R_m.minCoeff(), "moment weights must be > 0");
  require(s.dc_max.minCoeff() > 0.0, "dc_max", s.dc_max.minCoeff(), "must be > 0");
  require(s.dc_max_z > 0.0, "dc_max_z", s.dc_max_z, "must be > 0");
  require(s.r_max.minCoeff() > 0.0, "r_max", s.r_max.minCoeff(), "must be > 0");
  require(s.M_b > 0.0, "M_b", s.M_b, "must be > 0");
  require(s.w_min >= 0.0 && s.w_min < s.dc_max.y(), "w_min", s.w_min, "must be in [0, dc_max[1])");
  require(s.mu > 0.0, "mu", s.mu, "must be > 0");
  require(s.F_z_max > 0.0, "F_z_max", s.F_z_max, "must be > 0");
  require(s.h_c >= 0.0, "h_c", s.h_c, "must be >= 0 (0: the model's nominal height)");
  require(s.step_width >= 0.0, "step_width", s.step_width, "must be >= 0");
  require(s.disturbance_gain >= 0.0 && s.disturbance_gain <= 1.0, "disturbance_gain",
          s.disturbance_gain, "must be in [0, 1]");
  require(s.qp_max_iterations > 0, "qp_max_iterations", s.qp_max_iterations, "must be > 0");
  require(s.qp_tolerance > 0.0, "qp_tolerance", s.qp_tolerance, "must be > 0");
  require(s.rate_hz > 0.0 && s.rate_hz <= 1000.0, "rate_hz", s.rate_hz, "must be in (0, 1000]");
  require(s.input_timeout_s > 0.0, "input_timeout_s", s.input_timeout_s, "must be > 0");
  require(s.max_failure_dumps >= 0, "max_failure_dumps", s.max_failure_dumps, "must be >= 0");
}

}  // namespace stride::mpc
