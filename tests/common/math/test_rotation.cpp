#include <gtest/gtest.h>

#include <random>

#include "stride/math/rotation.hpp"

namespace stride::math {
namespace {

Vec3 randomRpy(std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(-1.4, 1.4);
  return {angle(rng), angle(rng), 2.0 * angle(rng)};
}

TEST(Rotation, RpyRoundTrip) {
  std::mt19937 rng(7);
  for (int i = 0; i < 200; ++i) {
    const Vec3 rpy = randomRpy(rng);
    EXPECT_LT((rotationToRpy(rpyToRotation(rpy)) - rpy).norm(), 1e-12);
    EXPECT_LT((quaternionToRpy(rpyToQuaternion(rpy)) - rpy).norm(), 1e-12);
  }
}

TEST(Rotation, RpyRateMapMatchesFiniteDifferenceOfR) {
  // Ṙ Rᵀ = skew(ω_W): check ω_W = E(Θ) Θ̇ numerically.
  std::mt19937 rng(11);
  std::normal_distribution<double> rate(0.0, 1.0);
  for (int i = 0; i < 100; ++i) {
    const Vec3 rpy = randomRpy(rng);
    const Vec3 rpy_dot(rate(rng), rate(rng), rate(rng));
    const double h = 1e-6;
    const Mat3 R_dot = (rpyToRotation(rpy + h * rpy_dot) - rpyToRotation(rpy - h * rpy_dot)) / (2 * h);
    const Mat3 W = R_dot * rpyToRotation(rpy).transpose();
    const Vec3 omega_fd(W(2, 1), W(0, 2), W(1, 0));
    EXPECT_LT((rpyRateToWorldOmega(rpy) * rpy_dot - omega_fd).norm(), 1e-7);
    EXPECT_LT((worldOmegaToRpyRate(rpy) * rpyRateToWorldOmega(rpy) - Mat3::Identity()).norm(), 1e-10);
  }
}

TEST(Rotation, Skew) {
  const Vec3 a(1, -2, 3), b(0.5, 4, -1);
  EXPECT_LT((skew(a) * b - a.cross(b)).norm(), 1e-15);
}

TEST(Rotation, YawUnwrapping) {
  EXPECT_NEAR(unwrapNear(-3.1, 3.1), 2 * M_PI - 3.1, 1e-12);
  EXPECT_NEAR(unwrapNear(0.2, 0.1), 0.2, 1e-12);
  EXPECT_NEAR(wrapAngle(3 * M_PI), M_PI, 1e-12);
}

}  // namespace
}  // namespace stride::math
