#include "stride/app/config.hpp"
#include "stride/hlip/hlip.hpp"
#include "stride/planners/config.hpp"

namespace stride::hlip {

HlipSettings loadHlipSettings(const std::filesystem::path& path) {
  HlipSettings s;
  const app::ConfigFile file(path.string());
  const app::ConfigNode c = file.root();
  c.read("T_SSP", s.T_SSP);
  double T_DSP = 0.0;
  c.read("T_DSP", T_DSP);
  if (T_DSP != 0.0)
    c.fail("T_DSP", "only T_DSP = 0 (single support, the paper's gait) is supported");
  c.read("z0", s.z0);
  c.read("step_width", s.step_width);
  if (c.has("K")) {
    // "deadbeat", or a list [K_p, K_v]
    std::string name;
    bool named = true;
    try {
      c.read("K", name);
    } catch (const app::ConfigError&) {
      named = false;
    }
    if (named) {
      if (name != "deadbeat") c.fail("K", "expected deadbeat or a list [K_p, K_v]");
      s.deadbeat = true;
    } else {
      Vec2 K = s.K_manual.transpose();
      c.read("K", K);
      s.deadbeat = false;
      s.K_manual = K.transpose();
    }
  }
  c.read("dc_max", s.dc_max);
  c.read("w_min", s.w_min);
  c.read("rate_hz", s.rate_hz);
  c.read("use_external_force_estimate", s.use_external_force_estimate);
  file.finish();
  validateHlipSettings(s, path.string());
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
