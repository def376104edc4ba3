#include "stride/perception/settings.hpp"

#include <stdexcept>
#include <string>

#include "stride/app/cli.hpp"
#include "stride/app/config.hpp"

namespace stride::perception {

namespace {

using app::Bounds;

PerceptionSettings readSettings(const app::ConfigFile& file) {
  const app::ConfigNode root = file.root();
  PerceptionSettings s;
  const app::ConfigNode map = root.child("map");
  ElevationMapSettings& m = s.estimator.map;
  map.read("resolution", m.resolution, Bounds::closed(0.005, 0.5));
  map.read("size", m.size, 8, 1024);
  map.read("grid_factor", m.grid_factor, 1, 16);
  map.read("sigma_m", m.sigma_measurement, Bounds::closed(1e-6, 1.0));
  map.read("sigma_p", m.sigma_process, Bounds::closed(0.0, 1.0));
  map.read("gate", m.gate, Bounds::closed(0.1, 100.0));
  map.read("reset_after", m.reset_after, 1, 1000);
  map.read("center_ahead", s.map_center_ahead, Bounds::closed(-2.0, 2.0));

  const app::ConfigNode fit = root.child("fit");
  SurfaceFitSettings& f = s.estimator.fit;
  fit.readEnum("model", f.model,
               {{"plane", FitModel::kPlane},
                {"quadratic", FitModel::kQuadratic},
                {"cubic", FitModel::kCubic}});
  fit.read("radius", f.radius, Bounds::closed(0.02, 0.5));
  fit.read("kernel_sigma", f.kernel_sigma, Bounds::closed(0.0, 1.0));
  fit.read("tukey_c", f.tukey_c, Bounds::closed(1.0, 20.0));
  fit.read("sigma_model", f.sigma_model, Bounds::closed(0.0, 0.1));
  fit.read("misfit_at_radius", f.misfit_at_radius, Bounds::closed(0.0, 0.1));
  fit.read("iterations", f.iterations, 1, 50);
  fit.read("min_support_curved", f.min_support_curved, 10, 100000);
  fit.read("min_support_plane", f.min_support_plane, 3, 100000);
  fit.read("slope_prior", f.slope_prior, Bounds::closed(1e-3, 1e3));
  fit.read("curvature_prior", f.curvature_prior, Bounds::closed(1e-3, 1e4));
  fit.read("cubic_prior", f.cubic_prior, Bounds::closed(1e-3, 1e6));

  const app::ConfigNode landing = root.child("landing");
  landing.read("step_length", s.landing.step_length, Bounds::closed(-1.0, 1.0));
  landing.read("step_width", s.landing.step_width, Bounds::closed(0.0, 1.0));
  landing.read("plan_timeout", s.landing.plan_timeout_s, Bounds::closed(0.0, 10.0));

  const app::ConfigNode health = root.child("health");
  health.read("scan_stale", s.health.scan_stale_s, Bounds::closed(0.01, 60.0));
  health.read("state_stale", s.health.state_stale_s, Bounds::closed(0.01, 60.0));
  health.read("period", s.health.period_s, Bounds::closed(0.05, 60.0));
  file.finish();

  // the cross-field rules (validate) say "map.size = 100: why"; name the key in the house format
  try {
    validate(s.estimator.map);
    validate(s.estimator.fit);
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    const std::string key = what.substr(0, what.find(' '));
    const std::string why = what.substr(what.find(": ") + 2);
    const auto dot = key.find('.');
    root.child(key.substr(0, dot)).fail(key.substr(dot + 1), why);
  }
  return s;
}

}  // namespace

PerceptionSettings loadPerceptionSettings(const std::string& path) {
  return readSettings(app::ConfigFile(path));
}

PerceptionSettings parsePerceptionSettings(const std::string& yaml_text,
                                           const std::string& source_name) {
  return readSettings(app::ConfigFile::fromString(yaml_text, source_name));
}

std::string defaultSettingsPath() { return app::configPath("perception.yaml"); }

}  // namespace stride::perception
