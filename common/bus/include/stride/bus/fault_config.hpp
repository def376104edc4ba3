// Configuration of the link faults (faults.hpp): one parser for the scenario key and the launch
// line.
//
// In a scenario (deploy/scenarios/*.yaml):
//
//   link_faults:
//     seed: 7                          # default seed of every topic below (default 1)
//     stride/locomotion_plan:          # a topic of the table (stride/bus/topics.hpp)
//       at: reader                     # reader (default) | writer
//       service: wbc                   # only in this service ($STRIDE_SERVICE); default: every one
//       clock: auto                    # auto (sim under lockstep, wall in realtime) | sim | wall
//       delay_ms: 20                   # fixed one-way delay
//       jitter_ms: 5                   # each delay uniform in [delay - jitter, delay + jitter]
//       loss: 0.1                      # Bernoulli loss probability
//       burst: {loss: 0.1, length: 4}  # Gilbert model: mean loss, mean burst length (samples)
//       # burst: {p_good_bad: 0.03, p_bad_good: 0.25, loss_good: 0.0, loss_bad: 1.0}
//       duplicate: 0.01                # probability of a second copy
//       reorder: {probability: 0.05, extra_ms: 10}   # held this much longer: later ones overtake
//       queue: 64                      # samples held at most (set-up allocation)
//       seed: 11
//
// A topic's value is one such mapping or a list of them (e.g. one at the reader, one at the
// writer). On the launch line the same mapping is given one topic per option, in YAML flow form:
//
//   deploy/launch.sh ... --faults 'stride/locomotion_plan: {delay_ms: 20, loss: 0.1}'
//
// launch.sh joins its --faults options, one per line, into $STRIDE_LINK_FAULTS; a service reads
// --faults TEXT options (repeatable) or, without any, that variable. Both texts and the scenario's
// section go through the same parse; a launch-line spec replaces the scenario's spec of the same
// topic, side and service. Errors are one line naming source, line, key and value, e.g.
//   deploy/scenarios/x.yaml:14: link_faults.stride/locomotion_plan.loss = '1.5': expected a
//   probability in [0, 1]
//   --faults:1: stride/locomotion_plan.at = 'both': expected reader or writer
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "stride/bus/faults.hpp"

namespace stride::bus {

class FaultConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct LinkFaultSet {
  std::vector<LinkFaultSpec> specs;

  // The spec for this topic and side in this service, or nullptr: one naming the service wins
  // over one for every service.
  [[nodiscard]] const LinkFaultSpec* find(std::string_view topic, FaultSide side,
                                          std::string_view service) const;
  [[nodiscard]] bool empty() const { return specs.empty(); }
  // Adds or replaces (same topic, side and service) every spec of other.
  void merge(const LinkFaultSet& other);
};

// Parses a link_faults mapping (topic -> spec, and `seed`). yaml_text is a whole YAML document:
// with key_prefix "link_faults" the mapping is its `link_faults` key (a scenario; absent: empty
// set), with an empty prefix the document itself (the launch line). `source` names the text in
// errors and in LinkFaultSpec::source. `lockstep` resolves `clock: auto`. Throws
// FaultConfigError.
LinkFaultSet parseLinkFaults(std::string_view yaml_text, const std::string& source,
                             const std::string& key_prefix, bool lockstep);

// Whether the scenario text runs in lockstep: its `mode` key (lockstep when absent), as the plant
// reads it. Throws FaultConfigError for invalid YAML or another mode.
bool scenarioIsLockstep(std::string_view yaml_text, const std::string& source);

// What a service calls once at start-up: the scenario's link_faults (--scenario FILE, else
// $STRIDE_SCENARIO; none: no scenario faults), `clock: auto` resolved from the scenario's mode or
// --mode lockstep|realtime, then every --faults TEXT option (else $STRIDE_LINK_FAULTS) on top.
// Throws FaultConfigError (unreadable scenario, any bad value).
LinkFaultSet loadLinkFaults(int argc, const char* const* argv);
inline LinkFaultSet loadLinkFaults(int argc, char** argv) {
  return loadLinkFaults(argc, const_cast<const char* const*>(argv));
}

// The summary of a service's layers: {"service":"wbc","links":[{"spec":{...},"counters":{...}}]}.
struct FaultReportEntry {
  const LinkFaultSpec* spec{};
  FaultCounters counters{};
};
std::string faultReportJson(std::string_view service, const std::vector<FaultReportEntry>& links);
// Writes it to DIR/faults-<service>.json (DIR: $STRIDE_LOG_DIR when dir is empty); returns the
// path, or an empty string when there is no folder or nothing to report. Not for a control tick.
std::string writeFaultReport(std::string_view service, const std::vector<FaultReportEntry>& links,
                             std::string dir = {});

}  // namespace stride::bus
