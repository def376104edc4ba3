// WMG (Herdt et al. 2010) against its own reduced model: the sampling and the QP, then the planner
// in closed loop on the LIP simulator, its CoP clamped onto the line foot.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "stride/planners/config.hpp"
#include "stride/planners/lip_simulator.hpp"
#include "stride/wmg/wmg.hpp"

namespace stride::wmg {
namespace {

using planners::LipModel;
using planners::LipRunResult;
using planners::LipScenario;

const std::filesystem::path kRunDir = std::filesystem::path(STRIDE_BINARY_DIR) / "planner_runs";

LipRunResult run(WmgPlanner& p, const LipScenario& sc) {
  const LipRunResult r = planners::runLipClosedLoop(p, p.model(), sc);
  planners::writeLipRunCsv(r, kRunDir / ("wmg_" + sc.name));
  return r;
}

TEST(WmgSampling, SamplesFollowTheStanceGridAndTouchdownsAreBoundaries) {
  const WmgSettings s;
  std::array<double, kMaxSamples> t{};
  std::array<int, kMaxSamples> stance{};
  // mid-stance: 0.1 s into a stance that began at 0
  const int used = sampleSchedule(s, 0.1, 0.0, t, stance);
  EXPECT_NEAR(t[0], 0.11, 1e-12);  // 0.02 + 0.09
  EXPECT_EQ(stance[0], 0);
  // the stance ends on a boundary, and the next one starts with the 0.02 s transition
  EXPECT_NEAR(t[3], 0.38, 1e-12);
  EXPECT_EQ(stance[3], 0);
  EXPECT_NEAR(t[4], 0.40, 1e-12);
  EXPECT_EQ(stance[4], 1);
  // 4 + 3 x 5 samples, then the transition sample of the fifth stance
  EXPECT_EQ(used, 4);
  EXPECT_NEAR(t[static_cast<std::size_t>(s.N - 1)], 0.38 * 4 + 0.02, 1e-12);
  EXPECT_EQ(stance[static_cast<std::size_t>(s.N - 1)], 4);
  // just before a boundary the first sample is merged with the next one
  (void)sampleSchedule(s, 0.108, 0.0, t, stance);
  EXPECT_NEAR(t[0], 0.20, 1e-12);
}

TEST(WmgPlannerPlan, QpKeepsTheCopOnTheFootAtEverySample) {
  WmgPlanner planner(WmgSettings{}, LipModel{});
  planners::LipState x;
  x.time = 0.1;
  x.stance_foot = planners::kRightFoot;
  x.stance_position = Vec3(0.0, -0.1, 0.0);
  x.com = Vec3(0.0, -0.06, 0.648);
  x.com_velocity = Vec3(0.3, 0.1, 0.0);
  planners::LipPlan plan;
  ASSERT_TRUE(planner.plan(x, {0.4, 0.0, 0.0}, plan)) << qp::toString(plan.qp_status);
  EXPECT_EQ(planner.result().status, qp::QpStatus::kSolved);
  EXPECT_LT(planner.result().primal_residual, 1e-8);
  for (int i = 0; i < planner.sampleCount(); ++i) {
    const int j = planner.sampleStance(i);
    const double out = planners::distanceOutsideFoot(planner.sampleCop(i), planner.foothold(j),
                                                     planner.footholdYaw(j), planner.model(),
                                                     planner.settings().cop_half_width);
    EXPECT_LT(out, 1e-7) << "sample " << i;
  }
  // the first foothold is the left foot, to the left of the right one, in reach
  ASSERT_EQ(plan.footstep_count, 2);
  EXPECT_EQ(plan.footsteps[0].foot, planners::kLeftFoot);
  const Vec3 step = plan.footsteps[0].position - x.stance_position;
  EXPECT_GE(step.y(), planner.settings().w_min - 1e-9);
  EXPECT_LE(std::abs(step.x()), planner.settings().dc_max.x() + 1e-9);
  // the knots are the cart-table: CoP = c − (h/g) c̈ on the knot's foot
  const double h = planner.model().z0, g = planner.model().gravity;
  for (int k = 1; k < plan.knot_count; ++k) {
    const auto& knot = plan.knots[static_cast<std::size_t>(k)];
    const auto& prev = plan.knots[static_cast<std::size_t>(k - 1)];
    if (prev.stance_foot != knot.stance_foot)
      continue;  // a touchdown knot: CoP clamped on the new foot
    const Vec2 z = knot.com.head<2>() - h / g * knot.com_acceleration.head<2>();
    EXPECT_LT((z - knot.cop.head<2>()).norm(), 2e-3) << "knot " << k;
  }
}

TEST(WmgClosedLoop, WalksAt0p4WithTheCopInTheFoot) {
  WmgPlanner planner(WmgSettings{}, LipModel{});
  LipScenario sc;
  sc.name = "walk";
  sc.duration = 12.0;
  sc.command = {0.4, 0.0, 0.0};
  const LipRunResult r = run(planner, sc);
  ASSERT_FALSE(r.fell) << "at t = " << r.fall_time;
  EXPECT_EQ(r.failed_plans, 0);
  const Vec2 v = planners::meanVelocity(r, 0.38 * 10, 0.38 * 30);
  EXPECT_NEAR(v.x(), 0.4, 0.01) << "measured " << v.x();
  EXPECT_NEAR(v.y(), 0.0, 0.01) << "measured " << v.y();
  // the planned CoP leaves the foot only in the transition sample after a touchdown
  const double steps = sc.duration / 0.38;
  EXPECT_LT(r.clamped_time, steps * 0.02 + 0.02) << "s with the CoP clamped onto the foot";
  std::printf(
      "wmg walk: v = (%.4f, %.4f) m/s, CoP clamped %.3f s of %.1f s, max outside %.4f m, "
      "max plan time %.2f ms\n",
      v.x(), v.y(), r.clamped_time, sc.duration, r.max_cop_outside, r.max_total_time_s * 1e3);
}

TEST(WmgClosedLoop, RecoversFromAPushByStepping) {
  WmgPlanner planner(WmgSettings{}, LipModel{});
  LipScenario sc;
  sc.name = "push";
  sc.duration = 8.0;
  sc.pushes.push_back({3.0, 0.2, Vec2(60.0, 30.0)});
  const LipRunResult r = run(planner, sc);
  ASSERT_FALSE(r.fell) << "at t = " << r.fall_time;
  EXPECT_EQ(r.failed_plans, 0);
  const Vec2 v_after = planners::meanVelocity(r, 6.0, 8.0);
  EXPECT_NEAR(v_after.x(), 0.0, 0.01);
  EXPECT_NEAR(v_after.y(), 0.0, 0.01);
  double max_step = 0.0;
  for (std::size_t k = 1; k < r.touchdowns.size(); ++k) {
    max_step = std::max(max_step, r.touchdowns[k].position.x() - r.touchdowns[k - 1].position.x());
  }
  EXPECT_GT(max_step, 0.1);
}

TEST(WmgSettingsFile, DeployedConfigIsTheDefaultsAndErrorsNameFileKeyValue) {
  const WmgSettings s = loadWmgSettings(STRIDE_SOURCE_DIR "/deploy/config/wmg.yaml");
  const WmgSettings d;
  EXPECT_EQ(s.N, d.N);
  EXPECT_EQ(s.T_tr, d.T_tr);
  EXPECT_EQ(s.alpha, 1.0);
  EXPECT_EQ(s.beta, 1e-6);
  EXPECT_EQ(s.gamma, 1e-5);
  const auto dir = std::filesystem::temp_directory_path() / "stride_wmg_settings";
  std::filesystem::create_directories(dir);
  const auto bad = [&](const std::string& text, const std::string& expect) {
    const auto path = dir / "bad.yaml";
    { std::ofstream(path) << text; }
    try {
      (void)loadWmgSettings(path);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const planners::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
    }
  };
  bad("N: 100\n", ":1: N = '100': expected an integer in [1, 64]");
  bad("N: 2.5\n", ":1: N = '2.5': expected an integer");
  bad("N: 21\n", "N = '21': must cover one stance and at most 4");
  bad("gamma: 0\n", "gamma = '0': must be > 0");
  bad("alpha: 1\nlambda: 3\n", ":2: lambda: unknown key (known: N, T_st,");
  bad("dc_max: 0.5\n", ":1: dc_max = '0.5': expected a list of 2 numbers");
}

}  // namespace
}  // namespace stride::wmg
