#include "stride/perception/messages.hpp"

#include <algorithm>
#include <cmath>

namespace stride::perception {

msg::TerrainRegionRole toMsg(RegionRole role) {
  return role == RegionRole::kStance ? msg::TerrainRegionRole::TERRAIN_REGION_STANCE
                                     : msg::TerrainRegionRole::TERRAIN_REGION_LANDING;
}

msg::TerrainRegionSource toMsg(RegionSource source) {
  switch (source) {
    case RegionSource::kKinematics:
      return msg::TerrainRegionSource::TERRAIN_SOURCE_KINEMATICS;
    case RegionSource::kPlan:
      return msg::TerrainRegionSource::TERRAIN_SOURCE_PLAN;
    case RegionSource::kNominalStep:
      return msg::TerrainRegionSource::TERRAIN_SOURCE_NOMINAL_STEP;
  }
  return msg::TerrainRegionSource::TERRAIN_SOURCE_KINEMATICS;
}

msg::TerrainFitModel toMsg(FitModel model, bool ground_truth) {
  if (ground_truth) return msg::TerrainFitModel::TERRAIN_FIT_GROUND_TRUTH;
  switch (model) {
    case FitModel::kPlane:
      return msg::TerrainFitModel::TERRAIN_FIT_PLANE;
    case FitModel::kQuadratic:
      return msg::TerrainFitModel::TERRAIN_FIT_QUADRATIC;
    case FitModel::kCubic:
      return msg::TerrainFitModel::TERRAIN_FIT_CUBIC;
  }
  return msg::TerrainFitModel::TERRAIN_FIT_PLANE;
}

RegionRole fromMsg(msg::TerrainRegionRole role) {
  return role == msg::TerrainRegionRole::TERRAIN_REGION_STANCE ? RegionRole::kStance
                                                               : RegionRole::kLanding;
}

RegionSource fromMsg(msg::TerrainRegionSource source) {
  switch (source) {
    case msg::TerrainRegionSource::TERRAIN_SOURCE_KINEMATICS:
      return RegionSource::kKinematics;
    case msg::TerrainRegionSource::TERRAIN_SOURCE_PLAN:
      return RegionSource::kPlan;
    case msg::TerrainRegionSource::TERRAIN_SOURCE_NOMINAL_STEP:
      return RegionSource::kNominalStep;
  }
  return RegionSource::kKinematics;
}

ScanView readHeightScan(const msg::HeightScan& in,
                        std::array<ScanSample, kMaxScanSamples>& buffer) {
  ScanView view;
  view.sim_time_ns = in.header.sim_time_ns;
  view.sensor_position =
      Eigen::Vector3d(in.sensor_position[0], in.sensor_position[1], in.sensor_position[2]);
  view.count = static_cast<int>(std::min<std::size_t>(in.sample_count, in.samples.size()));
  for (int i = 0; i < view.count; ++i) {
    const msg::HeightSample& s = in.samples[static_cast<std::size_t>(i)];
    ScanSample& b = buffer[static_cast<std::size_t>(i)];
    b.position = Eigen::Vector3d(s.position[0], s.position[1], s.position[2]);
    b.valid = s.valid && b.position.allFinite();
  }
  view.samples = buffer.data();
  return view;
}

void writeTerrainPlane(const RegionPlane& p, msg::TerrainPlane& out) {
  const SurfaceFit& f = p.fit;
  for (int i = 0; i < 3; ++i) out.normal[static_cast<std::size_t>(i)] = f.normal(i);
  out.offset = f.offset;
  out.center = {p.region.center.x(), p.region.center.y(), f.height};
  out.radius = p.radius;
  out.fit_rms = f.rms;
  out.support_count = static_cast<std::uint32_t>(std::max(0, f.support));
  out.role = toMsg(p.region.role);
  out.foot = static_cast<std::uint32_t>(p.region.foot);
  out.fit_model = toMsg(f.model, p.ground_truth);
  out.center_source = toMsg(p.region.source);
  out.outlier_count = static_cast<std::uint32_t>(std::max(0, f.outliers));
  out.normal_std = f.normal_std;
  out.oldest_sample_ns = f.oldest_ns;
  out.newest_sample_ns = f.newest_ns;
}

void writeHeightGrid(const HeightGrid& grid, msg::TerrainEstimate& out) {
  out.grid_origin = {grid.origin.x(), grid.origin.y()};
  out.grid_resolution = grid.resolution;
  out.grid_rows = static_cast<std::uint32_t>(grid.rows);
  out.grid_cols = static_cast<std::uint32_t>(grid.cols);
  out.grid_height = grid.height;
  out.grid_known = grid.known;
}

TerrainSnapshot readTerrainEstimate(const msg::TerrainEstimate& in) {
  TerrainSnapshot snap;
  snap.valid = true;
  snap.scan_time_ns = in.header.sim_time_ns;
  snap.state_time_ns = in.state_sim_time_ns;
  snap.ground_truth = in.ground_truth;
  const auto n = std::min<std::size_t>(in.plane_count, in.planes.size());
  for (std::size_t k = 0; k < n; ++k) {
    const msg::TerrainPlane& p = in.planes[k];
    const Eigen::Vector3d normal(p.normal[0], p.normal[1], p.normal[2]);
    const bool role_ok = static_cast<std::uint32_t>(p.role) < msg::kTerrainRegionRoleCount;
    const bool source_ok =
        static_cast<std::uint32_t>(p.center_source) < msg::kTerrainRegionSourceCount;
    const bool model_ok = static_cast<std::uint32_t>(p.fit_model) < msg::kTerrainFitModelCount;
    if (!normal.allFinite() || std::abs(normal.norm() - 1.0) > 1e-6 || !(normal.z() > 0.0) ||
        !std::isfinite(p.offset) || p.foot > 1 || !role_ok || !source_ok || !model_ok)
      continue;
    PlaneEntry& e = snap.planes[static_cast<std::size_t>(snap.count++)];
    e.region.foot = static_cast<int>(p.foot);
    e.region.role = fromMsg(p.role);
    e.region.source = fromMsg(p.center_source);
    e.region.center = Eigen::Vector2d(p.center[0], p.center[1]);
    e.plane.normal = normal;
    e.plane.offset = p.offset;
    e.center = Eigen::Vector3d(p.center[0], p.center[1], p.center[2]);
    e.radius = p.radius;
    e.fit_rms = p.fit_rms;
    e.support = static_cast<int>(p.support_count);
    e.outliers = static_cast<int>(p.outlier_count);
    e.normal_std = p.normal_std;
    e.ground_truth = p.fit_model == msg::TerrainFitModel::TERRAIN_FIT_GROUND_TRUTH;
    e.model = p.fit_model == msg::TerrainFitModel::TERRAIN_FIT_CUBIC       ? FitModel::kCubic
              : p.fit_model == msg::TerrainFitModel::TERRAIN_FIT_QUADRATIC ? FitModel::kQuadratic
                                                                           : FitModel::kPlane;
    e.oldest_ns = p.oldest_sample_ns;
    e.newest_ns = p.newest_sample_ns;
  }
  return snap;
}

}  // namespace stride::perception
