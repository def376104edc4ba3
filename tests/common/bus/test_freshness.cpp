// stride::bus::SampleFreshness (freshness.hpp): sequence going backwards, repeats, writer restarts,
// stale and future sim times, several writers on one stream.
#include <gtest/gtest.h>

#include "stride/bus/freshness.hpp"

namespace {

using stride::bus::FreshnessLimits;
using stride::bus::SampleFreshness;
using stride::bus::SampleVerdict;

stride::msg::MessageHeader header(const char* source, std::uint64_t seq, std::int64_t sim_ns,
                                  std::int64_t wall_ns) {
  stride::msg::MessageHeader h;
  (void)h.source_id.assign(source);
  h.seq = seq;
  h.sim_time_ns = sim_ns;
  h.wall_time_ns = wall_ns;
  return h;
}

TEST(SampleFreshness, AcceptsAnIncreasingStreamAndRejectsRepeatsAndReplays) {
  SampleFreshness f;
  EXPECT_EQ(f.check(header("plant", 1, 0, 100), -1), SampleVerdict::kAccept);
  EXPECT_EQ(f.check(header("plant", 2, 1, 200), -1), SampleVerdict::kAccept);
  EXPECT_EQ(f.check(header("plant", 2, 1, 200), -1), SampleVerdict::kRepeated);
  EXPECT_EQ(f.check(header("plant", 1, 0, 100), -1), SampleVerdict::kBackwards);  // replay
  EXPECT_EQ(f.check(header("plant", 1, 0, 150), -1), SampleVerdict::kBackwards);  // old wall time
  EXPECT_EQ(f.check(header("plant", 5, 4, 500), -1), SampleVerdict::kAccept);    // gaps are fine
  EXPECT_EQ(f.counts().accepted, 3u);
  EXPECT_EQ(f.counts().repeated, 1u);
  EXPECT_EQ(f.counts().backwards, 2u);
  EXPECT_EQ(f.rejected(), 3u);
}

TEST(SampleFreshness, AWriterThatRestartsIsAcceptedAndCounted) {
  SampleFreshness f;
  ASSERT_EQ(f.check(header("wbc", 900, 0, 1000), -1), SampleVerdict::kAccept);
  // a restarted process numbers from 1 again, with a later CLOCK_MONOTONIC stamp
  EXPECT_EQ(f.check(header("wbc", 1, 0, 5000), -1), SampleVerdict::kAccept);
  EXPECT_EQ(f.check(header("wbc", 2, 0, 5001), -1), SampleVerdict::kAccept);
  EXPECT_EQ(f.counts().restarts, 1u);
}

TEST(SampleFreshness, StaleAndFutureSimTimesAgainstTheReference) {
  SampleFreshness f(FreshnessLimits{.max_age_ns = 20'000'000, .max_lead_ns = 5'000'000});
  const std::int64_t now = 1'000'000'000;
  EXPECT_EQ(f.check(header("plant", 1, now, 1), now), SampleVerdict::kAccept);
  EXPECT_EQ(f.check(header("plant", 2, now - 20'000'000, 2), now), SampleVerdict::kAccept);
  EXPECT_EQ(f.check(header("plant", 3, now - 20'000'001, 3), now), SampleVerdict::kStale);
  EXPECT_EQ(f.check(header("plant", 4, now + 5'000'001, 4), now), SampleVerdict::kFuture);
  EXPECT_EQ(f.check(header("plant", 5, now + 5'000'000, 5), now), SampleVerdict::kAccept);
  EXPECT_EQ(f.counts().stale, 1u);
  EXPECT_EQ(f.counts().future, 1u);
  // a sample rejected for its time does not advance the sequence: seq 4 is still new
  EXPECT_EQ(f.check(header("plant", 6, now, 6), now), SampleVerdict::kAccept);
}

TEST(SampleFreshness, WritersAreTrackedApartAndTheOldestIsForgotten) {
  SampleFreshness f;
  EXPECT_EQ(f.check(header("wbc", 10, 0, 10), -1), SampleVerdict::kAccept);
  EXPECT_EQ(f.check(header("rogue", 3, 0, 11), -1), SampleVerdict::kAccept);  // its own stream
  EXPECT_EQ(f.check(header("wbc", 11, 0, 12), -1), SampleVerdict::kAccept);
  EXPECT_EQ(f.check(header("rogue", 2, 0, 9), -1), SampleVerdict::kBackwards);
  for (const char* s : {"a", "b", "c", "d"}) EXPECT_EQ(f.check(header(s, 1, 0, 1), -1), SampleVerdict::kAccept);
  // "wbc" was the least recently seen and has been forgotten: its stream starts again
  EXPECT_EQ(f.check(header("wbc", 1, 0, 1), -1), SampleVerdict::kAccept);
}

}  // namespace
