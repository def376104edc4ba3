// Factories of the three backends (private to stride_bus).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "stride/bus/bus.hpp"

namespace stride::bus::detail {

std::unique_ptr<Participant> makeInprocParticipant(const ParticipantOptions& options);
std::unique_ptr<Participant> makeFastParticipant(const ParticipantOptions& options);
std::unique_ptr<Participant> makeCycloneParticipant(const ParticipantOptions& options);

// The profile a participant uses: options.profile_file, else the vendor's $STRIDE_*_PROFILE, else
// the loopback default in deploy/profiles. Throws BusError when the file cannot be read.
std::string resolveProfile(const ParticipantOptions& options, const char* env_var,
                           const char* default_file);
// Whole contents of a file; throws BusError naming it when it cannot be read.
std::string readProfileFile(const std::string& path);

// "file:///absolute/path" for a security file (both vendors take URIs; relative paths would depend
// on the vendor's idea of the current folder).
std::string fileUri(const std::string& path);

// "" on an open domain; else why a vendor may refuse an endpoint or a topic: " (DDS Security: do
// the permissions '<file>' of identity '<name>' allow <action> it?)".
std::string permissionHint(const std::optional<SecurityFiles>& security, const char* action);

// Requested (reader) vs offered (writer) QoS: the name of the first incompatible policy, or
// nullptr (the DDS request-offered rules for reliability, durability and deadline).
const char* incompatiblePolicy(const QosProfile& offered, const QosProfile& requested);

}  // namespace stride::bus::detail
