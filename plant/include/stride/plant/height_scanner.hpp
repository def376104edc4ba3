// The plant's simulated height scanner: vertical rays from above the robot onto the terrain, on a
// square grid around each foot and a grid ahead of the torso (heading frame), with Gaussian height
// noise and random dropout from a seeded generator (same seed → same scans).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "stride/plant/plant.hpp"
#include "stride/plant/scenario.hpp"

namespace stride::plant {

inline constexpr int kMaxHeightSamples = 512;  // the HeightScan message's capacity

struct HeightScanData {
  double sim_time{0.0};
  Eigen::Vector3d sensor_position{Eigen::Vector3d::Zero()};
  int sample_count{0};
  std::array<Eigen::Vector3d, kMaxHeightSamples> position{};  // hit point (x, y, measured z)
  std::array<bool, kMaxHeightSamples> valid{};
};

class HeightScanner {
 public:
  /// Throws std::invalid_argument when the grids need more than kMaxHeightSamples rays.
  explicit HeightScanner(const HeightScanSettings& settings);

  int samplesPerScan() const { return samples_per_scan_; }
  /// Scans the terrain of `plant` at its current state. Not allocating.
  const HeightScanData& scan(const Plant& plant);
  const HeightScanData& last() const { return data_; }

 private:
  double uniform();
  double gaussian();
  void castAt(const Plant& plant, double x, double y, double z_top);

  HeightScanSettings settings_;
  int foot_n_{0}, ahead_nx_{0}, ahead_ny_{0};
  int samples_per_scan_{0};
  uint64_t rng_state_{0};
  HeightScanData data_{};
};

}  // namespace stride::plant
