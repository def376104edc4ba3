// The exit codes every stride service and tool returns (docs/deploy.md lists them for users of
// deploy/launch.sh, which reports a service's exit by these names).
#pragma once

namespace stride::app {

enum ExitCode : int {
  kExitOk = 0,               // ran to its end, or stopped on request (SIGINT/SIGTERM)
  kExitFailure = 1,          // an unexpected internal error (a bug: the message says what)
  kExitBadInput = 2,         // bad configuration, scenario, model, arguments or DDS vendor
  kExitLockstepTimeout = 3,  // a lockstep partner went silent for longer than the timeout
};

/// The name of an exit code, e.g. "bad input", for logs.
[[nodiscard]] constexpr const char* exitCodeName(int code) {
  switch (code) {
    case kExitOk:
      return "ok";
    case kExitFailure:
      return "internal error";
    case kExitBadInput:
      return "bad input";
    case kExitLockstepTimeout:
      return "lockstep timeout";
    default:
      return "unknown";
  }
}

}  // namespace stride::app
