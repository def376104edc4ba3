// A robot-centric elevation map in the world frame: a square window of cells that follows the
// robot, each cell a one-dimensional Kalman filter on the terrain height under it, fused from the
// scanner's samples weighted by their variance (Fankhauser, Bloesch, Gehring, Hutter, Siegwart,
// "Robot-centric elevation mapping with uncertainty estimates", CLAWAR 2014; and Fankhauser et
// al., "Probabilistic terrain mapping for mobile robots with uncertain localization", RA-L 2018).
//
// Per cell, for a sample z with variance σ_m² at sim time t (the cell last fused at t_c):
//   prior      σ²  ← σ² + σ_p² (t − t_c)                       (process noise: the map may drift)
//   gate       |z − h| ≤ gate · sqrt(σ² + σ_m²), else the sample is not fused; reset_after
//              gated samples in a row replace the cell (the terrain there is not what we hold)
//   update     h ← (σ_m² h + σ² z) / (σ² + σ_m²),   σ² ← σ² σ_m² / (σ² + σ_m²)
// The cell also keeps the fused (x, y) of its samples with the same weights, so that a fit over
// cells sees where the heights were measured, not the cell centre: on a 22° slope a 1 cm offset
// inside a 2 cm cell is a 4 mm height error.
//
// Stride's pose is the plant's (no localization drift), so σ_p is small and only lets old cells
// yield to new data. A cell that no sample has reached since it entered the window is unknown
// (known == false): never zero.
//
// The window is a ring buffer over world cell indices (grid_map's circular buffer idea): moving
// it clears only the rows and columns that leave. It moves in steps of grid_factor cells, so that
// the coarse grid the estimate publishes (grid_factor × grid_factor cells each) stays aligned to
// the world. Nothing allocates after construction.
#pragma once

#include <cstdint>
#include <vector>

namespace stride::perception {

struct ElevationMapSettings {
  double resolution{0.02};  // m, side of a cell
  int size{128};            // cells per side (a multiple of grid_factor)
  int grid_factor{4};       // cells per side of one coarse grid cell (size/grid_factor ≤ 32)
  double sigma_measurement{0.005};  // σ_m, m: height noise of one sample
  double sigma_process{0.002};      // σ_p, m/√s: variance growth of a cell per second
  double gate{4.0};                 // Mahalanobis gate of a sample against its cell
  int reset_after{3};               // consecutive gated samples that reset a cell
};

/// Throws std::invalid_argument naming the field and value.
void validate(const ElevationMapSettings& settings);

struct MapCell {
  double height{0.0};        // fused height, m (meaningful when known)
  double variance{0.0};      // σ² at stamp_ns, m²
  double x{0.0}, y{0.0};     // fused position of the samples, m (W)
  std::int64_t stamp_ns{0};  // sim time of the last fused sample
  std::uint32_t samples{0};  // samples fused since the cell became known
  std::uint16_t gated{0};    // consecutive gated samples
  bool known{false};
};

enum class FuseResult : std::uint8_t { kFused, kNew, kGated, kReset, kOutside, kInvalid };

struct MapCounters {
  std::uint64_t fused{0}, created{0}, gated{0}, reset{0}, outside{0}, invalid{0};
};

class ElevationMap {
 public:
  explicit ElevationMap(const ElevationMapSettings& settings);

  const ElevationMapSettings& settings() const { return settings_; }
  int size() const { return n_; }
  double resolution() const { return settings_.resolution; }

  /// Forgets every cell (all unknown); the window stays where it is.
  void clear();
  /// Moves the window so that (x, y) is within grid_factor cells of its centre. Cells that leave
  /// the window are cleared. Not allocating.
  void recenter(double x, double y);
  /// Fuses one height sample at (x, y) measured at sim time t_ns with variance σ_m².
  FuseResult fuse(double x, double y, double z, std::int64_t t_ns);

  /// World index of the cell containing coordinate c.
  int worldIndex(double c) const;
  /// World indices of the window's first cell (the window covers [ix0, ix0 + size)).
  int originX() const { return ix0_; }
  int originY() const { return iy0_; }
  bool contains(int ix, int iy) const {
    return ix >= ix0_ && ix < ix0_ + n_ && iy >= iy0_ && iy < iy0_ + n_;
  }
  /// The cell at world indices (ix, iy), which must be inside the window.
  const MapCell& cell(int ix, int iy) const { return cells_[slot(ix, iy)]; }
  /// The cell containing (x, y), or nullptr outside the window.
  const MapCell* cellAt(double x, double y) const;
  /// σ² of a known cell at sim time t_ns (with the process noise since its last sample).
  double varianceAt(const MapCell& cell, std::int64_t t_ns) const;

  /// Calls f(const MapCell&) for every known cell whose centre lies within `radius` of (x, y)
  /// (cells of the window only).
  template <class F>
  void forEachKnownNear(double x, double y, double radius, F&& f) const {
    const int ix_lo = worldIndex(x - radius), ix_hi = worldIndex(x + radius);
    const int iy_lo = worldIndex(y - radius), iy_hi = worldIndex(y + radius);
    const double r2 = radius * radius, h = settings_.resolution;
    for (int ix = ix_lo; ix <= ix_hi; ++ix) {
      if (ix < ix0_ || ix >= ix0_ + n_) continue;
      const double dx = (ix + 0.5) * h - x;
      for (int iy = iy_lo; iy <= iy_hi; ++iy) {
        if (iy < iy0_ || iy >= iy0_ + n_) continue;
        const double dy = (iy + 0.5) * h - y;
        if (dx * dx + dy * dy > r2) continue;
        const MapCell& c = cells_[slot(ix, iy)];
        if (c.known) f(c);
      }
    }
  }

  int knownCount() const;
  const MapCounters& counters() const { return counters_; }

 private:
  static int mod(int a, int n) {
    const int r = a % n;
    return r < 0 ? r + n : r;
  }
  std::size_t slot(int ix, int iy) const {
    return static_cast<std::size_t>(mod(ix, n_)) * static_cast<std::size_t>(n_) +
           static_cast<std::size_t>(mod(iy, n_));
  }
  void clearRow(int ix);     // every cell with world x index ix (any y)
  void clearColumn(int iy);  // every cell with world y index iy (any x)

  ElevationMapSettings settings_;
  int n_{0};
  int ix0_{0}, iy0_{0};
  double var_m_{0.0};           // σ_m²
  double q_per_ns_{0.0};        // σ_p² per ns
  std::vector<MapCell> cells_;  // (size × size), ring-indexed by world cell index
  MapCounters counters_{};
};

}  // namespace stride::perception
