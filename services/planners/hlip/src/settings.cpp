#include <yaml-cpp/yaml.h>

#include "stride/hlip/hlip.hpp"
#include "stride/planners/config.hpp"

namespace stride::hlip {

namespace {

planners::KeyReader vec2Key(const std::string& file, Vec2& out) {
  return [&out, file](const YAML::Node& n, const std::string& k) {
    if (!n.IsSequence() || n.size() != 2) {
      throw planners::ConfigError(file + ": key '" + k + "': expected a list of 2 numbers");
    }
    for (std::size_t i = 0; i < 2; ++i) {
      double v = 0.0;
      planners::numberKey(file, v)(n[i], k + "[" + std::to_string(i) + "]");
      out(static_cast<int>(i)) = v;
    }
  };
}

}  // namespace

HlipSettings loadHlipSettings(const std::filesystem::path& path) {
  HlipSettings s;
  const std::string file = path.string();
  Vec2 K = s.K_manual.transpose();
  bool have_K = false;
  planners::readConfigFile(
      path,
      {{"T_SSP", planners::numberKey(file, s.T_SSP)},
       {"T_DSP",
        [&file](const YAML::Node& n, const std::string& k) {
          double v = 0.0;
          planners::numberKey(file, v)(n, k);
          planners::requireSetting(
              v == 0.0, file, k, v,
              "only T_DSP = 0 (single support, the paper's gait) is supported");
        }},
       {"z0", planners::numberKey(file, s.z0)},
       {"step_width", planners::numberKey(file, s.step_width)},
       {"K",
        [&](const YAML::Node& n, const std::string& k) {
          if (n.IsScalar() && n.as<std::string>() == "deadbeat") {
            s.deadbeat = true;
            return;
          }
          vec2Key(file, K)(n, k);
          have_K = true;
        }},
       {"dc_max", vec2Key(file, s.dc_max)},
       {"w_min", planners::numberKey(file, s.w_min)},
       {"rate_hz", planners::numberKey(file, s.rate_hz)},
       {"use_external_force_estimate",
        planners::boolKey(file, s.use_external_force_estimate)}},
      "H-LIP");
  if (have_K) {
    s.deadbeat = false;
    s.K_manual = K.transpose();
  }
  validateHlipSettings(s, file);
  return s;
}

void validateHlipSettings(const HlipSettings& s, const std::string& source) {
  using planners::requireSetting;
  requireSetting(s.T_SSP > 0.05 && s.T_SSP < 5.0, source, "T_SSP", s.T_SSP,
                 "must be in (0.05, 5) s");
  requireSetting(s.z0 >= 0.0, source, "z0", s.z0, "must be >= 0 (0: the model's nominal height)");
  requireSetting(s.step_width >= 0.0, source, "step_width", s.step_width, "must be >= 0");
  requireSetting(s.dc_max.minCoeff() > 0.0, source, "dc_max", s.dc_max.minCoeff(), "must be > 0");
  requireSetting(s.w_min >= 0.0 && s.w_min < s.dc_max.y(), source, "w_min", s.w_min,
                 "must be in [0, dc_max[1])");
  requireSetting(s.rate_hz > 0.0 && s.rate_hz <= 1000.0, source, "rate_hz", s.rate_hz,
                 "must be in (0, 1000]");
  requireSetting(s.K_manual.allFinite(), source, "K", s.K_manual.norm(), "must be finite");
}

}  // namespace stride::hlip
