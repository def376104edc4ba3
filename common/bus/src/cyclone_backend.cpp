#include "backends.hpp"

namespace stride::bus::detail {
std::unique_ptr<Participant> makeCycloneParticipant(const ParticipantOptions&) {
  throw BusError("stride::bus: the cyclone backend is not implemented yet");
}
}  // namespace stride::bus::detail
