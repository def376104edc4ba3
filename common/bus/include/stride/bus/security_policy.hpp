// Who may publish and subscribe what on a secure stride domain: the one table from which
// deploy/security/setup.sh (through stride-security-policy) writes the governance and the signed
// permissions of every identity. docs/security.md explains the rules.
//
// An identity is a service (its name is the service's, $STRIDE_SERVICE under deploy/launch.sh) or
// a tool. It may publish exactly its outputs and subscribe exactly its inputs, named from the topic
// table (stride/bus/topics.hpp), and nothing else: with DDS Security on, a service that opens an
// endpoint not listed here fails at start-up ("could not create a writer on ..."), so a service
// that gains a topic adds it here in the same change. The table is checked against the services'
// own declarations by tests/security.
#pragma once

#include <array>
#include <span>
#include <string_view>

#include "stride/bus/topics.hpp"

namespace stride::bus::security {

struct Identity {
  std::string_view name;         // the service's name, e.g. "plant" (also the certificate's CN)
  std::string_view description;  // what it is, for the generated documents and the docs
  std::span<const std::string_view> publishes;
  std::span<const std::string_view> subscribes;
};

// A set of identities and the topics whose data are encrypted (AES-GCM); every other topic is
// signed (AES-GMAC), and every topic is access-controlled.
struct Policy {
  std::string_view name;
  std::span<const Identity> identities;
  std::span<const std::string_view> encrypted_topics;
};

namespace detail {
namespace t = topics;
// the stack's services (docs/gait.md: the controller owns the gait and publishes GaitState; the
// MPC plans from RobotState + GaitState and acks the plant's lockstep; the plant records the gait's
// touchdowns and the plans for its summary)
inline constexpr std::string_view kPlantOut[] = {
    t::kRobotState.spec.name, t::kContactWrenches.spec.name, t::kHeightScan.spec.name,
    t::kSimClock.spec.name,   t::kServiceHealth.spec.name,   t::kVelocityCommand.spec.name};
inline constexpr std::string_view kPlantIn[] = {
    t::kJointCommand.spec.name, t::kDisturbance.spec.name, t::kLockstepAck.spec.name,
    t::kGaitState.spec.name, t::kLocomotionPlan.spec.name};
inline constexpr std::string_view kWbcOut[] = {t::kJointCommand.spec.name, t::kGaitState.spec.name,
                                               t::kServiceHealth.spec.name};
inline constexpr std::string_view kWbcIn[] = {t::kRobotState.spec.name,
                                              t::kLocomotionPlan.spec.name, t::kSimClock.spec.name,
                                              t::kVelocityCommand.spec.name};
inline constexpr std::string_view kMpcOut[] = {
    t::kLocomotionPlan.spec.name, t::kLockstepAck.spec.name, t::kServiceHealth.spec.name};
inline constexpr std::string_view kMpcIn[] = {t::kRobotState.spec.name, t::kGaitState.spec.name,
                                              t::kSimClock.spec.name, t::kTerrainEstimate.spec.name,
                                              t::kVelocityCommand.spec.name};
// the baseline planners (issue #13): the MPC's planning protocol (plan and lockstep ack out, from
// the state, the controller's gait, the clock and the command), no terrain
inline constexpr std::string_view kPlannerOut[] = {
    t::kLocomotionPlan.spec.name, t::kLockstepAck.spec.name, t::kServiceHealth.spec.name};
inline constexpr std::string_view kPlannerIn[] = {t::kRobotState.spec.name, t::kGaitState.spec.name,
                                                  t::kSimClock.spec.name,
                                                  t::kVelocityCommand.spec.name};
// issue #12: HeightScan and RobotState in, TerrainEstimate out (and, in lockstep, its ack of each
// scan)
inline constexpr std::string_view kPerceptionOut[] = {
    t::kTerrainEstimate.spec.name, t::kServiceHealth.spec.name, t::kLockstepAck.spec.name};
inline constexpr std::string_view kPerceptionIn[] = {
    t::kHeightScan.spec.name, t::kRobotState.spec.name, t::kLocomotionPlan.spec.name,
    t::kSimClock.spec.name};
// the bus demo of the conformance suite (a RobotState stream and its listener)
inline constexpr std::string_view kDemoTalkerOut[] = {t::kRobotState.spec.name,
                                                      t::kServiceHealth.spec.name};
inline constexpr std::string_view kDemoListenerIn[] = {t::kRobotState.spec.name};
// tools: a read-only monitor (stride-topic list/echo/hz on a secure domain) and an operator
// console that commands the walk and pushes the robot
inline constexpr std::string_view kOperatorOut[] = {t::kVelocityCommand.spec.name,
                                                    t::kDisturbance.spec.name};
inline constexpr std::string_view kAllTopics[] = {
    t::kRobotState.spec.name,      t::kJointCommand.spec.name,    t::kLocomotionPlan.spec.name,
    t::kTerrainEstimate.spec.name, t::kHeightScan.spec.name,      t::kVelocityCommand.spec.name,
    t::kDisturbance.spec.name,     t::kContactWrenches.spec.name, t::kSimClock.spec.name,
    t::kLockstepAck.spec.name,     t::kServiceHealth.spec.name,   t::kGaitState.spec.name};
static_assert(std::size(kAllTopics) == t::kAll.size(), "a topic of the table is missing here");

// the three streams that carry the robot's state and its commands
inline constexpr std::string_view kEncrypted[] = {
    t::kRobotState.spec.name, t::kJointCommand.spec.name, t::kLocomotionPlan.spec.name};

inline constexpr Identity kStack[] = {
    {"plant", "the ODE plant (stride-plant)", kPlantOut, kPlantIn},
    {"wbc", "the whole-body controller (stride-wbc)", kWbcOut, kWbcIn},
    {"mpc", "the orientation-aware MPC (stride-mpc)", kMpcOut, kMpcIn},
    {"wmg", "the walking motion generator baseline (stride-wmg, issue #13)", kPlannerOut,
     kPlannerIn},
    {"hlip", "the H-LIP stepping baseline (stride-hlip, issue #13)", kPlannerOut, kPlannerIn},
    {"perception", "terrain perception (stride-perception, issue #12)", kPerceptionOut,
     kPerceptionIn},
    {"demo-talker", "the bus demo's RobotState talker", kDemoTalkerOut, {}},
    {"demo-listener", "the bus demo's listener", {}, kDemoListenerIn},
    {"monitor", "a read-only monitor (stride-topic)", {}, kAllTopics},
    {"operator", "an operator console: velocity commands and pushes", kOperatorOut, {}},
};

// stride-bench-bus-latency: a ping and a pong process on their own topics, protected as the
// stream they stand for (encrypted)
inline constexpr std::string_view kBenchPing[] = {"bench/ping_robot_state",
                                                  "bench/ping_locomotion_plan"};
inline constexpr std::string_view kBenchPong[] = {"bench/pong_robot_state",
                                                  "bench/pong_locomotion_plan"};
inline constexpr Identity kBench[] = {
    {"bench-ping", "the latency benchmark's ping side", kBenchPing, kBenchPong},
    {"bench-pong", "the latency benchmark's pong side", kBenchPong, kBenchPing},
};
inline constexpr std::string_view kBenchEncrypted[] = {
    "bench/ping_robot_state", "bench/pong_robot_state", "bench/ping_locomotion_plan",
    "bench/pong_locomotion_plan"};
}  // namespace detail

// The stack: every service and tool of a stride deployment.
inline constexpr Policy kStackPolicy{"stack", detail::kStack, detail::kEncrypted};
// The latency benchmark's two processes (tests/bench/bus).
inline constexpr Policy kBenchPolicy{"bench", detail::kBench, detail::kBenchEncrypted};

inline constexpr std::array<const Policy*, 2> kPolicies{&kStackPolicy, &kBenchPolicy};

// The identity `name` of a policy, or nullptr.
constexpr const Identity* findIdentity(const Policy& policy, std::string_view name) {
  for (const auto& identity : policy.identities) {
    if (identity.name == name) return &identity;
  }
  return nullptr;
}

}  // namespace stride::bus::security
