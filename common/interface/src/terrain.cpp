#include "stride/interface/terrain.hpp"

#include <algorithm>
#include <cmath>

namespace stride::interface {

TerrainPlane TerrainPlane::flat(double z) {
  TerrainPlane p;
  p.normal = Eigen::Vector3d::UnitZ();
  p.offset = z;
  return p;
}

double TerrainPlane::heightAt(double x, double y) const {
  return (offset - normal.x() * x - normal.y() * y) / normal.z();
}

bool TerrainPlane::usable() const {
  return normal.allFinite() && std::isfinite(offset) && std::abs(normal.norm() - 1.0) <= 1e-3 &&
         normal.z() > 0.1;
}

std::optional<TerrainPlane> TerrainEstimate::planeNear(const Eigen::Vector3d& near) const {
  std::optional<TerrainPlane> best;
  double best_distance = 0.0;
  for (int i = 0; i < std::min(plane_count, kMaxTerrainPlanes); ++i) {
    const TerrainPlane& p = planes[static_cast<std::size_t>(i)];
    if (!p.usable()) continue;
    const double d = (p.center - near).head<2>().norm();
    if (!best || d < best_distance) {
      best = p;
      best_distance = d;
    }
  }
  return best;
}

std::optional<double> TerrainEstimate::gridHeight(double x, double y) const {
  if (!(grid_resolution > 0.0) || grid_rows <= 0 || grid_cols <= 0) return std::nullopt;
  // grid_origin is the centre of cell (0, 0) (IDL TerrainEstimate)
  const int r = static_cast<int>(std::floor((x - grid_origin.x()) / grid_resolution + 0.5));
  const int c = static_cast<int>(std::floor((y - grid_origin.y()) / grid_resolution + 0.5));
  if (r < 0 || c < 0 || r >= grid_rows || c >= grid_cols) return std::nullopt;
  const auto i = static_cast<std::size_t>(r * grid_cols + c);
  if (i >= grid_known.size() || !grid_known[i]) return std::nullopt;
  return static_cast<double>(grid_height[i]);
}

void readTerrainEstimate(const msg::TerrainEstimate& in, TerrainEstimate& out) {
  out.t = in.header.sim_time_ns;
  out.plane_count = static_cast<int>(std::min<std::uint32_t>(in.plane_count, kMaxTerrainPlanes));
  for (int i = 0; i < kMaxTerrainPlanes; ++i) {
    const msg::TerrainPlane& a = in.planes[static_cast<std::size_t>(i)];
    TerrainPlane& b = out.planes[static_cast<std::size_t>(i)];
    b.normal = {a.normal[0], a.normal[1], a.normal[2]};
    b.offset = a.offset;
    b.center = {a.center[0], a.center[1], a.center[2]};
    b.radius = a.radius;
    b.fit_rms = a.fit_rms;
    b.support_count = a.support_count;
    b.role = a.role;
    b.foot = a.foot;
    b.fit_model = a.fit_model;
    b.center_source = a.center_source;
    b.outlier_count = a.outlier_count;
    b.normal_std = a.normal_std;
    b.oldest_sample = a.oldest_sample_ns;
    b.newest_sample = a.newest_sample_ns;
  }
  out.grid_origin = {in.grid_origin[0], in.grid_origin[1]};
  out.grid_resolution = in.grid_resolution;
  out.grid_rows = static_cast<int>(std::min<std::uint32_t>(in.grid_rows, 32));
  out.grid_cols = static_cast<int>(std::min<std::uint32_t>(in.grid_cols, 32));
  out.grid_height = in.grid_height;
  out.grid_known = in.grid_known;
  out.scan_seq = in.scan_seq;
  out.scans_fused = in.scans_fused;
  out.state_t = in.state_sim_time_ns;
  out.ground_truth = in.ground_truth;
  out.scan_tick = in.scan_tick;
  out.next_scan_tick = in.next_scan_tick;
}

void writeTerrainEstimate(const TerrainEstimate& in, msg::TerrainEstimate& out) {
  out.header.sim_time_ns = in.t;
  out.plane_count = static_cast<std::uint32_t>(std::clamp(in.plane_count, 0, kMaxTerrainPlanes));
  for (int i = 0; i < kMaxTerrainPlanes; ++i) {
    const TerrainPlane& a = in.planes[static_cast<std::size_t>(i)];
    msg::TerrainPlane& b = out.planes[static_cast<std::size_t>(i)];
    b.normal = {a.normal.x(), a.normal.y(), a.normal.z()};
    b.offset = a.offset;
    b.center = {a.center.x(), a.center.y(), a.center.z()};
    b.radius = a.radius;
    b.fit_rms = a.fit_rms;
    b.support_count = a.support_count;
    b.role = a.role;
    b.foot = a.foot;
    b.fit_model = a.fit_model;
    b.center_source = a.center_source;
    b.outlier_count = a.outlier_count;
    b.normal_std = a.normal_std;
    b.oldest_sample_ns = a.oldest_sample;
    b.newest_sample_ns = a.newest_sample;
  }
  out.grid_origin = {in.grid_origin.x(), in.grid_origin.y()};
  out.grid_resolution = in.grid_resolution;
  out.grid_rows = static_cast<std::uint32_t>(std::clamp(in.grid_rows, 0, 32));
  out.grid_cols = static_cast<std::uint32_t>(std::clamp(in.grid_cols, 0, 32));
  out.grid_height = in.grid_height;
  out.grid_known = in.grid_known;
  out.scan_seq = in.scan_seq;
  out.scans_fused = in.scans_fused;
  out.state_sim_time_ns = in.state_t;
  out.ground_truth = in.ground_truth;
  out.scan_tick = in.scan_tick;
  out.next_scan_tick = in.next_scan_tick;
}

}  // namespace stride::interface
