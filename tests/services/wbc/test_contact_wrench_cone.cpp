// The wbc's use of the line-foot contact wrench cone. The cone's rows themselves (eq. (CWC1), the
// m_z rows, the brute-force heel/toe membership check) are tested once, in
// tests/common/math/test_line_foot_cone.cpp; here: the TSC builds its cone from ContactSettings
// (μ, F_z^max) and the model's heel/toe lengths, not from the settings' placeholder lengths.
#include <gtest/gtest.h>

#include "stride/math/line_foot_cone.hpp"
#include "tsc_fixture.hpp"

namespace {

using stride::test_support::robotModel;
using stride::wbc::testing::testSettings;
namespace model = stride::model;

TEST(WbcLineFootCone, TscConeUsesContactSettingsAndTheModelsHeelAndToe) {
  const model::RobotModel& m = robotModel();
  stride::wbc::TscSettings s = testSettings();
  s.contact.mu = 0.45;
  s.contact.F_z_max = 420.0;
  s.contact.l_h = s.contact.l_t = 1.0;  // placeholders: the controller takes them from the model
  const stride::wbc::TaskSpaceController tsc(m, s);
  const double l_h = m.lHeel(model::Foot::kRight), l_t = m.lToe(model::Foot::kRight);
  EXPECT_EQ(tsc.settings().contact.l_h, l_h);
  EXPECT_EQ(tsc.settings().contact.l_t, l_t);
  // both feet share one geometry
  EXPECT_EQ(m.lHeel(model::Foot::kLeft), l_h);
  EXPECT_EQ(m.lToe(model::Foot::kLeft), l_t);
  const stride::math::LineFootCone expected =
      stride::math::lineFootCone({.mu = 0.45, .l_t = l_t, .l_h = l_h, .F_z_max = 420.0});
  EXPECT_EQ(tsc.cone().A, expected.A);
  EXPECT_EQ(tsc.cone().b, expected.b);
  EXPECT_EQ(tsc.cone().A_eq, expected.A_eq);
  // all weight on the model's heel is on the boundary of the TSC's cone
  stride::math::Wrench on_heel;
  on_heel << 0, 0, 100, 0, 100 * l_h, 0;
  EXPECT_NEAR((tsc.cone().A * on_heel - tsc.cone().b).maxCoeff(), 0.0, 1e-12);
}

}  // namespace
