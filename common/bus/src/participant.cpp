#include <cstdlib>
#include <fstream>
#include <sstream>

#include "backends.hpp"

namespace stride::bus {
namespace detail {

std::string readProfileFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw BusError("stride::bus: cannot read DDS profile file '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw BusError("stride::bus: cannot read DDS profile file '" + path + "'");
  return text.str();
}

std::string resolveProfile(const ParticipantOptions& options, const char* env_var,
                           const char* default_file) {
  std::string path = options.profile_file;
  if (path.empty()) {
    if (const char* env = std::getenv(env_var); env != nullptr && *env != '\0') path = env;
  }
  if (path.empty()) {
    const char* dir = std::getenv("STRIDE_PROFILE_DIR");
    path = std::string(dir != nullptr && *dir != '\0' ? dir : STRIDE_DEFAULT_PROFILE_DIR) + "/" +
           default_file;
  }
  readProfileFile(path);  // fail here, with the name, rather than deep inside the vendor
  return path;
}

const char* incompatiblePolicy(const QosProfile& offered, const QosProfile& requested) {
  if (requested.reliability == Reliability::kReliable &&
      offered.reliability == Reliability::kBestEffort) {
    return "RELIABILITY";
  }
  if (requested.durability == Durability::kTransientLocal &&
      offered.durability == Durability::kVolatile) {
    return "DURABILITY";
  }
  // a zero deadline is infinite; offered period must not be longer than the requested one
  const auto inf = std::chrono::nanoseconds::max();
  const auto off = offered.deadline.count() == 0 ? inf : offered.deadline;
  const auto req = requested.deadline.count() == 0 ? inf : requested.deadline;
  if (off > req) return "DEADLINE";
  return nullptr;
}

}  // namespace detail

std::unique_ptr<Participant> makeParticipant(const ParticipantOptions& options) {
  if (options.domain_id < 0 || options.domain_id > kMaxDomainId) {
    throw BusError("stride::bus: domain id " + std::to_string(options.domain_id) +
                   " is out of range [0, " + std::to_string(kMaxDomainId) + "]");
  }
  if (options.vendor == Vendor::kInproc) {
    // no wire, nothing to protect; the environment's identity is for the DDS vendors
    if (options.security) {
      throw BusError(
          "stride::bus: security: the in-process vendor has no DDS Security (identity '" +
          options.security->identity + "'); use fast or cyclone");
    }
    return detail::makeInprocParticipant(options);
  }
  ParticipantOptions resolved = options;
  if (!resolved.security) resolved.security = securityFromEnvironment();
  if (resolved.security) {
    if (options.domain_id > kMaxSecureDomainId) {
      throw BusError("stride::bus: security: domain id " + std::to_string(options.domain_id) +
                     " is above " + std::to_string(kMaxSecureDomainId) +
                     ", the highest a secure domain can have (Cyclone DDS's access control)");
    }
    checkSecurityFiles(*resolved.security);
  }
  switch (options.vendor) {
    case Vendor::kInproc:
      break;
    case Vendor::kFast:
      return detail::makeFastParticipant(resolved);
    case Vendor::kCyclone:
      return detail::makeCycloneParticipant(resolved);
  }
  throw BusError("stride::bus: unknown vendor value " +
                 std::to_string(static_cast<int>(options.vendor)));
}

}  // namespace stride::bus
