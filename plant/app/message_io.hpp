// Pure conversions between the plant core's types and the bus messages (stride::msg), one pair per
// topic, so that the service main stays a thin shell and the mapping has its own unit test.
#pragma once

#include <string_view>

#include "stride/msg/messages.hpp"
#include "stride/plant/height_scanner.hpp"
#include "stride/plant/plant.hpp"
#include "stride/plant/scenario.hpp"

namespace stride::plant::io {

inline constexpr std::string_view kSourceId = "plant";

inline int64_t toNs(double seconds) { return static_cast<int64_t>(std::llround(seconds * 1e9)); }

/// RobotState from the plant state (header.seq and wall time are the bus's).
void writeRobotState(const PlantState& state, msg::RobotState& out);
/// A JointCommand into a PlantCommand sized for the plant. Returns false (command untouched) when
/// the plant has another number of joints than the message.
[[nodiscard]] bool readJointCommand(const msg::JointCommand& in, PlantCommand& command);
/// The reverse, for controllers written against the plant in tests.
void writeJointCommand(const PlantCommand& command, uint64_t state_seq, msg::JointCommand& out);
void writeContactWrenches(const PlantState& state, msg::ContactWrenches& out);
void writeHeightScan(const HeightScanData& scan, msg::HeightScan& out);
/// A Disturbance message as a scheduled event (sim-time nanoseconds to seconds).
DisturbanceEvent readDisturbance(const msg::Disturbance& in);
void writeVelocityCommand(const VelocityCommandPoint& point, double sim_time,
                          msg::VelocityCommand& out);

}  // namespace stride::plant::io
