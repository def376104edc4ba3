#include "stride/perception/terrain_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace stride::perception {

const char* toString(RegionRole role) { return role == RegionRole::kStance ? "stance" : "landing"; }

const char* toString(RegionSource source) {
  switch (source) {
    case RegionSource::kKinematics:
      return "kinematics";
    case RegionSource::kPlan:
      return "plan";
    case RegionSource::kNominalStep:
      return "nominal_step";
  }
  return "?";
}

TerrainEstimator::TerrainEstimator(const EstimatorSettings& settings)
    : settings_(settings),
      map_(settings.map),
      fitter_(settings.fit,
              SurfaceFitter::capacityFor(settings.fit.radius, settings.map.resolution)) {}

FuseStats TerrainEstimator::fuse(const ScanView& scan, const Eigen::Vector2d& map_center) {
  FuseStats stats;
  map_.recenter(map_center.x(), map_center.y());
  const int n = std::clamp(scan.count, 0, kMaxScanSamples);
  for (int i = 0; i < n; ++i) {
    const ScanSample& s = scan.samples[i];
    if (!s.valid) {
      ++stats.invalid;
      continue;
    }
    ++stats.valid;
    switch (map_.fuse(s.position.x(), s.position.y(), s.position.z(), scan.sim_time_ns)) {
      case FuseResult::kFused:
      case FuseResult::kNew:
        ++stats.fused;
        break;
      case FuseResult::kGated:
      case FuseResult::kReset:
        ++stats.gated;
        break;
      case FuseResult::kOutside:
        ++stats.outside;
        break;
      case FuseResult::kInvalid:
        ++stats.invalid;
        --stats.valid;
        break;
    }
  }
  return stats;
}

RegionPlane TerrainEstimator::fitRegion(const Region& region, std::int64_t t_ns, FitModel model) {
  RegionPlane out;
  out.region = region;
  out.radius = settings_.fit.radius;
  fitter_.clear();
  map_.forEachKnownNear(region.center.x(), region.center.y(), settings_.fit.radius,
                        [&](const MapCell& c) {
                          fitter_.add({c.x, c.y, c.height, map_.varianceAt(c, t_ns), c.stamp_ns});
                        });
  out.fit = fitter_.fit(region.center.x(), region.center.y(), model);
  return out;
}

void TerrainEstimator::fitRegions(const Region* regions, int count, std::int64_t t_ns,
                                  RegionPlane* out) {
  for (int k = 0; k < std::min(count, kMaxRegions); ++k)
    out[k] = fitRegion(regions[k], t_ns, settings_.fit.model);
}

void TerrainEstimator::gridGeometry(HeightGrid& grid) const {
  const int g = settings_.map.grid_factor;
  const double h = settings_.map.resolution;
  grid.rows = grid.cols = map_.size() / g;
  grid.resolution = g * h;
  grid.origin = Eigen::Vector2d((map_.originX() + 0.5 * g) * h, (map_.originY() + 0.5 * g) * h);
}

void TerrainEstimator::fillGrid(HeightGrid& grid) const {
  gridGeometry(grid);
  const int g = settings_.map.grid_factor;
  grid.height.fill(0.0F);
  grid.known.fill(false);
  for (int r = 0; r < grid.rows; ++r)
    for (int c = 0; c < grid.cols; ++c) {
      double top = -std::numeric_limits<double>::infinity();
      bool any = false;
      for (int i = 0; i < g; ++i)
        for (int j = 0; j < g; ++j) {
          const MapCell& cell = map_.cell(map_.originX() + r * g + i, map_.originY() + c * g + j);
          if (!cell.known) continue;
          any = true;
          top = std::max(top, cell.height);
        }
      const auto k = static_cast<std::size_t>(r * grid.cols + c);
      grid.known[k] = any;
      grid.height[k] = any ? static_cast<float>(top) : 0.0F;
    }
}

RegionPlane TerrainEstimator::truthPlane(const TerrainTruth& truth, const Region& region) const {
  RegionPlane out;
  out.region = region;
  out.radius = settings_.fit.radius;
  out.ground_truth = true;
  const double x = region.center.x(), y = region.center.y();
  if (!truth.hasGround(x, y)) return out;
  SurfaceFit& f = out.fit;
  f.valid = true;
  f.model = settings_.fit.model;
  f.height = truth.height(x, y);
  f.normal = truth.normal(x, y).normalized();
  f.gradient = Eigen::Vector2d(-f.normal.x(), -f.normal.y()) / f.normal.z();
  f.offset = f.normal.dot(Eigen::Vector3d(x, y, f.height));
  return out;
}

void TerrainEstimator::fillTruthGrid(const TerrainTruth& truth, HeightGrid& grid) const {
  gridGeometry(grid);
  const int g = settings_.map.grid_factor;
  const double h = settings_.map.resolution;
  grid.height.fill(0.0F);
  grid.known.fill(false);
  for (int r = 0; r < grid.rows; ++r)
    for (int c = 0; c < grid.cols; ++c) {
      double top = -std::numeric_limits<double>::infinity();
      bool any = false;
      for (int i = 0; i < g; ++i)
        for (int j = 0; j < g; ++j) {
          const double x = (map_.originX() + r * g + i + 0.5) * h;
          const double y = (map_.originY() + c * g + j + 0.5) * h;
          if (!truth.hasGround(x, y)) continue;
          any = true;
          top = std::max(top, truth.height(x, y));
        }
      const auto k = static_cast<std::size_t>(r * grid.cols + c);
      grid.known[k] = any;
      grid.height[k] = any ? static_cast<float>(top) : 0.0F;
    }
}

}  // namespace stride::perception
