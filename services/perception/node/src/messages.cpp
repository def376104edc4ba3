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

interface::TerrainPlane toTerrainPlane(const RegionPlane& p) {
  const SurfaceFit& f = p.fit;
  interface::TerrainPlane out;
  out.normal = f.normal;
  out.offset = f.offset;
  out.center = Eigen::Vector3d(p.region.center.x(), p.region.center.y(), f.height);
  out.radius = p.radius;
  out.fit_rms = f.rms;
  out.support_count = static_cast<std::uint32_t>(std::max(0, f.support));
  out.role = toMsg(p.region.role);
  out.foot = static_cast<std::uint32_t>(p.region.foot);
  out.fit_model = toMsg(f.model, p.ground_truth);
  out.center_source = toMsg(p.region.source);
  out.outlier_count = static_cast<std::uint32_t>(std::max(0, f.outliers));
  out.normal_std = f.normal_std;
  out.oldest_sample = f.oldest_ns;
  out.newest_sample = f.newest_ns;
  return out;
}

void writeHeightGrid(const HeightGrid& grid, interface::TerrainEstimate& out) {
  out.grid_origin = grid.origin;
  out.grid_resolution = grid.resolution;
  out.grid_rows = grid.rows;
  out.grid_cols = grid.cols;
  out.grid_height = grid.height;
  out.grid_known = grid.known;
}

}  // namespace stride::perception
