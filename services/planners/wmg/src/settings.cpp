#include "stride/app/config.hpp"
#include "stride/planners/config.hpp"
#include "stride/wmg/wmg.hpp"

namespace stride::wmg {

WmgSettings loadWmgSettings(const std::filesystem::path& path) {
  WmgSettings s;
  const app::ConfigFile file(path.string());
  const app::ConfigNode c = file.root();
  c.read("T_st", s.T_st);
  c.read("T_tr", s.T_tr);
  c.read("samples_per_step", s.samples_per_step, 1, 16);
  c.read("N", s.N, 1, kMaxSamples);
  c.read("h", s.h);
  c.read("alpha", s.alpha);
  c.read("beta", s.beta);
  c.read("gamma", s.gamma);
  c.read("cop_half_width", s.cop_half_width);
  c.read("dc_max", s.dc_max);
  c.read("w_min", s.w_min);
  c.read("step_width", s.step_width);
  c.read("min_first_sample", s.min_first_sample);
  c.read("qp_max_iterations", s.qp_max_iterations, 1, 100000);
  c.read("qp_tolerance", s.qp_tolerance);
  c.read("rate_hz", s.rate_hz);
  c.read("use_external_force_estimate", s.use_external_force_estimate);
  file.finish();
  validateWmgSettings(s, path.string());
  return s;
}

void validateWmgSettings(const WmgSettings& s, const std::string& source) {
  using planners::requireSetting;
  requireSetting(s.T_st > 0.05 && s.T_st < 5.0, source, "T_st", s.T_st, "must be in (0.05, 5) s");
  requireSetting(s.T_tr >= 0.0 && s.T_tr < 0.5 * s.T_st, source, "T_tr", s.T_tr,
                 "must be in [0, T_st/2)");
  requireSetting(s.samples_per_step >= 1 && s.samples_per_step <= 16, source, "samples_per_step",
                 s.samples_per_step, "must be in [1, 16]");
  const int per_stance = s.samples_per_step + (s.T_tr > 0.0 ? 1 : 0);
  requireSetting(s.N >= per_stance && s.N <= kFootholds * per_stance && s.N <= kMaxSamples, source,
                 "N", s.N,
                 "must cover one stance and at most " + std::to_string(kFootholds) +
                     " (samples_per_step + 1 with a transition sample each)");
  requireSetting(s.h >= 0.0, source, "h", s.h, "must be >= 0 (0: the model's nominal height)");
  requireSetting(s.alpha > 0.0, source, "alpha", s.alpha, "must be > 0");
  requireSetting(s.beta > 0.0, source, "beta", s.beta, "must be > 0 (it fixes the footholds)");
  requireSetting(s.gamma > 0.0, source, "gamma", s.gamma,
                 "must be > 0 (the QP must be strictly convex)");
  requireSetting(s.cop_half_width >= 0.0 && s.cop_half_width < 0.05, source, "cop_half_width",
                 s.cop_half_width, "must be in [0, 0.05) m");
  requireSetting(s.dc_max.minCoeff() > 0.0, source, "dc_max", s.dc_max.minCoeff(), "must be > 0");
  requireSetting(s.w_min >= 0.0 && s.w_min < s.dc_max.y(), source, "w_min", s.w_min,
                 "must be in [0, dc_max[1])");
  requireSetting(s.step_width >= s.w_min && s.step_width <= s.dc_max.y(), source, "step_width",
                 s.step_width, "must be in [w_min, dc_max[1]]");
  requireSetting(s.min_first_sample >= 0.0 && s.min_first_sample < s.T_tr + 1e-3 + 0.5 * s.T_st,
                 source, "min_first_sample", s.min_first_sample, "must be >= 0 and short");
  requireSetting(s.qp_max_iterations > 0, source, "qp_max_iterations", s.qp_max_iterations,
                 "must be > 0");
  requireSetting(s.qp_tolerance > 0.0, source, "qp_tolerance", s.qp_tolerance, "must be > 0");
  requireSetting(s.rate_hz > 0.0 && s.rate_hz <= 1000.0, source, "rate_hz", s.rate_hz,
                 "must be in (0, 1000]");
}

}  // namespace stride::wmg
