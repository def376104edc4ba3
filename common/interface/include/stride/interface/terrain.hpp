// Perception's output as the planners and the controller use it (msg::TerrainEstimate <->
// TerrainEstimate): planes for the footstep constraint (the paper's eq. (10), A_P c = b_P) and a
// coarse local height grid with a known-cell mask.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>

#include "stride/interface/time.hpp"
#include "stride/msg/messages.hpp"

namespace stride::interface {

inline constexpr int kMaxTerrainPlanes = 4;
inline constexpr int kTerrainGridCells = 1024;  // up to 32 x 32

struct TerrainPlane {
  Eigen::Vector3d normal{Eigen::Vector3d::UnitZ()};  // A_P, unit, z > 0
  double offset{0.0};                                // b_P: normal · p = offset on the plane
  Eigen::Vector3d center{Eigen::Vector3d::Zero()};   // centre of the region it was fitted on
  double radius{0.0};
  double fit_rms{0.0};
  std::uint32_t support_count{0};
  // what the region is for and how the plane was found (docs/perception.md)
  msg::TerrainRegionRole role{msg::TerrainRegionRole::TERRAIN_REGION_STANCE};
  std::uint32_t foot{0};
  msg::TerrainFitModel fit_model{msg::TerrainFitModel::TERRAIN_FIT_QUADRATIC};
  msg::TerrainRegionSource center_source{msg::TerrainRegionSource::TERRAIN_SOURCE_KINEMATICS};
  std::uint32_t outlier_count{0};
  double normal_std{0.0};  // rad
  TimeNs oldest_sample{0}, newest_sample{0};

  /// The horizontal plane through height z.
  [[nodiscard]] static TerrainPlane flat(double z);
  /// The height of the plane above (x, y).
  [[nodiscard]] double heightAt(double x, double y) const;
  /// A unit normal with z > 0.1 and a finite offset.
  [[nodiscard]] bool usable() const;
};

struct TerrainEstimate {
  TimeNs t{0};  // sim time of the newest scan it used
  int plane_count{0};
  std::array<TerrainPlane, kMaxTerrainPlanes> planes{};
  Eigen::Vector2d grid_origin{Eigen::Vector2d::Zero()};  // x, y of the centre of cell (0, 0)
  double grid_resolution{0.0};
  int grid_rows{0};  // along x
  int grid_cols{0};  // along y
  std::array<float, kTerrainGridCells> grid_height{};
  std::array<bool, kTerrainGridCells> grid_known{};
  std::uint64_t scan_seq{0};  // the newest HeightScan fused
  std::uint64_t scans_fused{0};
  TimeNs state_t{0};         // sim time of the RobotState that placed the regions
  bool ground_truth{false};  // from the plant's terrain (A/B experiments only)
  // lockstep: the tick of the scan fused last, and the tick of the next scan (0: realtime)
  std::uint64_t scan_tick{0};
  std::uint64_t next_scan_tick{0};

  /// The usable plane whose region centre is nearest to `near` in (x, y).
  [[nodiscard]] std::optional<TerrainPlane> planeNear(const Eigen::Vector3d& near) const;
  /// The grid height at (x, y) when that cell is known.
  [[nodiscard]] std::optional<double> gridHeight(double x, double y) const;
};

void readTerrainEstimate(const msg::TerrainEstimate& in, TerrainEstimate& out);
/// Fills every field but header.seq, header.wall_time_ns and header.source_id.
void writeTerrainEstimate(const TerrainEstimate& in, msg::TerrainEstimate& out);

}  // namespace stride::interface
