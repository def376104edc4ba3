// Terrains of the plant: flat ground, a ramp, a wave field of sinusoidal ridges and random rough
// patches. A Terrain is the analytic description (height and normal anywhere); the plant turns it
// into ODE geometry (a plane, or a heightfield sampled from height()). Only the plant and its
// height scanner see it: controllers learn the terrain through HeightScan only.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace stride::plant {

enum class TerrainType { kFlat, kSlope, kWaveField, kRough };

/// Parses "flat" | "slope" | "wave_field" | "rough"; throws std::invalid_argument otherwise.
TerrainType terrainTypeFromString(const std::string& name);
std::string toString(TerrainType type);

/// A ramp: flat up to `start` along `axis`, then rising at `angle` (rad). axis 'x' means the ground
/// rises along +x (a rotation about the world y axis); 'y' rises along +y (about the world x axis).
struct SlopeSpec {
  double angle{0.0};  // rad, positive rises; |angle| < 45°
  char axis{'x'};     // 'x' or 'y'
  double start{1.0};  // m, where the ramp begins
};

/// Sinusoidal ridges across x, starting at x0 with zero height and zero slope:
///   h(x) = a (1 − cos(2π (x − x0) / λ)) for x0 ≤ x ≤ x0 + n λ, else 0.
/// The steepest slope is atan(2π a / λ); a = 0.05 m, λ = 0.6 m gives ±27.6°.
struct WaveFieldSpec {
  double amplitude{0.05};  // a, m (half the peak-to-peak height)
  double wavelength{0.6};  // λ, m
  double start{1.0};       // x0, m
  int ridges{6};           // n, number of full periods
};

/// A rectangle of random blocks: each cell of side `cell` gets a height uniform in [0, max_height],
/// drawn from a hash of (seed, cell indices), so the terrain is the same for the same seed.
struct RoughPatch {
  double x_min{0.5}, x_max{2.5}, y_min{-0.5}, y_max{0.5};  // m
  double max_height{0.02};                                 // m
  double cell{0.08};                                       // m
};

struct TerrainSpec {
  TerrainType type{TerrainType::kFlat};
  SlopeSpec slope{};
  WaveFieldSpec wave{};
  std::vector<RoughPatch> patches{};
  uint64_t seed{1};
  // heightfield extent and resolution (non-flat terrains); outside it there is no ground
  double x_min{-3.0}, x_max{12.0}, y_min{-3.0}, y_max{3.0};  // m
  double resolution{0.02};                                   // m between samples
};

/// Throws std::invalid_argument naming the field and value when a spec is unusable.
void validate(const TerrainSpec& spec);

class Terrain {
 public:
  explicit Terrain(TerrainSpec spec);

  const TerrainSpec& spec() const { return spec_; }
  bool isFlat() const { return spec_.type == TerrainType::kFlat; }

  /// Ground height at (x, y), m. The heightfield the plant collides with interpolates these values
  /// at spec().resolution, so the collision surface matches this to O(resolution² · curvature).
  double height(double x, double y) const;
  /// Upward unit normal of the analytic surface at (x, y).
  Eigen::Vector3d normal(double x, double y) const;
  /// The steepest slope of the terrain, rad (for summaries and scenario checks).
  double maxSlope() const;

 private:
  TerrainSpec spec_{};
};

}  // namespace stride::plant
