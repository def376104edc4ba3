// The region fit: exact on its own model, the tangent plane at the foothold, robust to outliers,
// the fallbacks, an honest normal_std, and why not a plain plane (the slope and height biases on
// the λ = 0.6 m wave that the issue quotes).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "stride/perception/surface_fit.hpp"

namespace {

using namespace stride::perception;

double angleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / M_PI;
}

// samples of z(x, y) on a square lattice of `step` within `radius` of c, variance var
template <class F>
void addLattice(SurfaceFitter& fitter, const Eigen::Vector2d& c, double radius, double step,
                double var, F&& z, std::mt19937* rng = nullptr) {
  std::normal_distribution<double> noise(0.0, std::sqrt(var));
  const int n = static_cast<int>(std::floor(radius / step));
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j) {
      const double dx = i * step, dy = j * step;
      if (dx * dx + dy * dy > radius * radius) continue;
      const double x = c.x() + dx, y = c.y() + dy;
      fitter.add({x, y, z(x, y) + (rng ? noise(*rng) : 0.0), var, 7});
    }
}

TEST(SurfaceFit, RecoversATiltedQuadraticAndItsTangentPlane) {
  SurfaceFitSettings s;
  s.tukey_c = 4.5;
  SurfaceFitter fitter(s, SurfaceFitter::capacityFor(s.radius, 0.02));
  const Eigen::Vector2d c(1.3, -0.4);
  // z = 0.2 + 0.3 (x − 1) − 0.1 y + 1.5 (x − 1)² + 0.4 (x − 1) y − 0.8 y²
  auto z = [](double x, double y) {
    const double u = x - 1.0;
    return 0.2 + 0.3 * u - 0.1 * y + 1.5 * u * u + 0.4 * u * y - 0.8 * y * y;
  };
  addLattice(fitter, c, s.radius, 0.02, 1e-8, z);
  const SurfaceFit f = fitter.fit(c.x(), c.y());
  ASSERT_TRUE(f.valid);
  EXPECT_EQ(f.model, FitModel::kQuadratic);
  const double u = c.x() - 1.0, y = c.y();
  const Eigen::Vector2d g(0.3 + 3.0 * u + 0.4 * y, -0.1 + 0.4 * u - 1.6 * y);
  EXPECT_NEAR(f.height, z(c.x(), c.y()), 1e-6);
  EXPECT_NEAR(f.gradient.x(), g.x(), 1e-4);
  EXPECT_NEAR(f.gradient.y(), g.y(), 1e-4);
  EXPECT_NEAR(f.normal.norm(), 1.0, 1e-12);
  EXPECT_GT(f.normal.z(), 0.0);
  // the plane passes through the foothold on the surface: A_P · (c, z0) = b_P
  EXPECT_NEAR(f.normal.dot(Eigen::Vector3d(c.x(), c.y(), f.height)), f.offset, 1e-12);
  EXPECT_EQ(f.outliers, 0);
  EXPECT_LT(f.rms, 1e-6);
  EXPECT_EQ(f.oldest_ns, 7);
  EXPECT_EQ(f.newest_ns, 7);
}

TEST(SurfaceFit, RejectsGrossOutliers) {
  SurfaceFitSettings s;
  SurfaceFitter fitter(s, SurfaceFitter::capacityFor(s.radius, 0.02));
  const Eigen::Vector2d c(0.0, 0.0);
  const double slope = std::tan(15.0 * M_PI / 180.0);
  std::mt19937 rng(11);
  addLattice(
      fitter, c, s.radius, 0.02, 2.5e-5, [&](double x, double) { return slope * x; }, &rng);
  // five cells 8–12 cm off the surface (a wrong return, a leg in the beam)
  for (int k = 0; k < 5; ++k) fitter.add({0.02 * k - 0.04, 0.03, 0.08 + 0.01 * k, 2.5e-5, 0});
  const SurfaceFit robust = fitter.fit(0.0, 0.0);
  ASSERT_TRUE(robust.valid);
  EXPECT_GE(robust.outliers, 5);
  EXPECT_LE(robust.outliers, 8);
  const Eigen::Vector3d n_true = Eigen::Vector3d(-slope, 0.0, 1.0).normalized();
  EXPECT_LT(angleDeg(robust.normal, n_true), 1.5);
  EXPECT_LT(std::abs(robust.height), 0.003);
  // without the robust weights (a bound of 20 σ with σ ≥ 5 cm) the same samples lift the plane
  SurfaceFitSettings plain = s;
  plain.tukey_c = 20.0;
  plain.sigma_model = 0.05;
  SurfaceFitter naive(plain, fitter.count());
  std::mt19937 rng2(11);
  addLattice(
      naive, c, s.radius, 0.02, 2.5e-5, [&](double x, double) { return slope * x; }, &rng2);
  for (int k = 0; k < 5; ++k) naive.add({0.02 * k - 0.04, 0.03, 0.08 + 0.01 * k, 2.5e-5, 0});
  const SurfaceFit f = naive.fit(0.0, 0.0);
  EXPECT_GT(std::abs(f.height), 3.0 * std::abs(robust.height) + 0.003);
}

TEST(SurfaceFit, FewSamplesFallBackToAPlaneAndTooFewGiveNone) {
  SurfaceFitSettings s;
  SurfaceFitter fitter(s, 64);
  for (int k = 0; k < 8; ++k)  // 8 < min_support_curved
    fitter.add({0.05 * std::cos(k), 0.05 * std::sin(k), 0.3 + 0.1 * 0.05 * std::cos(k), 1e-6, 0});
  const SurfaceFit f = fitter.fit(0.0, 0.0);
  ASSERT_TRUE(f.valid);
  EXPECT_EQ(f.model, FitModel::kPlane);
  EXPECT_NEAR(f.gradient.x(), 0.1, 1e-3);
  EXPECT_NEAR(f.height, 0.3, 1e-4);
  fitter.clear();
  for (int k = 0; k < 3; ++k) fitter.add({0.01 * k, 0.0, 0.0, 1e-6, 0});  // 3 < min_support_plane
  EXPECT_FALSE(fitter.fit(0.0, 0.0).valid);
  fitter.clear();
  EXPECT_FALSE(fitter.fit(0.0, 0.0).valid);
}

TEST(SurfaceFit, SamplesAlongOneLineStillGiveAnAnswer) {
  // the scanner's rows: every sample at y = 0; the y slope is unobservable and the prior keeps it
  // level instead of letting it be anything
  SurfaceFitSettings s;
  SurfaceFitter fitter(s, 64);
  for (int k = -5; k <= 5; ++k) fitter.add({0.02 * k, 0.0, 0.2 * 0.02 * k, 1e-6, 0});
  const SurfaceFit f = fitter.fit(0.0, 0.0);
  ASSERT_TRUE(f.valid);
  EXPECT_NEAR(f.gradient.x(), 0.2, 1e-3);
  EXPECT_NEAR(f.gradient.y(), 0.0, 1e-6);
}

TEST(SurfaceFit, NormalStdMatchesTheScatterOverNoiseDraws) {
  SurfaceFitSettings s;
  SurfaceFitter fitter(s, SurfaceFitter::capacityFor(s.radius, 0.02));
  const double slope = 0.3, var = 2.5e-5;
  const Eigen::Vector3d n_true = Eigen::Vector3d(-slope, 0.0, 1.0).normalized();
  std::mt19937 rng(5);
  double sum_sq = 0.0, sum_std = 0.0;
  const int draws = 300;
  for (int d = 0; d < draws; ++d) {
    fitter.clear();
    addLattice(
        fitter, {0.0, 0.0}, s.radius, 0.04, var, [&](double x, double) { return slope * x; }, &rng);
    const SurfaceFit f = fitter.fit(0.0, 0.0);
    ASSERT_TRUE(f.valid);
    const double e = angleDeg(f.normal, n_true) * M_PI / 180.0;
    sum_sq += e * e;
    sum_std += f.normal_std;
  }
  const double rms_error = std::sqrt(sum_sq / draws), mean_std = sum_std / draws;
  // the reported 1σ and the observed RMS direction error agree within a factor 1.5
  EXPECT_GT(mean_std, rms_error / 1.5) << "rms " << rms_error << " rad, reported " << mean_std;
  EXPECT_LT(mean_std, rms_error * 1.5) << "rms " << rms_error << " rad, reported " << mean_std;
}

// The motivation, noise-free on the λ = 0.6 m wave with a = 0.0386 m (±22°), sampled every
// 2 cm: a plain least-squares plane over the 7×7 foot grid's square (±0.12 m, uniform weights)
// against the tangent of the robust local quadratic with its distance weight (the defaults).
TEST(SurfaceFit, PlainPlaneIsBiasedOnTheWaveAndTheQuadraticTangentIsNot) {
  const double a = 0.0386, k = 2.0 * M_PI / 0.6;
  auto z = [&](double x, double) { return a * (1.0 - std::cos(k * x)); };
  auto dz = [&](double x) { return a * k * std::sin(k * x); };
  SurfaceFitSettings plain;
  plain.model = FitModel::kPlane;
  plain.radius = 0.17;  // the square ±0.12 m below, by its corners
  plain.kernel_sigma = 0.0;
  plain.sigma_model = 0.09;  // equal weights and no rejection: ordinary least squares
  plain.misfit_at_radius = 0.0;
  SurfaceFitter square(plain, 400);
  SurfaceFitter local(SurfaceFitSettings{}, 400);
  // steepest point (x = λ/4): slope ratio; crest (λ/2) and trough (0): height bias
  auto fitAt = [&](double x0, bool use_plain) {
    SurfaceFitter& f = use_plain ? square : local;
    f.clear();
    for (int i = -6; i <= 6; ++i)
      for (int j = -6; j <= 6; ++j) {
        const double dx = 0.02 * i, dy = 0.02 * j;
        if (!use_plain && dx * dx + dy * dy > 0.01) continue;
        f.add({x0 + dx, dy, z(x0 + dx, dy), 1e-8, 0});
      }
    return f.fit(x0, 0.0);
  };
  const double x_steep = 0.15, x_crest = 0.3, x_trough = 0.6;
  const double plane_ratio = fitAt(x_steep, true).gradient.x() / dz(x_steep);
  const double quad_ratio = fitAt(x_steep, false).gradient.x() / dz(x_steep);
  const double plane_crest = fitAt(x_crest, true).height - z(x_crest, 0);
  const double plane_trough = fitAt(x_trough, true).height - z(x_trough, 0);
  const double quad_crest = fitAt(x_crest, false).height - z(x_crest, 0);
  const double quad_trough = fitAt(x_trough, false).height - z(x_trough, 0);
  std::printf("[fit] steepest slope: plain plane %.1f %% of the truth, quadratic tangent %.1f %%\n",
              100 * plane_ratio, 100 * quad_ratio);
  std::printf(
      "[fit] height bias: plain plane crest %+.1f mm trough %+.1f mm; quadratic %+.2f / "
      "%+.2f mm\n",
      1e3 * plane_crest, 1e3 * plane_trough, 1e3 * quad_crest, 1e3 * quad_trough);
  // measured: the plain plane 82.7 % (−17 %), ±10.8 mm; the quadratic tangent 95.4 %, ±0.04 mm
  EXPECT_LT(plane_ratio, 0.85);
  EXPECT_GT(quad_ratio, 0.93);
  EXPECT_LT(plane_crest, -0.008);
  EXPECT_GT(plane_trough, 0.008);
  EXPECT_LT(std::abs(quad_crest), 0.0005);
  EXPECT_LT(std::abs(quad_trough), 0.0005);
}

TEST(SurfaceFit, BadSettingsNameTheField) {
  SurfaceFitSettings s;
  s.radius = 0.0;
  try {
    SurfaceFitter f(s, 10);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fit.radius"), std::string::npos) << e.what();
  }
  EXPECT_THROW(fitModelFromString("spline"), std::invalid_argument);
  EXPECT_EQ(fitModelFromString("cubic"), FitModel::kCubic);
}

}  // namespace
