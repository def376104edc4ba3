// Sequence and sim-time checks of incoming samples, for the services' nodes (issue #16 §2).
//
// The bus already rejects non-finite values on every read. What it cannot judge alone is whether a
// sample is *new*: a sequence number that goes backwards (a replay, a rogue writer), a sim time far
// behind or ahead of the receiver's. A node keeps one SampleFreshness per input stream and calls
// check() on each sample before using it:
//
//   SampleFreshness state_freshness({.max_age_ns = 20'000'000, .max_lead_ns = 20'000'000});
//   if (state_freshness.check(state.header, plant_sim_time_ns) != SampleVerdict::kAccept) skip it;
//
// Sequence numbers are per writer (stride::bus::Writer numbers its samples 1, 2, ...), so they are
// tracked per header.source_id, for up to kMaxSources writers (the oldest is forgotten beyond).
// A writer that restarts begins again at 1: a lower sequence number with a *later* wall_time_ns
// (CLOCK_MONOTONIC, which a restart on the same host does not reset) is accepted as a restart and
// counted; a lower or equal one without a later wall time is a replay and rejected. Allocation-free.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "stride/msg/messages.hpp"

namespace stride::bus {

enum class SampleVerdict : std::uint8_t {
  kAccept,     // new: use it
  kRepeated,   // same sequence number as the last one of this writer (a duplicate)
  kBackwards,  // lower sequence number without a later wall time (a replay)
  kStale,      // sim time more than max_age_ns behind the reference
  kFuture,     // sim time more than max_lead_ns ahead of the reference
};

[[nodiscard]] constexpr std::string_view toString(SampleVerdict v) {
  switch (v) {
    case SampleVerdict::kAccept: return "accept";
    case SampleVerdict::kRepeated: return "repeated";
    case SampleVerdict::kBackwards: return "backwards";
    case SampleVerdict::kStale: return "stale";
    case SampleVerdict::kFuture: return "future";
  }
  return "?";
}

struct FreshnessLimits {
  std::int64_t max_age_ns{-1};   // < 0: no staleness check
  std::int64_t max_lead_ns{-1};  // < 0: no future check
};

struct FreshnessCounts {
  std::uint64_t accepted{0}, repeated{0}, backwards{0}, stale{0}, future{0}, restarts{0};
};

class SampleFreshness {
 public:
  static constexpr std::size_t kMaxSources = 4;

  explicit SampleFreshness(FreshnessLimits limits = {}) : limits_(limits) {}

  /// reference_sim_ns: the receiver's notion of now in sim time (its own clock or state); with
  /// reference_sim_ns < 0 only the sequence is checked. Counts every verdict.
  SampleVerdict check(const msg::MessageHeader& h, std::int64_t reference_sim_ns) {
    const SampleVerdict v = judge(h, reference_sim_ns);
    switch (v) {
      case SampleVerdict::kAccept: ++counts_.accepted; break;
      case SampleVerdict::kRepeated: ++counts_.repeated; break;
      case SampleVerdict::kBackwards: ++counts_.backwards; break;
      case SampleVerdict::kStale: ++counts_.stale; break;
      case SampleVerdict::kFuture: ++counts_.future; break;
    }
    return v;
  }

  [[nodiscard]] const FreshnessCounts& counts() const { return counts_; }
  [[nodiscard]] std::uint64_t rejected() const {
    return counts_.repeated + counts_.backwards + counts_.stale + counts_.future;
  }
  void reset() { *this = SampleFreshness(limits_); }

 private:
  struct Source {
    msg::BoundedString<31> id{};
    std::uint64_t last_seq{0};
    std::int64_t last_wall_ns{0};
    std::uint64_t last_use{0};
    bool used{false};
  };

  SampleVerdict judge(const msg::MessageHeader& h, std::int64_t reference_sim_ns) {
    // sim time first: a sample rejected for its time does not advance the sequence
    if (reference_sim_ns >= 0) {
      if (limits_.max_age_ns >= 0 && h.sim_time_ns < reference_sim_ns - limits_.max_age_ns)
        return SampleVerdict::kStale;
      if (limits_.max_lead_ns >= 0 && h.sim_time_ns > reference_sim_ns + limits_.max_lead_ns)
        return SampleVerdict::kFuture;
    }
    Source& s = source(h.source_id.view());
    if (s.last_seq != 0) {
      if (h.seq == s.last_seq) return SampleVerdict::kRepeated;
      if (h.seq < s.last_seq) {
        if (h.wall_time_ns <= s.last_wall_ns) return SampleVerdict::kBackwards;
        ++counts_.restarts;  // the writer started over
      }
    }
    s.last_seq = h.seq;
    s.last_wall_ns = h.wall_time_ns;
    return SampleVerdict::kAccept;
  }

  Source& source(std::string_view id) {
    ++clock_;
    Source* oldest = &sources_[0];
    for (Source& s : sources_) {
      if (s.used && s.id.view() == id) {
        s.last_use = clock_;
        return s;
      }
      if (!s.used || (oldest->used && s.last_use < oldest->last_use)) oldest = &s;
    }
    *oldest = Source{};
    (void)oldest->id.assign(id);
    oldest->used = true;
    oldest->last_use = clock_;
    return *oldest;
  }

  FreshnessLimits limits_;
  FreshnessCounts counts_{};
  std::array<Source, kMaxSources> sources_{};
  std::uint64_t clock_{0};
};

}  // namespace stride::bus
