// The operator's command (msg::VelocityCommand) and when it applies.
//
// A VelocityCommand applies from its header.sim_time_ns. The plant publishes a scenario's schedule
// ahead of time (so that in lockstep every service switches at the same tick, whatever the order
// in which messages arrive); a command from a tool (stride-topic pub) carries 0 and applies at
// once. Every consumer keeps a VelocityCommandSchedule and asks it for the command at the sim time
// of the state it works on.
#pragma once

#include <array>
#include <cstdint>

#include "stride/interface/time.hpp"
#include "stride/msg/messages.hpp"

namespace stride::interface {

enum class GaitRequest : std::uint8_t {
  kAuto,   // walk while the velocity is non-zero; at zero, step in place, then stand
  kStep,   // keep stepping, also at zero velocity
  kStand,  // finish the step and stand
};

struct VelocityCommand {
  double vx{0.0};        // m/s, forward in the heading frame
  double vy{0.0};        // m/s, lateral
  double yaw_rate{0.0};  // rad/s
  GaitRequest gait{GaitRequest::kAuto};
  TimeNs effective{0};  // sim time from which it applies

  /// Whether the velocity part is zero, to `tolerance` (m/s and rad/s).
  [[nodiscard]] bool isStill(double tolerance = 1e-6) const;
};

void readVelocityCommand(const msg::VelocityCommand& in, VelocityCommand& out);
/// Fills every field but header.seq, header.wall_time_ns and header.source_id.
void writeVelocityCommand(const VelocityCommand& in, msg::VelocityCommand& out);

/// The commands received so far, resolved at a sim time: the newest command whose effective time
/// is at or before t. Holds the current command and up to kPending future ones (a schedule is
/// published ahead by a fraction of a second, so a few suffice); a newer future command with the
/// same or an earlier effective time replaces the later ones. No allocation.
class VelocityCommandSchedule {
 public:
  static constexpr int kPending = 8;

  void receive(const VelocityCommand& command);
  /// The command in force at sim time t (the default, standing still, before any).
  [[nodiscard]] const VelocityCommand& at(TimeNs t);
  [[nodiscard]] int pendingCount() const { return pending_count_; }
  /// Commands dropped because kPending future ones were already waiting.
  [[nodiscard]] std::uint64_t overflows() const { return overflows_; }

 private:
  VelocityCommand current_{};
  std::array<VelocityCommand, kPending> pending_{};  // sorted by effective time
  int pending_count_{0};
  std::uint64_t overflows_{0};
};

}  // namespace stride::interface
