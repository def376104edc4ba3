// The lockstep handshake between the plant and the services (docs/deploy.md, "Lockstep").
//
// The plant publishes RobotState for tick k and steps only when
//   - the command writer (the whole-body controller) has answered it with a JointCommand whose
//     state_seq is that state's seq, and
//   - every service on its ack list that owes tick k has sent LockstepAck{tick = k}: a service
//     announces in each ack the next tick it must be waited for (next_tick), so the MPC at 50 Hz
//     is waited for every 20 ticks and not in between.
// A service publishes what it owes for tick k before it acks k. A consumer of that output (the
// controller taking the MPC's plan) may still receive the plant's next RobotState first, so each
// output announces the tick of the next one (LocomotionPlan.next_observation_tick) and the
// consumer, in lockstep, waits for that one before it uses a newer state: ScheduledInput below.
// Both rules make a lockstep run depend on the messages only, not on their arrival order.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "stride/msg/messages.hpp"

namespace stride::interface {

struct LockstepAckData {
  std::uint64_t tick{0};
  std::string_view service;
  std::uint64_t next_tick{0};  // 0: wait for this service at every tick
};

/// Fills every field but header.seq, header.wall_time_ns and header.source_id; header.sim_time_ns
/// is left to the caller (the sim time of `tick`).
void writeLockstepAck(const LockstepAckData& in, msg::LockstepAck& out);
void readLockstepAck(const msg::LockstepAck& in, LockstepAckData& out);

/// The plant's side: which services it must wait for at a tick, and whether they have answered.
/// Services are given by name at set-up; acks of other names are ignored. No allocation after
/// construction.
class AckGate {
 public:
  static constexpr int kMaxServices = 8;
  /// Throws std::invalid_argument for more than kMaxServices names.
  void setServices(const std::vector<std::string>& names);
  [[nodiscard]] int serviceCount() const { return count_; }

  /// An ack arrived (any thread-safety is the caller's). Acks for ticks already passed are kept
  /// only as announcements of the next tick.
  void receive(std::uint64_t tick, std::string_view service, std::uint64_t next_tick);
  /// True when every service that owes `tick` has acked it.
  [[nodiscard]] bool satisfied(std::uint64_t tick) const;
  /// The first service that owes `tick` and has not acked it, or "" (for error messages).
  [[nodiscard]] std::string_view missing(std::uint64_t tick) const;
  /// Whether service i owes `tick` (its announced next tick is at or before it).
  [[nodiscard]] bool owes(int i, std::uint64_t tick) const;
  /// The plant gave up waiting for `service` (it died, or its link is cut): it owes nothing until
  /// its next ack, which brings it back (a restarted planner). False for a name not on the list.
  bool drop(std::string_view service);
  [[nodiscard]] bool dropped(std::string_view service) const;

 private:
  struct Entry {
    std::string name;
    std::uint64_t next_required{0};  // the tick it owes next (0: the first tick it sees)
    std::uint64_t acked{0};          // the newest tick acked
    bool any{false};                 // acked at least once
    bool dropped{false};             // not waited for until it acks again
  };
  std::array<Entry, kMaxServices> entries_{};
  int count_{0};
};

/// A consumer's side, for one input that a lockstep producer announces ahead (e.g. plans): the tick
/// of the newest message taken, and the tick the producer promised next. In lockstep, a state of
/// tick k may be used once the input is current for it: no announced message with a tick < k is
/// still missing.
class ScheduledInput {
 public:
  /// A message stamped `tick` arrived, announcing `next_tick` (0: none).
  void received(std::uint64_t tick, std::uint64_t next_tick) {
    have_ = true;
    tick_ = tick;
    next_tick_ = next_tick;
  }
  /// True when a message with a tick < `state_tick` was announced and has not arrived.
  [[nodiscard]] bool missingFor(std::uint64_t state_tick) const {
    return have_ && next_tick_ != 0 && next_tick_ < state_tick;
  }
  [[nodiscard]] bool any() const { return have_; }
  [[nodiscard]] std::uint64_t tick() const { return tick_; }
  [[nodiscard]] std::uint64_t nextTick() const { return next_tick_; }
  void reset() { *this = ScheduledInput{}; }

 private:
  bool have_{false};
  std::uint64_t tick_{0};
  std::uint64_t next_tick_{0};
};

}  // namespace stride::interface
