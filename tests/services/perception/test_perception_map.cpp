// The elevation map: per-cell Kalman fusion against its closed form, the gate and the reset, the
// process noise, the rolling window (what leaves is forgotten, what stays is kept) and the
// known-cell mask.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "stride/perception/elevation_map.hpp"

namespace {

using namespace stride::perception;

ElevationMapSettings quiet() {
  ElevationMapSettings s;
  s.sigma_process = 0.0;  // no drift: the filter is the weighted mean of its samples
  return s;
}

TEST(ElevationMap, StartsUnknownEverywhere) {
  const ElevationMap map(ElevationMapSettings{});
  EXPECT_EQ(map.knownCount(), 0);
  EXPECT_EQ(map.cellAt(0.0, 0.0)->known, false);
  EXPECT_EQ(map.cellAt(100.0, 0.0), nullptr);  // outside the window
}

TEST(ElevationMap, FusionIsTheInverseVarianceMean) {
  ElevationMap map(quiet());
  const double sigma = map.settings().sigma_measurement;
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, sigma);
  const int n = 400;
  double sum = 0.0, sum_x = 0.0;
  for (int k = 0; k < n; ++k) {
    const double z = 0.1 + noise(rng);
    const double x = 0.011 + 0.008 * (k % 2);  // two spots inside one 2 cm cell
    sum += z;
    sum_x += x;
    ASSERT_NE(map.fuse(x, 0.005, z, k * 1'000'000), FuseResult::kGated);
  }
  const MapCell& c = *map.cellAt(0.011, 0.005);
  ASSERT_TRUE(c.known);
  EXPECT_EQ(c.samples, static_cast<unsigned>(n));
  // equal variances: the Kalman filter of a constant is the running mean, σ² / n
  EXPECT_NEAR(c.height, sum / n, 1e-12);
  EXPECT_NEAR(c.x, sum_x / n, 1e-12);
  EXPECT_NEAR(c.variance, sigma * sigma / n, 1e-12);
  EXPECT_NEAR(c.height, 0.1, 4.0 * sigma / std::sqrt(n));
  EXPECT_EQ(map.knownCount(), 1);
}

TEST(ElevationMap, ProcessNoiseGrowsTheVarianceWithTime) {
  ElevationMapSettings s;
  s.sigma_process = 0.01;  // m/√s
  ElevationMap map(s);
  ASSERT_EQ(map.fuse(0.0, 0.0, 0.0, 0), FuseResult::kNew);
  const MapCell& c = *map.cellAt(0.0, 0.0);
  const double var0 = s.sigma_measurement * s.sigma_measurement;
  EXPECT_NEAR(map.varianceAt(c, 0), var0, 1e-15);
  EXPECT_NEAR(map.varianceAt(c, 2'000'000'000), var0 + 2.0 * 1e-4, 1e-12);
  // a sample after 2 s weighs more than the old estimate: k = σ²/(σ² + σ_m²) > 1/2
  ASSERT_EQ(map.fuse(0.0, 0.0, 0.01, 2'000'000'000), FuseResult::kFused);
  const double var = var0 + 2e-4, k = var / (var + var0);
  EXPECT_NEAR(c.height, k * 0.01, 1e-12);
  EXPECT_GT(k, 0.5);
}

TEST(ElevationMap, GatedSamplesAreRejectedThenResetTheCell) {
  ElevationMap map(quiet());
  for (int k = 0; k < 10; ++k) map.fuse(0.0, 0.0, 0.0, k);
  const MapCell& c = *map.cellAt(0.0, 0.0);
  // 10 cm above a cell known to ±1.6 mm: far outside the 4σ gate
  EXPECT_EQ(map.fuse(0.0, 0.0, 0.1, 11), FuseResult::kGated);
  EXPECT_EQ(map.fuse(0.0, 0.0, 0.1, 12), FuseResult::kGated);
  EXPECT_NEAR(c.height, 0.0, 1e-12);
  // the third in a row: the terrain there is not what the cell holds
  EXPECT_EQ(map.fuse(0.0, 0.0, 0.1, 13), FuseResult::kReset);
  EXPECT_NEAR(c.height, 0.1, 1e-12);
  EXPECT_EQ(c.samples, 1u);
  // a sample that agrees clears the count of gated ones
  EXPECT_EQ(map.fuse(0.0, 0.0, 0.1, 14), FuseResult::kFused);
  EXPECT_EQ(map.fuse(0.0, 0.0, 0.3, 15), FuseResult::kGated);
  EXPECT_EQ(map.fuse(0.0, 0.0, 0.1, 16), FuseResult::kFused);
  EXPECT_EQ(c.gated, 0u);
  EXPECT_EQ(map.counters().reset, 1u);
}

TEST(ElevationMap, NonFiniteAndOutsideSamplesAreCountedNotFused) {
  ElevationMap map(ElevationMapSettings{});
  EXPECT_EQ(map.fuse(NAN, 0.0, 0.0, 0), FuseResult::kInvalid);
  EXPECT_EQ(map.fuse(0.0, 0.0, INFINITY, 0), FuseResult::kInvalid);
  EXPECT_EQ(map.fuse(50.0, 0.0, 0.0, 0), FuseResult::kOutside);
  EXPECT_EQ(map.knownCount(), 0);
  EXPECT_EQ(map.counters().invalid, 2u);
  EXPECT_EQ(map.counters().outside, 1u);
}

TEST(ElevationMap, RecenteringForgetsOnlyWhatLeavesTheWindow) {
  ElevationMap map(ElevationMapSettings{});  // 128 cells of 2 cm: [-1.28, 1.28)
  const double h = map.resolution();
  // a row of known cells along x at y = 0
  for (int i = -60; i < 60; ++i) map.fuse((i + 0.5) * h, 0.01, 0.001 * i, 0);
  ASSERT_EQ(map.knownCount(), 120);
  // move 0.5 m along +x: the window now starts at a multiple of grid_factor cells
  const int old_end = map.originX() + map.size();
  map.recenter(0.5, 0.0);
  ASSERT_GT(map.originX() + map.size(), old_end + 10);
  EXPECT_EQ(map.originX() % map.settings().grid_factor, 0);
  EXPECT_LE(std::abs((map.originX() + map.size() / 2) * h - 0.5), map.settings().grid_factor * h);
  int kept = 0;
  for (int i = -60; i < 60; ++i) {
    const double x = (i + 0.5) * h;
    const MapCell* c = map.cellAt(x, 0.01);
    if (c == nullptr) continue;  // left the window
    ASSERT_TRUE(c->known) << "x = " << x;
    EXPECT_NEAR(c->height, 0.001 * i, 1e-12);
    ++kept;
  }
  EXPECT_EQ(kept, map.knownCount());
  EXPECT_GT(kept, 60);
  // the cells that entered at the far end are unknown, although their ring slots held data
  for (int ix = old_end; ix < map.originX() + map.size(); ++ix)
    EXPECT_FALSE(map.cell(ix, map.worldIndex(0.01)).known) << ix;
  // back again: what had left is gone
  map.recenter(0.0, 0.0);
  EXPECT_FALSE(map.cellAt((-59 + 0.5) * h, 0.01)->known);
  // a jump beyond the window clears everything; also along y and backwards
  map.recenter(0.0, 30.0);
  EXPECT_EQ(map.knownCount(), 0);
  map.fuse(0.0, 29.9, 0.2, 0);
  map.recenter(-0.3, 29.5);
  EXPECT_TRUE(map.cellAt(0.0, 29.9)->known);
}

TEST(ElevationMap, ForEachKnownNearVisitsTheDisk) {
  ElevationMap map(quiet());
  const double h = map.resolution();
  for (int i = -20; i <= 20; ++i)
    for (int j = -20; j <= 20; ++j) map.fuse((i + 0.5) * h, (j + 0.5) * h, 0.0, 0);
  int n = 0;
  map.forEachKnownNear(0.0, 0.0, 0.1, [&](const MapCell& c) {
    EXPECT_LE(std::hypot(c.x, c.y), 0.1 + 1e-9);
    ++n;
  });
  // cell centres (i + 0.5) h within 0.1 m: about π (0.1 / 0.02)² = 78.5
  EXPECT_NEAR(n, 78.5, 6.0);
}

TEST(ElevationMap, BadSettingsNameTheField) {
  ElevationMapSettings s;
  s.size = 102;  // not a multiple of grid_factor 4
  try {
    ElevationMap map(s);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("map.size"), std::string::npos) << e.what();
  }
  s = ElevationMapSettings{};
  s.size = 256;  // 64 coarse cells: more than the message's 32
  EXPECT_THROW(ElevationMap{s}, std::invalid_argument);
  s = ElevationMapSettings{};
  s.sigma_measurement = 0.0;
  EXPECT_THROW(ElevationMap{s}, std::invalid_argument);
}

}  // namespace
