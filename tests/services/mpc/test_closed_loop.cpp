// Closed-loop tests of the MPC on the nonlinear SRBM simulator (eq. nonlin_dyn, RK4 at 1 kHz,
// MPC at a fixed rate with zero-order hold). Each run writes <build>/mpc_runs/<name>.csv for
// stride-plot (docs/viewer.md).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "stride/mpc/srb_simulator.hpp"
#include "test_support.hpp"

namespace stride::mpc {
namespace {

using testing::testModel;

// The QP's relative tolerance (1e-6) times the scale of its rows (forces of a few hundred N).
constexpr double kViolationTolerance = 1e-6 * (1.0 + 300.0);

const std::filesystem::path kRunDir = std::filesystem::path(STRIDE_BINARY_DIR) / "mpc_runs";

ClosedLoopResult run(const ClosedLoopScenario& sc, const MpcSettings& s = {}) {
  const ClosedLoopResult r = runClosedLoop(s, testModel(), sc);
  writeClosedLoopCsv(r, kRunDir / sc.name);
  return r;
}

// Mean velocity over [t0, end] from the displacement, in the heading frame at each sample.
Vec3 meanVelocity(const ClosedLoopResult& r, double t0) {
  Vec3 sum = Vec3::Zero();
  int n = 0;
  for (const ClosedLoopSample& s : r.samples) {
    if (s.t < t0) continue;
    const double yaw = s.x(state::kRpy + 2);
    const Vec3 v = s.x.segment<3>(state::kVel);
    sum += Vec3(std::cos(yaw) * v.x() + std::sin(yaw) * v.y(),
                -std::sin(yaw) * v.x() + std::cos(yaw) * v.y(), s.x(state::kRpyRate + 2));
    ++n;
  }
  return n > 0 ? Vec3(sum / n) : Vec3::Zero();
}

double minHeight(const ClosedLoopResult& r) {
  double h = 1e9;
  for (const ClosedLoopSample& s : r.samples) {
    h = std::min(h, s.x(state::kPos + 2) - s.x(state::kFoot + 2));
  }
  return h;
}

TEST(MpcClosedLoop, WalksForwardAt0p4For20sTrackingTheVelocity) {
  ClosedLoopScenario sc;
  sc.name = "walk_forward";
  sc.duration = 20.0;
  sc.command = {0.4, 0.0, 0.0};
  const ClosedLoopResult r = run(sc);
  ASSERT_FALSE(r.fell) << r.fall_reason << " at t = " << r.fall_time;
  const Vec3 v = meanVelocity(r, 3.0);
  EXPECT_NEAR(v.x(), 0.4, 0.05);
  EXPECT_NEAR(v.y(), 0.0, 0.05);
  EXPECT_EQ(r.mpc_not_solved, 0) << r.last_failure;
  EXPECT_LT(r.max_violation, kViolationTolerance);
  EXPECT_GT(minHeight(r), 0.3);
  EXPECT_GE(r.footsteps.size(), 50u);
}

TEST(MpcClosedLoop, WalksForwardAtTheEndsOfTheRateRangeAndWithTheHlipReference) {
  struct Case {
    const char* name;
    double rate_hz;
    FootholdReference reference;
  };
  for (const Case& c : {Case{"walk_25hz", 25.0, FootholdReference::kCapturePoint},
                        Case{"walk_100hz", 100.0, FootholdReference::kCapturePoint},
                        Case{"walk_hlip", 50.0, FootholdReference::kHlip}}) {
    MpcSettings s;
    s.foothold_reference = c.reference;
    ClosedLoopScenario sc;
    sc.name = c.name;
    sc.duration = 6.0;
    sc.mpc_rate_hz = c.rate_hz;
    sc.command = {0.4, 0.0, 0.0};
    const ClosedLoopResult r = run(sc, s);
    ASSERT_FALSE(r.fell) << c.name << ": " << r.fall_reason << " at t = " << r.fall_time;
    EXPECT_NEAR(meanVelocity(r, 2.0).x(), 0.4, 0.05) << c.name;
    EXPECT_EQ(r.mpc_not_solved, 0) << c.name << ": " << r.last_failure;
  }
}

TEST(MpcClosedLoop, WalksSidewaysAt0p2) {
  ClosedLoopScenario sc;
  sc.name = "walk_sideways";
  sc.duration = 8.0;
  sc.command = {0.0, 0.2, 0.0};
  const ClosedLoopResult r = run(sc);
  ASSERT_FALSE(r.fell) << r.fall_reason << " at t = " << r.fall_time;
  const Vec3 v = meanVelocity(r, 2.0);
  EXPECT_NEAR(v.y(), 0.2, 0.05);
  EXPECT_NEAR(v.x(), 0.0, 0.05);
  EXPECT_EQ(r.mpc_not_solved, 0) << r.last_failure;
}

TEST(MpcClosedLoop, TurnsAt0p3RadPerSecond) {
  ClosedLoopScenario sc;
  sc.name = "turn";
  sc.duration = 8.0;
  sc.command = {0.2, 0.0, 0.3};
  const ClosedLoopResult r = run(sc);
  ASSERT_FALSE(r.fell) << r.fall_reason << " at t = " << r.fall_time;
  const Vec3 v = meanVelocity(r, 2.0);
  EXPECT_NEAR(v.z(), 0.3, 0.05);
  EXPECT_NEAR(v.x(), 0.2, 0.05);
  EXPECT_EQ(r.mpc_not_solved, 0) << r.last_failure;
}

TEST(MpcClosedLoop, SurvivesThePapersPersistentPush) {
  // the paper's Sec. IV-C: Fx = −50 N and τy = 20 N m at the CoM for 2.5 s, from standing
  ClosedLoopScenario sc;
  sc.name = "push_paper";
  sc.duration = 6.0;
  sc.disturbances.push_back({1.0, 2.5, {Vec3(-50.0, 0.0, 0.0), Vec3(0.0, 20.0, 0.0)}});
  const ClosedLoopResult r = run(sc);
  ASSERT_FALSE(r.fell) << r.fall_reason << " at t = " << r.fall_time;
  EXPECT_GT(minHeight(r), 0.3);
  EXPECT_LT(r.max_violation, kViolationTolerance);
}

TEST(MpcClosedLoop, UnsurvivablePushIsDetectedAsAFall) {
  // a pure force far beyond what stepping can absorb: the loop must end with a detected fall
  ClosedLoopScenario sc;
  sc.name = "push_unsurvivable";
  sc.duration = 6.0;
  sc.disturbances.push_back({1.0, 2.5, {Vec3(-400.0, 0.0, 0.0), Vec3::Zero()}});
  const ClosedLoopResult r = run(sc);
  EXPECT_TRUE(r.fell);
  EXPECT_GT(r.fall_time, 1.0);
  EXPECT_LT(r.fall_time, 3.5);
  EXPECT_FALSE(r.fall_reason.empty());
}

}  // namespace
}  // namespace stride::mpc
