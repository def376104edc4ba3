// The terrain estimator: the elevation map plus the plane fits of the foothold regions, in neutral
// types (no messages, no bus). One update is fuse(scan) then fitRegions(regions) then fillGrid:
// what the service does per HeightScan, and what bench_perception times.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "stride/perception/elevation_map.hpp"
#include "stride/perception/surface_fit.hpp"

namespace stride::perception {

inline constexpr int kMaxRegions = 4;        // TerrainEstimate.planes
inline constexpr int kMaxScanSamples = 512;  // HeightScan.samples
inline constexpr int kMaxGridSide = 32;      // TerrainEstimate grid rows and cols

/// What a region is for (IDL TerrainRegionRole).
enum class RegionRole : std::uint8_t { kStance, kLanding };
/// Where its centre came from (IDL TerrainRegionSource).
enum class RegionSource : std::uint8_t { kKinematics, kPlan, kNominalStep };
const char* toString(RegionRole role);
const char* toString(RegionSource source);

struct Region {
  int foot{0};  // 0 right, 1 left
  RegionRole role{RegionRole::kStance};
  RegionSource source{RegionSource::kKinematics};
  Eigen::Vector2d center{Eigen::Vector2d::Zero()};  // foothold x, y in W
};

struct ScanSample {
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};  // hit point in W
  bool valid{false};
};

/// One HeightScan in neutral form; samples points at `count` entries.
struct ScanView {
  std::int64_t sim_time_ns{0};
  Eigen::Vector3d sensor_position{Eigen::Vector3d::Zero()};
  int count{0};
  const ScanSample* samples{nullptr};
};

struct FuseStats {
  int valid{0};    // valid samples in the scan
  int fused{0};    // fused into a known cell or made a cell known
  int gated{0};    // not fused (Mahalanobis gate), incl. cell resets
  int outside{0};  // outside the map window
  int invalid{0};  // flagged invalid (dropout) or not finite
};

/// A plane for one region. fit.valid is false when the region had too little data.
struct RegionPlane {
  Region region{};
  double radius{0.0};
  bool ground_truth{false};
  SurfaceFit fit{};
};

/// The coarse height grid of TerrainEstimate: rows along x, cols along y, row-major.
struct HeightGrid {
  Eigen::Vector2d origin{Eigen::Vector2d::Zero()};  // centre of cell (0, 0), W
  double resolution{0.0};
  int rows{0}, cols{0};
  std::array<float, kMaxGridSide * kMaxGridSide> height{};  // highest fused cell, 0 if unknown
  std::array<bool, kMaxGridSide * kMaxGridSide> known{};
};

/// The plant's analytic terrain, for the A/B mode only (the estimator never needs it).
class TerrainTruth {
 public:
  virtual ~TerrainTruth() = default;
  virtual bool hasGround(double x, double y) const = 0;
  virtual double height(double x, double y) const = 0;
  virtual Eigen::Vector3d normal(double x, double y) const = 0;
};

struct EstimatorSettings {
  ElevationMapSettings map{};
  SurfaceFitSettings fit{};
};

class TerrainEstimator {
 public:
  explicit TerrainEstimator(const EstimatorSettings& settings);

  const EstimatorSettings& settings() const { return settings_; }
  const ElevationMap& map() const { return map_; }
  ElevationMap& map() { return map_; }

  /// Moves the map window to map_center, then fuses the scan's valid samples at its sim time.
  FuseStats fuse(const ScanView& scan, const Eigen::Vector2d& map_center);
  /// One plane per region from the map at sim time t_ns (out has room for count planes).
  void fitRegions(const Region* regions, int count, std::int64_t t_ns, RegionPlane* out);
  /// The plane of one region (also used by tests to compare models).
  RegionPlane fitRegion(const Region& region, std::int64_t t_ns, FitModel model);
  /// The coarse grid over the whole map window.
  void fillGrid(HeightGrid& grid) const;

  /// Ground truth (A/B mode): the tangent plane of the analytic terrain at the region centre.
  RegionPlane truthPlane(const TerrainTruth& truth, const Region& region) const;
  /// Ground truth grid over the map window: the highest true height at the fine cell centres.
  void fillTruthGrid(const TerrainTruth& truth, HeightGrid& grid) const;

 private:
  void gridGeometry(HeightGrid& grid) const;

  EstimatorSettings settings_;
  ElevationMap map_;
  SurfaceFitter fitter_;
};

}  // namespace stride::perception
