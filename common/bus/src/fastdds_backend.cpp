#include "backends.hpp"

namespace stride::bus::detail {
std::unique_ptr<Participant> makeFastParticipant(const ParticipantOptions&) {
  throw BusError("stride::bus: the fastdds backend is not implemented yet");
}
}  // namespace stride::bus::detail
