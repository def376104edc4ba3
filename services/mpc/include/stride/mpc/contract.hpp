// The interface contract of stride-mpc: the topics it subscribes and publishes (names from the bus
// table). services/mpc/app/main.cpp opens exactly these; the security policy grants exactly these
// (tests/security/test_security_policy.cpp).
#pragma once

#include <array>
#include <string_view>

#include "stride/bus/topics.hpp"

namespace stride::mpc {

struct ServiceContract {
  std::array<std::string_view, 5> subscribes;
  std::array<std::string_view, 3> publishes;
};

[[nodiscard]] constexpr ServiceContract mpcServiceContract() {
  namespace t = bus::topics;
  return {{t::kRobotState.spec.name, t::kGaitState.spec.name, t::kSimClock.spec.name,
           t::kTerrainEstimate.spec.name, t::kVelocityCommand.spec.name},
          {t::kLocomotionPlan.spec.name, t::kLockstepAck.spec.name, t::kServiceHealth.spec.name}};
}

}  // namespace stride::mpc
