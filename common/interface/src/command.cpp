#include "stride/interface/command.hpp"

#include <cmath>

namespace stride::interface {

bool VelocityCommand::isStill(double tolerance) const {
  return std::abs(vx) <= tolerance && std::abs(vy) <= tolerance && std::abs(yaw_rate) <= tolerance;
}

namespace {
GaitRequest fromMessage(msg::GaitRequest g) {
  switch (g) {
    case msg::GaitRequest::GAIT_REQUEST_STEP:
      return GaitRequest::kStep;
    case msg::GaitRequest::GAIT_REQUEST_STAND:
      return GaitRequest::kStand;
    case msg::GaitRequest::GAIT_REQUEST_AUTO:
      break;
  }
  return GaitRequest::kAuto;  // unknown values read as the default
}
msg::GaitRequest toMessage(GaitRequest g) {
  switch (g) {
    case GaitRequest::kStep:
      return msg::GaitRequest::GAIT_REQUEST_STEP;
    case GaitRequest::kStand:
      return msg::GaitRequest::GAIT_REQUEST_STAND;
    case GaitRequest::kAuto:
      break;
  }
  return msg::GaitRequest::GAIT_REQUEST_AUTO;
}
}  // namespace

void readVelocityCommand(const msg::VelocityCommand& in, VelocityCommand& out) {
  out.vx = in.vx;
  out.vy = in.vy;
  out.yaw_rate = in.yaw_rate;
  out.gait = fromMessage(in.gait);
  out.effective = in.header.sim_time_ns;
}

void writeVelocityCommand(const VelocityCommand& in, msg::VelocityCommand& out) {
  out.header.sim_time_ns = in.effective;
  out.vx = in.vx;
  out.vy = in.vy;
  out.yaw_rate = in.yaw_rate;
  out.gait = toMessage(in.gait);
}

void VelocityCommandSchedule::receive(const VelocityCommand& command) {
  // drop pending commands at or after this one's effective time: the newest word wins
  while (pending_count_ > 0 && pending_[pending_count_ - 1].effective >= command.effective)
    --pending_count_;
  if (command.effective <= current_.effective && pending_count_ == 0) {
    current_ = command;  // applies at once (or replaces the one in force)
    return;
  }
  if (pending_count_ == kPending) {
    ++overflows_;
    return;
  }
  pending_[pending_count_++] = command;
}

const VelocityCommand& VelocityCommandSchedule::at(TimeNs t) {
  int used = 0;
  while (used < pending_count_ && pending_[used].effective <= t) current_ = pending_[used++];
  if (used > 0) {
    for (int i = used; i < pending_count_; ++i) pending_[i - used] = pending_[i];
    pending_count_ -= used;
  }
  return current_;
}

}  // namespace stride::interface
