#include "stride/plant/terrain.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace stride::plant {
namespace {

// splitmix64: a stateless, portable hash, so a rough patch depends on the seed only.
uint64_t mix(uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

double unitFromHash(uint64_t h) { return static_cast<double>(h >> 11) * 0x1.0p-53; }

[[noreturn]] void bad(const std::string& field, double value, const std::string& why) {
  std::ostringstream os;
  os << "terrain." << field << " = " << value << ": " << why;
  throw std::invalid_argument(os.str());
}

}  // namespace

TerrainType terrainTypeFromString(const std::string& name) {
  if (name == "flat") return TerrainType::kFlat;
  if (name == "slope") return TerrainType::kSlope;
  if (name == "wave_field") return TerrainType::kWaveField;
  if (name == "rough") return TerrainType::kRough;
  throw std::invalid_argument("unknown terrain type '" + name +
                              "' (expected flat, slope, wave_field or rough)");
}

std::string toString(TerrainType type) {
  switch (type) {
    case TerrainType::kFlat:
      return "flat";
    case TerrainType::kSlope:
      return "slope";
    case TerrainType::kWaveField:
      return "wave_field";
    case TerrainType::kRough:
      return "rough";
  }
  return "?";
}

void validate(const TerrainSpec& s) {
  if (!(s.resolution >= 0.005 && s.resolution <= 0.2))
    bad("resolution", s.resolution, "must be in [0.005, 0.2] m");
  if (!(s.x_max > s.x_min)) bad("x_max", s.x_max, "must exceed x_min");
  if (!(s.y_max > s.y_min)) bad("y_max", s.y_max, "must exceed y_min");
  const double samples = (s.x_max - s.x_min) / s.resolution * (s.y_max - s.y_min) / s.resolution;
  if (s.type != TerrainType::kFlat && samples > 4e6)
    bad("resolution", s.resolution, "gives more than 4e6 heightfield samples over the extent");
  switch (s.type) {
    case TerrainType::kFlat:
      break;
    case TerrainType::kSlope:
      if (!(std::abs(s.slope.angle) < M_PI / 4)) bad("slope.angle", s.slope.angle, "|angle| < 45°");
      if (s.slope.axis != 'x' && s.slope.axis != 'y')
        bad("slope.axis", s.slope.axis, "must be x or y");
      break;
    case TerrainType::kWaveField:
      if (!(s.wave.amplitude >= 0.0 && s.wave.amplitude <= 0.5))
        bad("wave.amplitude", s.wave.amplitude, "must be in [0, 0.5] m");
      if (!(s.wave.wavelength >= 4 * s.resolution))
        bad("wave.wavelength", s.wave.wavelength, "must be at least 4 heightfield samples");
      if (s.wave.ridges < 1) bad("wave.ridges", s.wave.ridges, "must be >= 1");
      break;
    case TerrainType::kRough:
      if (s.patches.empty()) bad("patches", 0, "a rough terrain needs at least one patch");
      for (const RoughPatch& p : s.patches) {
        if (!(p.x_max > p.x_min && p.y_max > p.y_min)) bad("patches.x_max", p.x_max, "empty patch");
        if (!(p.max_height >= 0.0 && p.max_height <= 0.2))
          bad("patches.max_height", p.max_height, "must be in [0, 0.2] m");
        if (!(p.cell >= s.resolution)) bad("patches.cell", p.cell, "must be >= resolution");
      }
      break;
  }
}

Terrain::Terrain(TerrainSpec spec) : spec_(std::move(spec)) { validate(spec_); }

double Terrain::height(double x, double y) const {
  switch (spec_.type) {
    case TerrainType::kFlat:
      return 0.0;
    case TerrainType::kSlope: {
      const double s = spec_.slope.axis == 'x' ? x : y;
      return s > spec_.slope.start ? std::tan(spec_.slope.angle) * (s - spec_.slope.start) : 0.0;
    }
    case TerrainType::kWaveField: {
      const WaveFieldSpec& w = spec_.wave;
      const double u = x - w.start;
      if (u <= 0.0 || u >= w.ridges * w.wavelength) return 0.0;
      return w.amplitude * (1.0 - std::cos(2.0 * M_PI * u / w.wavelength));
    }
    case TerrainType::kRough: {
      double h = 0.0;
      for (size_t k = 0; k < spec_.patches.size(); ++k) {
        const RoughPatch& p = spec_.patches[k];
        if (x < p.x_min || x >= p.x_max || y < p.y_min || y >= p.y_max) continue;
        const auto ix = static_cast<uint64_t>(std::floor((x - p.x_min) / p.cell));
        const auto iy = static_cast<uint64_t>(std::floor((y - p.y_min) / p.cell));
        const uint64_t key = mix(mix(mix(spec_.seed) ^ k) ^ ix) ^ (iy * 0x632be59bd9b4e019ULL);
        h = std::max(h, p.max_height * unitFromHash(mix(key)));
      }
      return h;
    }
  }
  return 0.0;
}

Eigen::Vector3d Terrain::normal(double x, double y) const {
  // central differences at a quarter of the heightfield spacing
  const double e = 0.25 * spec_.resolution;
  const double dhdx = (height(x + e, y) - height(x - e, y)) / (2 * e);
  const double dhdy = (height(x, y + e) - height(x, y - e)) / (2 * e);
  return Eigen::Vector3d(-dhdx, -dhdy, 1.0).normalized();
}

double Terrain::maxSlope() const {
  switch (spec_.type) {
    case TerrainType::kFlat:
      return 0.0;
    case TerrainType::kSlope:
      return std::abs(spec_.slope.angle);
    case TerrainType::kWaveField:
      return std::atan(2.0 * M_PI * spec_.wave.amplitude / spec_.wave.wavelength);
    case TerrainType::kRough: {
      // a block edge is as steep as the heightfield lets it be: one sample spacing per step
      double m = 0.0;
      for (const RoughPatch& p : spec_.patches) m = std::max(m, p.max_height);
      return std::atan(m / spec_.resolution);
    }
  }
  return 0.0;
}

}  // namespace stride::plant
