// The consumer side (what the MPC calls): the plane of a foot and role with its staleness and
// quality tests, the order landing → stance → kinematic fallback, the sole plane and the
// terrain-aligned foot frame.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>

#include "stride/perception/terrain_planes.hpp"

namespace {

using namespace stride::perception;

namespace msg = stride::msg;
using Estimate = stride::interface::TerrainEstimate;
constexpr auto kStance = msg::TerrainRegionRole::TERRAIN_REGION_STANCE;
constexpr auto kLanding = msg::TerrainRegionRole::TERRAIN_REGION_LANDING;

Plane entry(std::uint32_t foot, msg::TerrainRegionRole role, Eigen::Vector2d c, Eigen::Vector3d n,
            double z) {
  Plane e;
  e.foot = foot;
  e.role = role;
  e.normal = n.normalized();
  e.offset = e.normal.dot(Eigen::Vector3d(c.x(), c.y(), z));
  e.center = {c.x(), c.y(), z};
  e.radius = 0.1;
  e.fit_rms = 0.002;
  e.support_count = 40;
  e.normal_std = 0.01;
  return e;
}

Estimate snapshot() {
  Estimate s;
  s.t = 10'000'000'000;  // 10 s
  s.planes[0] = entry(0, kStance, {0.0, -0.1}, {0, 0, 1}, 0.0);
  s.planes[1] = entry(1, kLanding, {0.15, 0.1}, {-0.2, 0, 1}, 0.03);
  s.plane_count = 2;
  return s;
}

constexpr std::int64_t kNow = 10'100'000'000;  // 0.1 s after the scan

TEST(TerrainPlanes, SelectsByFootRoleAndDistance) {
  const PlaneSelectionSettings sel;
  const Estimate snap = snapshot();
  const PlaneChoice land = selectPlane(snap, 1, kLanding, {0.16, 0.1, 0}, kNow, sel);
  EXPECT_EQ(land.status, PlaneStatus::kOk);
  EXPECT_NEAR(land.age_s, 0.1, 1e-12);
  EXPECT_NEAR(land.plane.heightAt(0.15, 0.1), 0.03, 1e-12);
  EXPECT_EQ(selectPlane(snap, 0, kLanding, {0, 0, 0}, kNow, sel).status, PlaneStatus::kMissing);
  EXPECT_EQ(selectPlane(snap, 1, kStance, {0, 0, 0}, kNow, sel).status, PlaneStatus::kMissing);
  // the MPC's foothold moved 12 cm away from the region perception fitted
  EXPECT_EQ(selectPlane(snap, 1, kLanding, {0.27, 0.1, 0}, kNow, sel).status, PlaneStatus::kTooFar);
  EXPECT_EQ(selectPlane(Estimate{}, 0, kStance, {0, 0, 0}, kNow, sel).status,
            PlaneStatus::kMissing);
}

TEST(TerrainPlanes, StaleAndFutureEstimatesAreStale) {
  const PlaneSelectionSettings sel;  // max_age 0.3 s
  const Estimate snap = snapshot();
  EXPECT_EQ(selectPlane(snap, 0, kStance, {0, -0.1, 0}, 10'299'000'000, sel).status,
            PlaneStatus::kOk);
  EXPECT_EQ(selectPlane(snap, 0, kStance, {0, -0.1, 0}, 10'301'000'000, sel).status,
            PlaneStatus::kStale);
  // a plant restarted at sim time 0 while the estimate is from its previous run
  EXPECT_EQ(selectPlane(snap, 0, kStance, {0, -0.1, 0}, 50'000'000, sel).status,
            PlaneStatus::kStale);
}

TEST(TerrainPlanes, PoorFitsAreNotUsedButGroundTruthIs) {
  const PlaneSelectionSettings sel;
  Estimate snap = snapshot();
  snap.planes[0].support_count = 3;
  EXPECT_EQ(selectPlane(snap, 0, kStance, {0, -0.1, 0}, kNow, sel).status, PlaneStatus::kPoorFit);
  snap = snapshot();
  snap.planes[0].fit_rms = 0.05;
  EXPECT_EQ(selectPlane(snap, 0, kStance, {0, -0.1, 0}, kNow, sel).status, PlaneStatus::kPoorFit);
  snap = snapshot();
  snap.planes[0].normal = Eigen::Vector3d(1, 0, 0.5).normalized();  // 63° from vertical
  EXPECT_EQ(selectPlane(snap, 0, kStance, {0, -0.1, 0}, kNow, sel).status, PlaneStatus::kPoorFit);
  snap = snapshot();
  snap.planes[0].support_count = 0;  // ground truth has no samples
  snap.planes[0].fit_model = msg::TerrainFitModel::TERRAIN_FIT_GROUND_TRUTH;
  EXPECT_EQ(selectPlane(snap, 0, kStance, {0, -0.1, 0}, kNow, sel).status, PlaneStatus::kOk);
}

TEST(TerrainPlanes, StepPlaneFallsBackLandingThenStanceThenKinematics) {
  const PlaneSelectionSettings sel;
  const Plane fallback = planeUnderSole(Eigen::Matrix3d::Identity(), {0.0, -0.1, 0.005}, true);
  const Estimate snap = snapshot();
  const Eigen::Vector3d foothold(0.15, 0.1, 0.0), sole(0.0, -0.1, 0.0);
  StepPlane p = chooseStepPlane(snap, 0, 1, foothold, sole, kNow, sel, fallback);
  EXPECT_EQ(p.source, StepPlaneSource::kLanding);
  EXPECT_FALSE(p.degraded());
  EXPECT_NEAR(p.plane.heightAt(0.15, 0.1), 0.03, 1e-12);
  Estimate no_landing = snap;
  no_landing.plane_count = 1;
  p = chooseStepPlane(no_landing, 0, 1, foothold, sole, kNow, sel, fallback);
  EXPECT_EQ(p.source, StepPlaneSource::kStance);
  EXPECT_EQ(p.landing_status, PlaneStatus::kMissing);
  p = chooseStepPlane(snap, 0, 1, foothold, sole, kNow + 1'000'000'000, sel, fallback);
  EXPECT_EQ(p.source, StepPlaneSource::kKinematics);
  EXPECT_TRUE(p.degraded());
  EXPECT_EQ(p.landing_status, PlaneStatus::kStale);
  EXPECT_EQ(p.stance_status, PlaneStatus::kStale);
  EXPECT_NEAR(p.plane.heightAt(0.3, 0.2), 0.005, 1e-12);
  EXPECT_NEAR(p.age_s, 1.1, 1e-9);
}

TEST(TerrainPlanes, PlaneUnderSoleFollowsTheFootOrStaysLevel) {
  const double pitch = 0.3;
  Eigen::Matrix3d R;
  R << std::cos(pitch), 0, std::sin(pitch), 0, 1, 0, -std::sin(pitch), 0, std::cos(pitch);
  const Eigen::Vector3d p(1.0, 0.2, 0.1);
  const Plane tilted = planeUnderSole(R, p, false);
  EXPECT_NEAR(tilted.normal.dot(R.col(2)), 1.0, 1e-12);
  EXPECT_NEAR(tilted.heightAt(p.x(), p.y()), p.z(), 1e-12);
  const Plane level = planeUnderSole(R, p, true);
  EXPECT_NEAR(level.heightAt(5.0, -3.0), p.z(), 1e-12);
  // a foot lying on its side gives no ground normal: level
  Eigen::Matrix3d side;
  side << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  EXPECT_NEAR(planeUnderSole(side, p, false).normal.z(), 1.0, 1e-12);
}

TEST(TerrainPlanes, TerrainAlignedFrameIsARotationWithZAlongTheNormal) {
  const Eigen::Vector3d n = Eigen::Vector3d(-0.4, 0.1, 1.0).normalized();
  for (double yaw : {0.0, 0.7, -2.5, M_PI}) {
    const Eigen::Matrix3d R = terrainAlignedFrame(n, yaw);
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    EXPECT_LT((R.col(2) - n).norm(), 1e-12);
    // x keeps the heading: its horizontal part points along yaw
    EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)), std::atan2(std::sin(yaw), std::cos(yaw)), 1e-12);
  }
  // on level ground it is the yaw frame
  const Eigen::Matrix3d R = terrainAlignedFrame(Eigen::Vector3d::UnitZ(), 0.5);
  EXPECT_NEAR(R(0, 0), std::cos(0.5), 1e-12);
  EXPECT_NEAR(R(2, 2), 1.0, 1e-12);
}

}  // namespace
