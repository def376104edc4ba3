// The topic table: the one place where stride's topic names, types and QoS are spelled.
//
// No service spells a QoS by hand: it names a topic from this table, e.g.
//   stride::bus::Writer<stride::msg::RobotState> out(participant,
//   stride::bus::topics::kRobotState);
// State and plan streams are keep-last-1; configuration and mode topics are reliable and
// transient-local, so a late joiner gets the last value. A deadline of zero means none.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <string_view>

#include "stride/msg/messages.hpp"

namespace stride::bus {

enum class Reliability : std::uint8_t { kBestEffort, kReliable };
enum class Durability : std::uint8_t { kVolatile, kTransientLocal };
// Who watches a deadline:
// - kMatched: the DDS vendor. It is a DDS QoS, offered and requested, so a reader asking for a
//   shorter deadline than a writer offers does not match (incompatible-QoS events on both sides).
// - kLocal: stride::bus in this process. Misses are counted and reported exactly as for kMatched
//   (status().deadline_missed, kDeadlineMissed events), found within a quarter period; the vendor
//   sees no deadline, so it takes no part in matching. Two reasons for the 1 kHz streams: Fast DDS
//   2.9 wakes its timer thread at every write and every receive of a deadline topic (about 6 of
//   the 13 context switches of a ping-pong exchange), and Cyclone DDS 0.10 serves no topic with a
//   deadline through shared memory. See docs/bus.md, "Deadlines".
enum class DeadlineWatch : std::uint8_t { kMatched, kLocal };

struct QosProfile {
  Reliability reliability{Reliability::kReliable};
  Durability durability{Durability::kVolatile};
  std::int32_t history_depth{1};         // keep-last N
  std::chrono::nanoseconds deadline{0};  // 0: no deadline
  DeadlineWatch deadline_watch{DeadlineWatch::kMatched};
};

// A topic as the middleware sees it: name, DDS type and QoS.
struct TopicSpec {
  std::string_view name;       // DDS topic name
  msg::TypeId type_id{};       // the stride::msg type carried
  std::string_view type_name;  // its DDS type name, e.g. "stride::RobotState"
  QosProfile qos;
};

// A TopicSpec that also carries its C++ type, so that Writer<T> on a Topic<U> does not compile.
template <class T>
struct Topic {
  using Type = T;
  TopicSpec spec;
};

// Builds a Topic<T> for a name outside the table (tests, tools); the type fields follow from T.
template <class T>
constexpr Topic<T> makeTopic(std::string_view name, QosProfile qos) {
  return Topic<T>{TopicSpec{name, msg::TypeInfo<T>::kId, msg::TypeInfo<T>::kName, qos}};
}

namespace qos {
using std::chrono::milliseconds;
// 1 kHz state and command streams: reliable (lockstep must not lose a tick), latest only; the
// deadline is watched by the bus (see DeadlineWatch).
inline constexpr QosProfile kStateStream{Reliability::kReliable, Durability::kVolatile, 1,
                                         milliseconds(20), DeadlineWatch::kLocal};
// planner output at tens of Hz, latest only.
inline constexpr QosProfile kPlanStream{Reliability::kReliable, Durability::kVolatile, 1,
                                        milliseconds(100)};
// perception output and sensor scans.
inline constexpr QosProfile kPerceptionStream{Reliability::kReliable, Durability::kVolatile, 1,
                                              milliseconds(500)};
// diagnostics: lossy is fine, no deadline.
inline constexpr QosProfile kDiagnostics{Reliability::kBestEffort, Durability::kVolatile, 1,
                                         milliseconds(0)};
// configuration / mode: a late joiner receives the last value.
inline constexpr QosProfile kConfiguration{Reliability::kReliable, Durability::kTransientLocal, 1,
                                           milliseconds(0)};
// events several writers publish on one topic (acks, pushes): keep a few, see every one.
inline constexpr QosProfile kEvents{Reliability::kReliable, Durability::kVolatile, 16,
                                    milliseconds(0)};
// heartbeats of every service (1 Hz), kept for late joiners.
inline constexpr QosProfile kHeartbeat{Reliability::kReliable, Durability::kTransientLocal, 8,
                                       milliseconds(3000)};
}  // namespace qos

namespace topics {
inline constexpr auto kRobotState =
    makeTopic<msg::RobotState>("stride/robot_state", qos::kStateStream);
inline constexpr auto kJointCommand =
    makeTopic<msg::JointCommand>("stride/joint_command", qos::kStateStream);
// the gait state machine's state, one per RobotState the whole-body controller answers.
inline constexpr auto kGaitState =
    makeTopic<msg::GaitState>("stride/gait_state", qos::kStateStream);
inline constexpr auto kLocomotionPlan =
    makeTopic<msg::LocomotionPlan>("stride/locomotion_plan", qos::kPlanStream);
inline constexpr auto kTerrainEstimate =
    makeTopic<msg::TerrainEstimate>("stride/terrain_estimate", qos::kPerceptionStream);
inline constexpr auto kHeightScan =
    makeTopic<msg::HeightScan>("stride/height_scan", qos::kPerceptionStream);
inline constexpr auto kVelocityCommand =
    makeTopic<msg::VelocityCommand>("stride/velocity_command", qos::kConfiguration);
inline constexpr auto kDisturbance = makeTopic<msg::Disturbance>(
    "stride/disturbance", QosProfile{Reliability::kReliable, Durability::kTransientLocal, 8,
                                     std::chrono::milliseconds(0)});
inline constexpr auto kContactWrenches =
    makeTopic<msg::ContactWrenches>("stride/contact_wrenches", qos::kDiagnostics);
// the clock also tells late joiners whether the run is lockstep, hence transient-local.
inline constexpr auto kSimClock = makeTopic<msg::SimClock>("stride/sim_clock", qos::kConfiguration);
inline constexpr auto kLockstepAck =
    makeTopic<msg::LockstepAck>("stride/lockstep_ack", qos::kEvents);
inline constexpr auto kServiceHealth =
    makeTopic<msg::ServiceHealth>("stride/service_health", qos::kHeartbeat);

// Every topic of the table, for tools that look topics up by name (stride-topic).
inline constexpr std::array<TopicSpec, 12> kAll{
    kRobotState.spec,      kJointCommand.spec, kGaitState.spec,       kLocomotionPlan.spec,
    kTerrainEstimate.spec, kHeightScan.spec,   kVelocityCommand.spec, kDisturbance.spec,
    kContactWrenches.spec, kSimClock.spec,     kLockstepAck.spec,     kServiceHealth.spec};

// The table entry of a topic name, or nullptr.
constexpr const TopicSpec* find(std::string_view name) {
  for (const auto& spec : kAll) {
    if (spec.name == name) return &spec;
  }
  return nullptr;
}

// Calls f(Topic<T>{spec}) with the C++ type of spec.type_id; returns false for a non-topic type.
template <class F>
bool visit(const TopicSpec& spec, F&& f) {
  switch (spec.type_id) {
#define STRIDE_BUS_VISIT_CASE(Type) \
  case msg::TypeId::k##Type:        \
    f(Topic<msg::Type>{spec});      \
    return true;
    STRIDE_MSG_FOR_EACH_TOPIC_TYPE(STRIDE_BUS_VISIT_CASE)
#undef STRIDE_BUS_VISIT_CASE
    default:
      return false;
  }
}
}  // namespace topics

}  // namespace stride::bus
