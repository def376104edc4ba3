// H-LIP against its own reduced model: the analytic orbit and gain, then the planner in closed loop
// on the LIP simulator with a passive ankle (the CoP is the foot point).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "stride/hlip/hlip.hpp"
#include "stride/planners/config.hpp"
#include "stride/planners/lip_simulator.hpp"

namespace stride::hlip {
namespace {

using planners::LipModel;
using planners::LipPush;
using planners::LipRunResult;
using planners::LipScenario;

const std::filesystem::path kRunDir = std::filesystem::path(STRIDE_BINARY_DIR) / "planner_runs";

// the paper's numbers: z0 = 0.648 m (stride's model), T = 0.38 s
LipModel paperModel() { return LipModel{}; }

TEST(HlipOrbit, MatchesTheAnalyticOrbitAt0p4) {
  const double lambda = paperModel().lambda();
  EXPECT_NEAR(lambda, 3.891, 1e-3);
  const StepToStep s = stepToStep(lambda, 0.38);
  const double u = 0.4 * 0.38;
  const Vec2 X = period1Orbit(s, u);
  EXPECT_NEAR(u, 0.152, 1e-12);
  EXPECT_NEAR(X(0), 0.076, 1e-9);  // p* = u*/2: the orbit is symmetric about the foot
  EXPECT_NEAR(X(1), 0.470, 5e-4);  // v* = λ (u*/2) coth(λT/2)
  EXPECT_NEAR(X(1), lambda * 0.5 * u / std::tanh(0.5 * lambda * 0.38), 1e-12);
  // it is a fixed point of the step-to-step map
  EXPECT_LT((s.A * X + s.B * u - X).norm(), 1e-12);
}

TEST(HlipOrbit, Period2LateralOrbitAlternates) {
  const StepToStep s = stepToStep(paperModel().lambda(), 0.38);
  const double w = 0.2;
  const Vec2 X_R = period2Orbit(s, +w, -w);  // end of a right stance: the left foot lands at +w
  const Vec2 X_L = period2Orbit(s, -w, +w);
  EXPECT_LT((s.A * X_R + s.B * w - X_L).norm(), 1e-12);
  EXPECT_LT((s.A * X_L + s.B * (-w) - X_R).norm(), 1e-12);
  EXPECT_NEAR(X_R(0), -X_L(0), 1e-12);
  EXPECT_GT(X_R(0), 0.0);  // over a right stance the CoM ends left of the right foot
}

TEST(HlipGain, DeadbeatGainMakesTheErrorMapNilpotent) {
  const double lambda = paperModel().lambda(), T = 0.38;
  const StepToStep s = stepToStep(lambda, T);
  const Gain K = deadbeatGain(lambda, T);
  EXPECT_NEAR(K(0), 1.0, 1e-15);
  EXPECT_NEAR(K(1), 0.285, 5e-4);
  const Mat2 closed = s.A + s.B * K;
  EXPECT_GT(closed.norm(), 0.1);               // not zero after one step in general ...
  EXPECT_LT((closed * closed).norm(), 1e-12);  // ... but after two
}

LipRunResult run(HlipPlanner& p, const LipScenario& sc) {
  const LipRunResult r = planners::runLipClosedLoop(p, p.model(), sc);
  planners::writeLipRunCsv(r, kRunDir / ("hlip_" + sc.name));
  return r;
}

TEST(HlipClosedLoop, WalksAt0p4OnTheAnalyticOrbit) {
  HlipPlanner planner(HlipSettings{}, paperModel());
  LipScenario sc;
  sc.name = "walk";
  sc.duration = 12.0;
  sc.passive_ankle = true;
  sc.command = {0.4, 0.0, 0.0};
  const LipRunResult r = run(planner, sc);
  ASSERT_FALSE(r.fell) << "at t = " << r.fall_time;
  // over whole steps after the ramp the mean velocity is u*/T exactly
  const double t0 = 0.38 * 10, t1 = 0.38 * 30;
  const Vec2 v = planners::meanVelocity(r, t0, t1);
  EXPECT_NEAR(v.x(), 0.4, 2e-3) << "measured " << v.x();
  EXPECT_NEAR(v.y(), 0.0, 2e-3) << "measured " << v.y();
  // every pre-impact state after the ramp is on the orbit
  int checked = 0;
  for (const auto& td : r.touchdowns) {
    if (td.t < 3.0) continue;
    EXPECT_NEAR(td.pre_impact_position.x(), 0.076, 1e-3) << "t = " << td.t;
    EXPECT_NEAR(td.pre_impact_velocity.x(), 0.470, 1e-3) << "t = " << td.t;
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

TEST(HlipClosedLoop, DeadbeatConvergesInTwoSteps) {
  // start off the orbit, stepping in place: the CoM 3 cm ahead of the stance foot and moving at
  // 0.2 m/s, and 1 cm and 0.05 m/s off the lateral orbit's post-impact state; the third pre-impact
  // state is on the orbit (two steps), in both axes, and no step saturates
  HlipPlanner planner(HlipSettings{}, paperModel());
  const StepToStep s = stepToStep(planner.lambda(), 0.38);
  const double w = 0.2;
  const Vec2 X_L = period2Orbit(s, -w, +w);  // the left stance before: it ended with step −w
  LipScenario sc;
  sc.name = "deadbeat";
  sc.duration = 3.0;
  sc.passive_ankle = true;
  sc.command_ramp = 0.0;
  sc.step_width = w;
  sc.initial_com_offset = Vec2(0.03, X_L(0) + w + 0.01);
  sc.initial_com_velocity = Vec2(0.2, X_L(1) - 0.05);
  const LipRunResult r = run(planner, sc);
  ASSERT_FALSE(r.fell);
  ASSERT_GE(r.touchdowns.size(), 5u);
  const Vec2 X_sag = period1Orbit(s, 0.0);  // zero: stepping in place
  double first_error = 0.0;
  for (std::size_t k = 0; k < r.touchdowns.size(); ++k) {
    const auto& td = r.touchdowns[k];
    const int stance = td.ended_stance_foot;
    const Vec2 X_lat =
        stance == planners::kRightFoot ? period2Orbit(s, 0.2, -0.2) : period2Orbit(s, -0.2, 0.2);
    const double e = (Vec2(td.pre_impact_position.x(), td.pre_impact_velocity.x()) - X_sag).norm() +
                     (Vec2(td.pre_impact_position.y(), td.pre_impact_velocity.y()) - X_lat).norm();
    if (k == 0) first_error = e;
    if (k >= 2) {
      EXPECT_LT(e, 1e-6) << "pre-impact state " << k << " off the orbit by " << e;
    }
  }
  EXPECT_GT(first_error, 0.05);  // the start really was off the orbit
  for (std::size_t k = 1; k < r.touchdowns.size(); ++k) {
    const double width = std::abs(r.touchdowns[k].position.y() - r.touchdowns[k - 1].position.y());
    EXPECT_GT(width, planner.settings().w_min + 1e-3) << "step " << k << " saturated";
    EXPECT_LT(width, planner.settings().dc_max.y() - 1e-3) << "step " << k << " saturated";
  }
}

TEST(HlipClosedLoop, RecoversFromAPushByStepping) {
  HlipPlanner planner(HlipSettings{}, paperModel());
  LipScenario sc;
  sc.name = "push";
  sc.duration = 8.0;
  sc.passive_ankle = true;
  sc.pushes.push_back({3.0, 0.2, Vec2(60.0, 30.0)});  // 12 N s forward, 6 N s to the left
  const LipRunResult r = run(planner, sc);
  ASSERT_FALSE(r.fell) << "at t = " << r.fall_time;
  // stepping in place again within two steps of the push ending (3.2 s)
  const Vec2 v_after = planners::meanVelocity(r, 0.38 * 12, 0.38 * 20);
  EXPECT_NEAR(v_after.x(), 0.0, 2e-3) << "measured " << v_after.x();
  EXPECT_NEAR(v_after.y(), 0.0, 2e-3) << "measured " << v_after.y();
  // it stepped: the largest forward step after the push
  double max_step = 0.0;
  for (std::size_t k = 1; k < r.touchdowns.size(); ++k) {
    max_step = std::max(max_step, r.touchdowns[k].position.x() - r.touchdowns[k - 1].position.x());
  }
  EXPECT_GT(max_step, 0.1);
}

TEST(HlipPlannerPlan, KnotsFollowTheLipAndAskForNoAnkleMoment) {
  HlipPlanner planner(HlipSettings{}, paperModel());
  planners::LipState x;
  x.time = 0.1;
  x.stance_start = 0.0;
  x.stance_foot = planners::kRightFoot;
  x.stance_position = Vec3(0.0, -0.1, 0.0);
  x.com = Vec3(0.02, -0.05, 0.648);
  x.com_velocity = Vec3(0.3, 0.1, 0.0);
  planners::LipPlan plan;
  ASSERT_TRUE(planner.plan(x, {0.4, 0.0, 0.0}, plan));
  EXPECT_NEAR(plan.start_time, 0.1, 1e-12);  // 0.1 s is on the 0.02 s grid
  EXPECT_EQ(plan.knot_count, 32);
  ASSERT_EQ(plan.footstep_count, 2);
  EXPECT_EQ(plan.footsteps[0].foot, planners::kLeftFoot);
  EXPECT_NEAR(plan.footsteps[0].touchdown_time, 0.38, 1e-12);
  for (int k = 0; k < plan.knot_count; ++k) {
    const auto& knot = plan.knots[static_cast<std::size_t>(k)];
    EXPECT_EQ((knot.cop - knot.foot).norm(), 0.0);  // passive ankle
    const Vec2 a = planner.lambda() * planner.lambda() * (knot.com - knot.foot).head<2>();
    EXPECT_LT((knot.com_acceleration.head<2>() - a).norm(), 1e-12);
  }
  // the knot at the touchdown time belongs to the new stance
  const auto& td_knot = plan.knots[14];  // 0.1 + 14 · 0.02 = 0.38
  EXPECT_EQ(td_knot.stance_foot, planners::kLeftFoot);
  EXPECT_EQ(plan.knots[13].stance_foot, planners::kRightFoot);
}

TEST(HlipSettingsFile, DeployedConfigIsTheDefaultsAndErrorsNameFileKeyValue) {
  const HlipSettings s = loadHlipSettings(STRIDE_SOURCE_DIR "/deploy/config/hlip.yaml");
  EXPECT_EQ(s.T_SSP, 0.38);
  EXPECT_TRUE(s.deadbeat);
  EXPECT_EQ(s.step_width, 0.2);
  const auto dir = std::filesystem::temp_directory_path() / "stride_hlip_settings";
  std::filesystem::create_directories(dir);
  const auto bad = [&](const std::string& text, const std::string& expect) {
    const auto path = dir / "bad.yaml";
    { std::ofstream(path) << text; }
    try {
      (void)loadHlipSettings(path);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const planners::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
    }
  };
  bad("T_SSP: fast\n", ":1: T_SSP = 'fast': not a number");
  bad("T_DSP: 0.1\n", ":1: T_DSP = '0.1': only T_DSP = 0");
  bad("lambda: 3\n", ":1: lambda: unknown key (known: K,");
  bad("w_min: 0.5\n", "w_min = '0.5': must be in [0, dc_max[1])");
  bad("K: [1, x]\n", "K[1]");
  bad("K: fast\n", "K = 'fast': expected deadbeat or a list");
}

}  // namespace
}  // namespace stride::hlip
