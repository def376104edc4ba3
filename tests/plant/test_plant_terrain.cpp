// Terrains and the height scanner: the ODE collision surface matches the analytic terrain, the wave
// field reaches ±25°, rough patches follow their seed, the robot stands on a heightfield, and the
// scanner's noise and dropout are what the settings say, reproducibly.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "plant_test_util.hpp"
#include "stride/plant/height_scanner.hpp"
#include "stride/plant/plant.hpp"
#include "stride/plant/terrain.hpp"

namespace stride::plant {
namespace {

using test_support::robotModel;

TerrainSpec waveSpec() {
  TerrainSpec t;
  t.type = TerrainType::kWaveField;
  t.wave = {0.05, 0.6, 0.6, 6};
  t.x_min = -2.0;
  t.x_max = 6.0;
  t.y_min = -2.0;
  t.y_max = 2.0;
  return t;
}

TerrainSpec slopeSpec() {
  TerrainSpec t;
  t.type = TerrainType::kSlope;
  t.slope = {10.0 * M_PI / 180.0, 'y', 0.5};
  t.x_min = -2.0;
  t.x_max = 2.0;
  t.y_min = -2.0;
  t.y_max = 4.0;
  t.resolution = 0.05;
  return t;
}

TerrainSpec roughSpec(uint64_t seed) {
  TerrainSpec t;
  t.type = TerrainType::kRough;
  t.seed = seed;
  t.patches = {RoughPatch{0.4, 2.0, -0.5, 0.5, 0.03, 0.08}};
  t.x_min = -1.0;
  t.x_max = 3.0;
  t.y_min = -1.0;
  t.y_max = 1.0;
  return t;
}

TEST(Terrain, WaveFieldReachesTwentyFiveDegrees) {
  const Terrain wave(waveSpec());
  EXPECT_GE(wave.maxSlope(), 25.0 * M_PI / 180.0);
  double steepest = 0.0;
  for (double x = 0.0; x < 5.0; x += 0.001)
    steepest =
        std::max(steepest, std::abs(wave.height(x + 1e-4, 0) - wave.height(x - 1e-4, 0)) / 2e-4);
  EXPECT_GE(std::atan(steepest), 25.0 * M_PI / 180.0);
  EXPECT_NEAR(std::atan(steepest), wave.maxSlope(), 1e-3);
  EXPECT_EQ(wave.height(0.0, 0.3), 0.0);  // flat before the ridges, where the robot starts
  EXPECT_NEAR(wave.height(0.9, -1.0), 0.1, 1e-12);  // a crest: 2a
}

// Vertical rays on the plant's ODE geometry against Terrain::height at random points.
void expectCollisionSurfaceMatches(const TerrainSpec& spec, double tolerance,
                                   bool at_cell_centres) {
  const Terrain terrain(spec);
  const PlantModel pm(robotModel(), PlantSettings{});
  const Plant plant(pm, terrain);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> ux(spec.x_min + 0.1, spec.x_max - 0.1);
  std::uniform_real_distribution<double> uy(spec.y_min + 0.1, spec.y_max - 0.1);
  for (int k = 0; k < 300; ++k) {
    double x = ux(rng), y = uy(rng);
    if (at_cell_centres) {  // inside a block, away from its heightfield ramps
      const RoughPatch& p = spec.patches.front();
      x = p.x_min + (std::floor((x - p.x_min) / p.cell) + 0.5) * p.cell;
      y = p.y_min + (std::floor((y - p.y_min) / p.cell) + 0.5) * p.cell;
      if (x >= p.x_max || y >= p.y_max || x < p.x_min || y < p.y_min) continue;
    }
    const auto hit = plant.castRay({x, y, 3.0}, {0, 0, -1}, 10.0);
    ASSERT_TRUE(hit.has_value()) << x << ", " << y;
    EXPECT_NEAR(hit->point.z(), terrain.height(x, y), tolerance) << "at " << x << ", " << y;
    EXPECT_NEAR(hit->point.x(), x, 1e-9);
    EXPECT_NEAR(hit->point.y(), y, 1e-9);
  }
}

TEST(Terrain, HeightfieldMatchesTheWaveField) {
  // linear interpolation at 2 cm: error ≤ a k² Δ² / 8 ≈ 0.3 mm
  expectCollisionSurfaceMatches(waveSpec(), 5e-4, false);
}

TEST(Terrain, HeightfieldMatchesTheSlope) {
  // planar away from the kink at y = 0.5 (one 5 cm sample wide)
  const TerrainSpec spec = slopeSpec();
  const Terrain terrain(spec);
  const PlantModel pm(robotModel(), PlantSettings{});
  const Plant plant(pm, terrain);
  for (double y = -1.5; y < 3.5; y += 0.137) {
    if (std::abs(y - 0.5) < 0.06) continue;
    const auto hit = plant.castRay({0.3, y, 3.0}, {0, 0, -1}, 10.0);
    ASSERT_TRUE(hit.has_value());
    EXPECT_NEAR(hit->point.z(), terrain.height(0.3, y), 1e-9) << y;
  }
  EXPECT_NEAR(terrain.height(0.0, 1.5), std::tan(10.0 * M_PI / 180.0), 1e-12);
}

TEST(Terrain, HeightfieldMatchesRoughBlocks) {
  expectCollisionSurfaceMatches(roughSpec(3), 1e-9, true);
}

TEST(Terrain, FlatGroundIsAPlaneAtZero) {
  const Terrain flat(TerrainSpec{});
  const PlantModel pm(robotModel(), PlantSettings{});
  const Plant plant(pm, flat);
  const auto hit = plant.castRay({123.0, -45.0, 2.0}, {0, 0, -1}, 5.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->point.z(), 0.0, 1e-12);
  EXPECT_FALSE(plant.castRay({0, 0, 2.0}, {0, 0, -1}, 1.0).has_value()) << "ray shorter than 2 m";
}

TEST(Terrain, RoughPatchesFollowTheirSeed) {
  const Terrain a(roughSpec(1)), b(roughSpec(1)), c(roughSpec(2));
  int differ = 0;
  double highest = 0.0;
  for (double x = 0.45; x < 2.0; x += 0.08)
    for (double y = -0.45; y < 0.5; y += 0.08) {
      EXPECT_EQ(a.height(x, y), b.height(x, y));
      differ += a.height(x, y) != c.height(x, y);
      highest = std::max(highest, a.height(x, y));
      EXPECT_GE(a.height(x, y), 0.0);
      EXPECT_LE(a.height(x, y), 0.03);
    }
  EXPECT_GT(differ, 100);
  EXPECT_GT(highest, 0.025);
  EXPECT_EQ(a.height(-0.5, 0.0), 0.0) << "outside the patch";
}

TEST(Terrain, BadSpecsAreRejectedWithTheField) {
  TerrainSpec t = waveSpec();
  t.wave.wavelength = 0.01;
  try {
    Terrain bad(t);
    FAIL() << "accepted a wavelength below 4 samples";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("wave.wavelength = 0.01"), std::string::npos) << e.what();
  }
  TerrainSpec r;
  r.type = TerrainType::kRough;
  EXPECT_THROW(Terrain{r}, std::invalid_argument);  // no patch
}

TEST(TerrainContact, RobotStandsInAWaveTroughHeightfield) {
  // capsule feet against ODE's heightfield: in a trough each foot rests on both flanks (heel and
  // toe on ±20° triangles, 1.3 cm up the flanks) and the PD stance holds. (On a crest a line foot
  // balances on one point and the joint PD alone cannot keep it: that is a controller's job.)
  const model::RobotModel& robot = robotModel();
  const Terrain terrain(waveSpec());
  const PlantModel pm(robot, PlantSettings{});
  Plant plant(pm, terrain);
  Eigen::VectorXd q = robot.nominalConfiguration();
  q(0) = 1.2;  // the first trough, x0 + λ
  q = plant.placeOnGround(q);
  plant.reset(q, Eigen::VectorXd::Zero(robot.nv()));
  const PlantCommand pd = test_support::nominalJointPd(plant);
  const double z0 = plant.state().q(2);
  ASSERT_GT(z0, 0.65);
  for (int k = 0; k < 1500; ++k) {
    const PlantState& s = plant.step(pd);
    ASSERT_TRUE(s.feet[0].in_contact && s.feet[1].in_contact) << "t = " << s.time;
    ASSERT_NEAR(s.q(2), z0, 0.01) << "t = " << s.time;
    ASSERT_LT(s.max_depth, 0.003) << "t = " << s.time;
  }
  const double fz = plant.state().feet[0].force_W.z() + plant.state().feet[1].force_W.z();
  EXPECT_NEAR(fz, robot.totalMass() * 9.81, 0.05 * robot.totalMass() * 9.81);
}

TEST(HeightScanner, NoiseDropoutAndSeed) {
  const Terrain terrain(waveSpec());
  const PlantModel pm(robotModel(), PlantSettings{});
  const Plant plant(pm, terrain);  // standing at the origin, the ridges start 0.6 m ahead
  HeightScanSettings hs;
  hs.noise_std = 0.01;
  hs.dropout = 0.1;
  hs.seed = 5;
  HeightScanner a(hs), b(hs);
  ASSERT_LE(a.samplesPerScan(), kMaxHeightSamples);
  ASSERT_GT(a.samplesPerScan(), 100);
  double sum = 0.0, sum2 = 0.0;
  int valid = 0, total = 0;
  for (int scan = 0; scan < 20; ++scan) {
    const HeightScanData& da = a.scan(plant);
    const HeightScanData& db = b.scan(plant);
    ASSERT_EQ(da.sample_count, a.samplesPerScan());
    for (int i = 0; i < da.sample_count; ++i) {
      ASSERT_EQ(da.valid[static_cast<size_t>(i)], db.valid[static_cast<size_t>(i)]);
      ASSERT_EQ(da.position[static_cast<size_t>(i)], db.position[static_cast<size_t>(i)]);
      ++total;
      if (!da.valid[static_cast<size_t>(i)]) continue;
      ++valid;
      const Eigen::Vector3d& p = da.position[static_cast<size_t>(i)];
      const double e = p.z() - terrain.height(p.x(), p.y());
      sum += e;
      sum2 += e * e;
    }
  }
  const double dropout = 1.0 - static_cast<double>(valid) / total;
  EXPECT_NEAR(dropout, 0.1, 0.02);
  const double mean = sum / valid, sd = std::sqrt(sum2 / valid - mean * mean);
  EXPECT_NEAR(mean, 0.0, 1e-3);
  EXPECT_NEAR(sd, 0.01, 1e-3);
  // the grid ahead sees the first ridge
  const HeightScanData& d = a.scan(plant);
  double highest = 0.0;
  for (int i = 0; i < d.sample_count; ++i)
    if (d.valid[static_cast<size_t>(i)])
      highest = std::max(highest, d.position[static_cast<size_t>(i)].z());
  EXPECT_GT(highest, 0.05);
}

TEST(HeightScanner, TooManyRaysIsAnError) {
  HeightScanSettings hs;
  hs.foot_step = 0.005;
  EXPECT_THROW(HeightScanner{hs}, std::invalid_argument);
}

}  // namespace
}  // namespace stride::plant
