// The control tick (updateState + solve, double and single support) does no heap allocation.
// malloc is interposed for this binary (glibc's __libc_malloc does the work), so allocations from
// every library the tick calls (model, qp, Eigen, std) are seen, not only those of Eigen objects.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>

#include "stride/test_support/malloc_counter.hpp"
#include "tsc_fixture.hpp"

using stride::test_support::g_allocations;
using stride::test_support::g_counting;

namespace {

using namespace stride::wbc;
using stride::test_support::robotModel;
using stride::wbc::testing::comHeightAboveSoles;
using stride::wbc::testing::standingQ;
using stride::wbc::testing::testSettings;
using stride::wbc::testing::zeroV;

TEST(TscAllocation, TickDoesNotAllocate) {
  const TaskSpaceController tsc(robotModel(), testSettings());
  TscWorkspace ws(robotModel(), tsc.settings());
  const Eigen::VectorXd q = standingQ();
  Eigen::VectorXd v = zeroV();
  v(8) = 0.1;  // some motion, so that the velocity terms are exercised
  ASSERT_TRUE(tsc.updateState(q, v, ws));
  TscReference standing = tsc.standingReference(ws, comHeightAboveSoles(ws));
  TscReference single = standing;
  single.contact = ContactState::kLeftStance;
  single.com_position.head<2>() = ws.X_WF[1].translation.head<2>();
  single.swing.position = ws.X_WF[0].translation + Eigen::Vector3d(0, 0, 0.03);
  // warm-up: both problem sizes once
  ASSERT_EQ(tsc.solve(standing, ws), TscStatus::kSolved);
  ASSERT_EQ(tsc.solve(single, ws), TscStatus::kSolved);

  g_allocations = 0;
  g_counting = true;
  bool ok = tsc.updateState(q, v, ws);
  const TscStatus a = tsc.solve(standing, ws);
  ok = ok && tsc.updateState(q, v, ws);
  const TscStatus b = tsc.solve(single, ws);
  const TscStatus c = tsc.solve(standing, ws);
  g_counting = false;
  EXPECT_TRUE(ok);
  EXPECT_EQ(a, TscStatus::kSolved);
  EXPECT_EQ(b, TscStatus::kSolved);
  EXPECT_EQ(c, TscStatus::kSolved);
  EXPECT_EQ(g_allocations.load(), 0) << "heap allocations inside the control tick";
}

TEST(TscAllocation, InterposerSeesAllocations) {
  // the counter itself works (a test that cannot fail is a defect)
  g_allocations = 0;
  g_counting = true;
  Eigen::VectorXd x(1000);
  x.setZero();
  g_counting = false;
  EXPECT_GE(g_allocations.load(), 1);
}

}  // namespace
