// The estimator along a walking path against the plant's analytic terrain: per scan, the map
// fuses the scan and the planes of the stance foot's region and of the next foothold are compared
// with the terrain's tangent plane there (normal angle, height at the foothold).
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "stride/perception/terrain_estimator.hpp"
#include "stride/plant/terrain.hpp"
#include "walk_scan.hpp"  // services/perception/tools

namespace stride::perception::testing {

using walk::robotModel;
using walk::WalkingScanner;
using walk::WalkSettings;

struct Errors {
  std::vector<double> normal_deg, height_mm, rms_mm;
  int missing{0};  // regions without a plane
  void add(const SurfaceFit& fit, const Eigen::Vector3d& n_true, double h_true) {
    if (!fit.valid) {
      ++missing;
      return;
    }
    normal_deg.push_back(std::acos(std::clamp(fit.normal.dot(n_true), -1.0, 1.0)) * 180.0 / M_PI);
    height_mm.push_back(1e3 * std::abs(fit.height - h_true));
    rms_mm.push_back(1e3 * fit.rms);
  }
  static double quantile(std::vector<double> v, double q) {
    if (v.empty()) return NAN;
    const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    return v[k];
  }
  double medianNormal() const { return quantile(normal_deg, 0.5); }
  double medianHeight() const { return quantile(height_mm, 0.5); }
  int count() const { return static_cast<int>(normal_deg.size()); }
};

/// The plane the estimator would find with perfect data: its own fit (same model, radius and
/// distance weights, not robust) to the surface the scanner sees, the plant's collision geometry,
/// ray-cast every 5 mm over the region. On a smooth terrain it is the tangent plane up to the
/// model's truncation error; on the rough patches it is the region's mean plane, which is what a
/// fit at the region's scale can see (the analytic normal there is vertical on a block and a
/// finite difference across a step, and the heightfield turns each step into a 2 cm ramp).
inline SurfaceFit denseTruthFit(const plant::Plant& plant, const Eigen::Vector2d& c,
                                const SurfaceFitSettings& settings, FitModel model) {
  SurfaceFitSettings s = settings;
  s.tukey_c = 20.0;  // no robust rejection
  s.min_support_curved = 10;
  const double step = 0.005;
  SurfaceFitter fitter(s, SurfaceFitter::capacityFor(s.radius, step));
  for (double dx = -s.radius; dx <= s.radius + 1e-9; dx += step)
    for (double dy = -s.radius; dy <= s.radius + 1e-9; dy += step) {
      if (dx * dx + dy * dy > s.radius * s.radius) continue;
      const double x = c.x() + dx, y = c.y() + dy;
      const auto hit = plant.castRay({x, y, 5.0}, {0.0, 0.0, -1.0}, 10.0);
      if (hit) fitter.add({x, y, hit->point.z(), 1e-6, 0});
    }
  return fitter.fit(c.x(), c.y(), model);
}

struct WalkResult {
  Errors stance, landing;
  Errors stance_vs_dense, landing_vs_dense;  // against denseTruthFit
  int scans{0};
  bool finite{true};  // every plane and every known cell finite
};

/// Walks the path, fusing every scan; `evaluate(x)` says whether a foothold at x is scored.
inline WalkResult walkAndScore(const plant::Terrain& terrain, const WalkSettings& walk,
                               const EstimatorSettings& estimator_settings, FitModel model,
                               const std::function<bool(const Eigen::Vector2d&)>& evaluate,
                               double map_center_ahead = 0.3) {
  WalkResult result;
  WalkingScanner scanner(robotModel(), terrain, walk);
  TerrainEstimator estimator(estimator_settings);
  while (scanner.advance()) {
    ++result.scans;
    const Eigen::Vector3d base = scanner.basePosition();
    estimator.fuse(scanner.scan(), base.head<2>() + Eigen::Vector2d(map_center_ahead, 0.0));
    const std::int64_t t = scanner.scan().sim_time_ns;
    const int stance = scanner.stanceFoot();
    const Region stance_region{stance, RegionRole::kStance, RegionSource::kKinematics,
                               scanner.soleXY(stance)};
    const Region landing_region{scanner.swingFoot(), RegionRole::kLanding, RegionSource::kPlan,
                                scanner.nextFoothold()};
    for (const Region& region : {stance_region, landing_region}) {
      if (!evaluate(region.center)) continue;
      const RegionPlane p = estimator.fitRegion(region, t, model);
      if (p.fit.valid && !(p.fit.normal.allFinite() && std::isfinite(p.fit.offset) &&
                           std::isfinite(p.fit.height) && std::isfinite(p.fit.rms)))
        result.finite = false;
      const Eigen::Vector2d& c = region.center;
      const bool stance_role = region.role == RegionRole::kStance;
      (stance_role ? result.stance : result.landing)
          .add(p.fit, terrain.normal(c.x(), c.y()), terrain.height(c.x(), c.y()));
      const SurfaceFit dense = denseTruthFit(scanner.plant(), c, estimator_settings.fit, model);
      (stance_role ? result.stance_vs_dense : result.landing_vs_dense)
          .add(p.fit, dense.normal, dense.height);
    }
  }
  return result;
}

}  // namespace stride::perception::testing
