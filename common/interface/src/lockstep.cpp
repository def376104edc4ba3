#include "stride/interface/lockstep.hpp"

#include <stdexcept>

namespace stride::interface {

void writeLockstepAck(const LockstepAckData& in, msg::LockstepAck& out) {
  out.tick = in.tick;
  out.service.assign(in.service);
  out.next_tick = in.next_tick;
}

void readLockstepAck(const msg::LockstepAck& in, LockstepAckData& out) {
  out.tick = in.tick;
  out.service = in.service.view();
  out.next_tick = in.next_tick;
}

void AckGate::setServices(const std::vector<std::string>& names) {
  if (static_cast<int>(names.size()) > kMaxServices)
    throw std::invalid_argument("lockstep: at most " + std::to_string(kMaxServices) +
                                " services can ack, got " + std::to_string(names.size()));
  count_ = 0;
  for (const std::string& n : names) entries_[static_cast<std::size_t>(count_++)] = Entry{n};
}

void AckGate::receive(std::uint64_t tick, std::string_view service, std::uint64_t next_tick) {
  for (int i = 0; i < count_; ++i) {
    Entry& e = entries_[static_cast<std::size_t>(i)];
    if (e.name != service) continue;
    if (e.dropped) {
      // back after a drop (a restarted service): waited for from the tick it announces
      e.dropped = false;
      e.acked = tick;
      e.any = true;
      e.next_required = next_tick > tick ? next_tick : tick + 1;
      return;
    }
    if (!e.any || tick >= e.acked) {
      e.acked = tick;
      e.any = true;
      // next_tick 0: the service is waited for at every tick
      e.next_required = next_tick > tick ? next_tick : tick + 1;
    }
    return;
  }
}

bool AckGate::owes(int i, std::uint64_t tick) const {
  const Entry& e = entries_[static_cast<std::size_t>(i)];
  if (e.dropped) return false;
  if (!e.any) return true;  // nothing heard yet: it owes the first tick the plant waits on
  return e.next_required <= tick && e.acked < tick;
}

bool AckGate::drop(std::string_view service) {
  for (int i = 0; i < count_; ++i) {
    Entry& e = entries_[static_cast<std::size_t>(i)];
    if (e.name != service) continue;
    e.dropped = true;
    return true;
  }
  return false;
}

bool AckGate::dropped(std::string_view service) const {
  for (int i = 0; i < count_; ++i) {
    const Entry& e = entries_[static_cast<std::size_t>(i)];
    if (e.name == service) return e.dropped;
  }
  return false;
}

bool AckGate::satisfied(std::uint64_t tick) const { return missing(tick).empty(); }

std::string_view AckGate::missing(std::uint64_t tick) const {
  for (int i = 0; i < count_; ++i) {
    if (owes(i, tick)) return entries_[static_cast<std::size_t>(i)].name;
  }
  return {};
}

}  // namespace stride::interface
