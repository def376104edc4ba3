// Closed-loop tests of the MPC on the nonlinear SRBM simulator (eq. nonlin_dyn, RK4 at 1 kHz,
// MPC at a fixed rate with zero-order hold). Each run writes <build>/mpc_runs/<name>.csv for
// stride-plot (docs/viewer.md). The runs are deterministic: the bounds sit about twice above the
// measured values (docs/mpc.md "Measured"), and the 20 s walk's criterion is also run on the MPC
// without its disturbance observer (disturbance_gain = 0), which it must refuse (issue #19).
//
// Measured (max |pitch| over the run, max |roll| after 3 s, means after 3 s; identical under 4
// busy loops):
//   walk_forward 20 s   v_x 0.397, v_y -0.002 m/s; pitch 0.039, roll 0.129 rad; CoM height 0.638 m
//   the same, disturbance_gain = 0: v_x 0.402 m/s; pitch 0.488 rad (refused on it)
//   walk_sideways 8 s   v_y 0.184, v_x -1e-4 m/s; pitch 0.0015, roll 0.218 rad
//   turn 8 s            v_x 0.206, v_y -0.024 m/s, yaw rate 0.300 rad/s; pitch 0.0099, roll 0.146
//   push_paper 6 s      pitch 0.047 rad, CoM height 0.638 m, 0.197 m back at the furthest; 1.5 s
//                       after the push: pitch 0.0021 rad, height 0.643 m, at rest
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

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

double minHeight(const ClosedLoopResult& r, double t0 = 0.0) {
  double h = 1e9;
  for (const ClosedLoopSample& s : r.samples) {
    if (s.t >= t0) h = std::min(h, s.x(state::kPos + 2) - s.x(state::kFoot + 2));
  }
  return h;
}

// Largest |Θ_axis| (0 roll, 1 pitch) over [t0, t1].
double maxAbsAngle(const ClosedLoopResult& r, int axis, double t0 = 0.0, double t1 = 1e9) {
  double m = 0.0;
  for (const ClosedLoopSample& s : r.samples) {
    if (s.t >= t0 && s.t <= t1) m = std::max(m, std::abs(s.x(state::kRpy + axis)));
  }
  return m;
}

// The defaults are the 20 s forward walk's bounds.
struct WalkCriterion {
  Vec3 command{Vec3::Zero()};  // v_x, v_y, ψ̇ commanded
  double velocity_rel{0.05};   // tolerance on each commanded component, relative (0.75 % measured)
  double velocity_abs{0.01};   // tolerance on each component commanded 0, m/s or rad/s (0.002)
  double max_pitch{0.08};      // rad, over the whole run (0.039; without the observer 0.488)
  double max_roll{0.2};        // rad, after 3 s, the first steps' roll decayed (0.129)
  double min_height{0.62};     // m, CoM above the stance foot (0.638, standing 0.64)
};

/// The walking tests' criterion: no fall, no failed solve, the velocity tracked, the torso level
/// and at height. One function for the real runs and for the regression check that refuses the MPC
/// without its disturbance observer.
::testing::AssertionResult walksAsCommanded(const ClosedLoopResult& r, const WalkCriterion& c) {
  std::ostringstream why;
  bool ok = true;
  auto check = [&](bool pass, const std::string& what, double value, double bound) {
    why << (pass ? "" : "FAILED ") << what << " " << value << " (bound " << bound << "); ";
    ok = ok && pass;
  };
  if (r.fell) {
    why << "FAILED fell: " << r.fall_reason << " at t = " << r.fall_time << "; ";
    ok = false;
  }
  check(r.mpc_not_solved == 0, "not solved", r.mpc_not_solved, 0);
  check(r.max_violation < kViolationTolerance, "max violation", r.max_violation,
        kViolationTolerance);
  const Vec3 v = meanVelocity(r, 3.0);
  const char* names[3] = {"mean v_x", "mean v_y", "mean yaw rate"};
  for (int i = 0; i < 3; ++i) {
    const double tol =
        c.command(i) != 0.0 ? c.velocity_rel * std::abs(c.command(i)) : c.velocity_abs;
    check(std::abs(v(i) - c.command(i)) <= tol, names[i], v(i), tol);
  }
  const double pitch = maxAbsAngle(r, 1), roll = maxAbsAngle(r, 0, 3.0), h = minHeight(r);
  check(pitch <= c.max_pitch, "max |pitch|", pitch, c.max_pitch);
  check(roll <= c.max_roll, "max |roll| after 3 s", roll, c.max_roll);
  check(h >= c.min_height, "min CoM height", h, c.min_height);
  return ok ? ::testing::AssertionSuccess() << why.str()
            : ::testing::AssertionFailure() << why.str();
}

ClosedLoopScenario forwardWalk(const std::string& name) {
  ClosedLoopScenario sc;
  sc.name = name;
  sc.duration = 20.0;
  sc.command = {0.4, 0.0, 0.0};
  return sc;
}

TEST(MpcClosedLoop, WalksForwardAt0p4For20sTrackingTheVelocity) {
  const ClosedLoopResult r = run(forwardWalk("walk_forward"));
  EXPECT_TRUE(walksAsCommanded(r, {.command = {0.4, 0.0, 0.0}}));
  EXPECT_LE(maxAbsAngle(r, 1), 0.04) << "docs/mpc.md: max pitch 0.04 rad";
  EXPECT_GE(r.footsteps.size(), 50u);
}

TEST(MpcClosedLoop, TheWalkingCriterionRefusesTheMpcWithoutItsDisturbanceObserver) {
  // departure 2 of docs/mpc.md off (the paper's MPC): the walk pitches the torso steadily
  MpcSettings s;
  s.disturbance_gain = 0.0;
  const ClosedLoopResult r = run(forwardWalk("walk_forward_no_observer"), s);
  EXPECT_FALSE(walksAsCommanded(r, {.command = {0.4, 0.0, 0.0}}));
  EXPECT_GT(maxAbsAngle(r, 1), 0.3) << "refused on its pitch (docs/mpc.md: about 0.3 rad)";
}

TEST(MpcClosedLoop, WalksForwardAtTheEndsOfTheRateRangeAndWithTheHlipReference) {
  struct Case {
    const char* name;
    double rate_hz;
    FootholdReference reference;
    double max_pitch, velocity_abs;  // measured: pitch 0.055 / 0.0032 / 0.0101 rad, |v_y| 0.019 /
                                     // 0.0016 / 0.0014 m/s; v_x within 1.8 % of 0.4
  };
  for (const Case& c : {Case{"walk_25hz", 25.0, FootholdReference::kCapturePoint, 0.08, 0.04},
                        Case{"walk_100hz", 100.0, FootholdReference::kCapturePoint, 0.01, 0.01},
                        Case{"walk_hlip", 50.0, FootholdReference::kHlip, 0.02, 0.01}}) {
    MpcSettings s;
    s.foothold_reference = c.reference;
    ClosedLoopScenario sc;
    sc.name = c.name;
    sc.duration = 6.0;
    sc.mpc_rate_hz = c.rate_hz;
    sc.command = {0.4, 0.0, 0.0};
    const ClosedLoopResult r = run(sc, s);
    EXPECT_TRUE(walksAsCommanded(
        r, {.command = {0.4, 0.0, 0.0}, .velocity_abs = c.velocity_abs, .max_pitch = c.max_pitch}))
        << c.name;
  }
}

TEST(MpcClosedLoop, WalksSidewaysAt0p2) {
  ClosedLoopScenario sc;
  sc.name = "walk_sideways";
  sc.duration = 8.0;
  sc.command = {0.0, 0.2, 0.0};
  const ClosedLoopResult r = run(sc);
  // 8 % under the command (docs/mpc.md); the roll of sideways steps stays
  EXPECT_TRUE(walksAsCommanded(
      r, {.command = {0.0, 0.2, 0.0}, .velocity_rel = 0.15, .max_pitch = 0.005, .max_roll = 0.3}));
}

TEST(MpcClosedLoop, TurnsAt0p3RadPerSecond) {
  ClosedLoopScenario sc;
  sc.name = "turn";
  sc.duration = 8.0;
  sc.command = {0.2, 0.0, 0.3};
  const ClosedLoopResult r = run(sc);
  // the heading-frame v_y of a turning walk is 0.024 m/s, outward
  EXPECT_TRUE(walksAsCommanded(r, {.command = {0.2, 0.0, 0.3},
                                   .velocity_rel = 0.07,
                                   .velocity_abs = 0.05,
                                   .max_pitch = 0.02,
                                   .max_roll = 0.25}));
}

TEST(MpcClosedLoop, SurvivesThePapersPersistentPush) {
  // the paper's Sec. IV-C: Fx = −50 N and τy = 20 N m at the CoM for 2.5 s, from standing
  ClosedLoopScenario sc;
  sc.name = "push_paper";
  sc.duration = 6.0;
  sc.disturbances.push_back({1.0, 2.5, {Vec3(-50.0, 0.0, 0.0), Vec3(0.0, 20.0, 0.0)}});
  const ClosedLoopResult r = run(sc);
  ASSERT_FALSE(r.fell) << r.fall_reason << " at t = " << r.fall_time;
  EXPECT_EQ(r.mpc_not_solved, 0) << r.last_failure;
  EXPECT_LT(r.max_violation, kViolationTolerance);
  // docs/mpc.md: max pitch 0.047 rad, min CoM height 0.638 m, drifts 0.2 m back and recovers
  EXPECT_LE(maxAbsAngle(r, 1), 0.05) << "max |pitch| (rad)";
  EXPECT_LE(maxAbsAngle(r, 0), 0.25) << "max |roll| (rad; 0.17 on the first step)";
  EXPECT_GE(minHeight(r), 0.63) << "min CoM height (m)";
  double x_min = 1e9;
  for (const ClosedLoopSample& s : r.samples) x_min = std::min(x_min, s.x(state::kPos));
  EXPECT_LT(x_min, -0.15) << "pushed back (m)";
  EXPECT_GT(x_min, -0.25) << "pushed back (m)";
  // recovered 1.5 s after the push ends: level, at height, at rest
  EXPECT_LE(maxAbsAngle(r, 1, 5.0), 0.005) << "max |pitch| after 5 s (rad; 0.0021)";
  EXPECT_GE(minHeight(r, 5.0), 0.635) << "min CoM height after 5 s (m; 0.643)";
  const Vec3 v = meanVelocity(r, 5.0);
  EXPECT_LT(std::hypot(v.x(), v.y()), 0.02) << "mean speed after 5 s (m/s)";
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
