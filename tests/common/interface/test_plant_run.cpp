// PlantRunWatch (stride/interface/plant_run.hpp): a restarted plant is a new run for the services
// that read its states; a re-sent or rogue old state while states flow is not
// (docs/reliability.md "The plant killed mid-walk").
#include <gtest/gtest.h>

#include "stride/interface/plant_run.hpp"

namespace {

using stride::interface::PlantRunWatch;
constexpr std::int64_t kMs = 1'000'000;

TEST(PlantRunWatch, AnEarlierTickAfterASilenceIsANewRun) {
  PlantRunWatch w(0.5);
  std::int64_t t = 1000 * kMs;
  for (std::uint64_t tick = 0; tick <= 3175; ++tick, t += kMs) EXPECT_FALSE(w.newRun(tick, t));
  // the plant is killed; a new one starts its scenario at tick 0 five seconds later
  t += 5000 * kMs;
  EXPECT_TRUE(w.newRun(0, t));
  EXPECT_EQ(w.previousTick(), 3175u);
  EXPECT_NEAR(w.silenceS(), 5.0, 0.01);
  EXPECT_EQ(w.newRuns(), 1u);
  // and its states go on from there, not a new run each
  for (std::uint64_t tick = 0; tick <= 100; ++tick) EXPECT_FALSE(w.newRun(tick, t += kMs));
}

TEST(PlantRunWatch, AnOldTickWhileStatesFlowIsNotANewRunAndDoesNotMoveTheMark) {
  PlantRunWatch w(0.5);
  std::int64_t t = 0;
  for (std::uint64_t tick = 0; tick <= 2000; ++tick) EXPECT_FALSE(w.newRun(tick, t += kMs));
  // a rogue (or a late copy) with tick 5, then the plant goes on
  EXPECT_FALSE(w.newRun(5, t += kMs));
  EXPECT_FALSE(w.newRun(2001, t += kMs));
  // a rogue's old ticks 0.4 s apart never make a silence of 0.5 s
  for (int i = 0; i < 10; ++i) EXPECT_FALSE(w.newRun(3, t += 400 * kMs));
  EXPECT_EQ(w.newRuns(), 0u);
}

TEST(PlantRunWatch, ASilenceAloneIsNotANewRun) {
  // the same plant after a stall (SIGSTOP, a loaded machine): its tick goes on
  PlantRunWatch w(0.5);
  EXPECT_FALSE(w.newRun(10, 0));
  EXPECT_FALSE(w.newRun(11, 3000 * kMs));
  EXPECT_FALSE(w.newRun(11, 6000 * kMs));  // a re-sent copy of the same tick after a silence
  EXPECT_EQ(w.newRuns(), 0u);
}

}  // namespace
