#include "stride/perception/elevation_map.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace stride::perception {

namespace {
[[noreturn]] void fail(const std::string& field, double value, const std::string& why) {
  throw std::invalid_argument("map." + field + " = " + std::to_string(value) + ": " + why);
}
}  // namespace

void validate(const ElevationMapSettings& s) {
  if (!(s.resolution >= 0.005 && s.resolution <= 0.5))
    fail("resolution", s.resolution, "expected 0.005..0.5 m");
  if (!(s.grid_factor >= 1 && s.grid_factor <= 16))
    fail("grid_factor", s.grid_factor, "expected 1..16");
  if (!(s.size >= 8 && s.size <= 1024)) fail("size", s.size, "expected 8..1024 cells");
  if (s.size % s.grid_factor != 0) fail("size", s.size, "must be a multiple of map.grid_factor");
  if (s.size / s.grid_factor > 32)
    fail("size", s.size, "size / grid_factor must be <= 32 (the TerrainEstimate grid)");
  if (!(s.sigma_measurement > 0.0 && s.sigma_measurement < 1.0))
    fail("sigma_m", s.sigma_measurement, "expected 0 < σ_m < 1 m");
  if (!(s.sigma_process >= 0.0 && s.sigma_process < 1.0))
    fail("sigma_p", s.sigma_process, "expected 0 <= σ_p < 1 m/√s");
  if (!(s.gate > 0.0)) fail("gate", s.gate, "expected > 0");
  if (!(s.reset_after >= 1 && s.reset_after <= 1000))
    fail("reset_after", s.reset_after, "expected 1..1000");
}

ElevationMap::ElevationMap(const ElevationMapSettings& settings)
    : settings_(settings),
      n_(settings.size),
      var_m_(settings.sigma_measurement * settings.sigma_measurement),
      q_per_ns_(settings.sigma_process * settings.sigma_process * 1e-9) {
  validate(settings_);
  cells_.assign(static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_), MapCell{});
  // start centred on the origin
  ix0_ = -n_ / 2;
  iy0_ = -n_ / 2;
}

void ElevationMap::clear() {
  for (MapCell& c : cells_) c = MapCell{};
}

int ElevationMap::worldIndex(double c) const {
  return static_cast<int>(std::floor(c / settings_.resolution));
}

void ElevationMap::clearRow(int ix) {
  const std::size_t base = static_cast<std::size_t>(mod(ix, n_)) * static_cast<std::size_t>(n_);
  for (int j = 0; j < n_; ++j) cells_[base + static_cast<std::size_t>(j)] = MapCell{};
}

void ElevationMap::clearColumn(int iy) {
  const std::size_t col = static_cast<std::size_t>(mod(iy, n_));
  for (int i = 0; i < n_; ++i)
    cells_[static_cast<std::size_t>(i) * static_cast<std::size_t>(n_) + col] = MapCell{};
}

void ElevationMap::recenter(double x, double y) {
  const int g = settings_.grid_factor;
  auto snapped = [&](double c) {
    const int first = worldIndex(c) - n_ / 2;
    // floor to a multiple of g (also for negative indices)
    return first >= 0 ? (first / g) * g : -(((-first) + g - 1) / g) * g;
  };
  const int nx = snapped(x), ny = snapped(y);
  if (nx != ix0_) {
    const int shift = nx - ix0_;
    if (std::abs(shift) >= n_) {
      clear();
    } else if (shift > 0) {
      for (int ix = ix0_; ix < nx; ++ix) clearRow(ix);  // leaving at the low end
    } else {
      for (int ix = nx + n_; ix < ix0_ + n_; ++ix) clearRow(ix);  // leaving at the high end
    }
    ix0_ = nx;
  }
  if (ny != iy0_) {
    const int shift = ny - iy0_;
    if (std::abs(shift) >= n_) {
      clear();
    } else if (shift > 0) {
      for (int iy = iy0_; iy < ny; ++iy) clearColumn(iy);
    } else {
      for (int iy = ny + n_; iy < iy0_ + n_; ++iy) clearColumn(iy);
    }
    iy0_ = ny;
  }
}

const MapCell* ElevationMap::cellAt(double x, double y) const {
  const int ix = worldIndex(x), iy = worldIndex(y);
  return contains(ix, iy) ? &cells_[slot(ix, iy)] : nullptr;
}

double ElevationMap::varianceAt(const MapCell& cell, std::int64_t t_ns) const {
  const double dt = static_cast<double>(t_ns - cell.stamp_ns);
  return cell.variance + (dt > 0.0 ? q_per_ns_ * dt : 0.0);
}

FuseResult ElevationMap::fuse(double x, double y, double z, std::int64_t t_ns) {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
    ++counters_.invalid;
    return FuseResult::kInvalid;
  }
  const int ix = worldIndex(x), iy = worldIndex(y);
  if (!contains(ix, iy)) {
    ++counters_.outside;
    return FuseResult::kOutside;
  }
  MapCell& c = cells_[slot(ix, iy)];
  if (!c.known) {
    c = MapCell{z, var_m_, x, y, t_ns, 1, 0, true};
    ++counters_.created;
    return FuseResult::kNew;
  }
  const double var = varianceAt(c, t_ns);
  const double innovation = z - c.height;
  if (innovation * innovation > settings_.gate * settings_.gate * (var + var_m_)) {
    if (++c.gated >= settings_.reset_after) {
      c = MapCell{z, var_m_, x, y, t_ns, 1, 0, true};
      ++counters_.reset;
      return FuseResult::kReset;
    }
    ++counters_.gated;
    return FuseResult::kGated;
  }
  // the Kalman update of a constant observed directly: gain k = σ² / (σ² + σ_m²)
  const double k = var / (var + var_m_);
  c.height += k * innovation;
  c.x += k * (x - c.x);
  c.y += k * (y - c.y);
  c.variance = var * var_m_ / (var + var_m_);
  if (t_ns > c.stamp_ns) c.stamp_ns = t_ns;
  ++c.samples;
  c.gated = 0;
  ++counters_.fused;
  return FuseResult::kFused;
}

int ElevationMap::knownCount() const {
  int n = 0;
  for (const MapCell& c : cells_) n += c.known ? 1 : 0;
  return n;
}

}  // namespace stride::perception
