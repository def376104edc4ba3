// The perception service as plain logic: HeightScan, RobotState and LocomotionPlan in,
// TerrainEstimate and ServiceHealth out. No bus here (services/perception/app wires it).
//
// Per HeightScan: the map window moves to the torso + map_center_ahead along the heading, the
// scan is fused, the foothold regions are placed and fitted, and the estimate is returned to be
// published. Its header.sim_time_ns is the scan's sim time (the lag a consumer sees), its
// state_sim_time_ns the RobotState that placed the regions.
//
// Regions (at most 4, stance first):
//   stance   every foot on the ground: from a fresh LocomotionPlan's contact_mode, else from
//            RobotState.foot_contact; no foot on the ground (flight): both feet;
//   landing  a fresh plan's next_footsteps (foot and foothold, in touchdown order), else the
//            nominal step: each foot that is not on the ground (both in double support) lands
//            at the other foot's sole + R_z(yaw) (step_length, ±step_width).
// A plan is fresh while its header.sim_time_ns is within landing.plan_timeout of the RobotState.
//
// Modes (ServiceHealth):
//   kOk          scans and states fresh                                         HEALTH_OK
//   kStarting    no HeightScan yet                                              HEALTH_DEGRADED
//   kNoState     scans but no RobotState yet: no regions, grid only             HEALTH_DEGRADED
//   kScanStale   no HeightScan for health.scan_stale (wall clock, not in lockstep), or the newest
//                scan is that far behind the newest RobotState in sim time      HEALTH_DEGRADED
//   kStateStale  no RobotState for health.state_stale (wall clock, not in lockstep) HEALTH_DEGRADED
// It recovers by itself when the input returns.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>

#include "stride/interface/terrain.hpp"
#include "stride/model/robot_data.hpp"
#include "stride/model/robot_model.hpp"
#include "stride/msg/messages.hpp"
#include "stride/perception/settings.hpp"
#include "stride/perception/terrain_estimator.hpp"

namespace stride::perception {

enum class NodeMode : std::uint8_t { kStarting, kOk, kNoState, kScanStale, kStateStale };
const char* toString(NodeMode mode);

class PerceptionNode {
 public:
  PerceptionNode(const model::RobotModel& robot, const PerceptionSettings& settings,
                 std::string name = "perception");

  /// A/B mode: planes and grid from the analytic terrain instead of the map (nullptr: off). The
  /// scans are still fused and still pace the estimates.
  void setGroundTruth(const TerrainTruth* truth) { truth_ = truth; }
  /// In lockstep the plant waits for its slowest participant: wall-clock silence is no fault.
  void setLockstep(bool lockstep) { lockstep_ = lockstep; }

  void onRobotState(const msg::RobotState& state, std::int64_t now_ns);
  void onPlan(const msg::LocomotionPlan& plan, std::int64_t now_ns);
  /// Lockstep: the inputs a scan of tick `tick` is fused with are in: the RobotState of that tick,
  /// and every plan announced for a tick before it (the regions come from the newest plan of a
  /// tick before the scan's, never the one planned at the same tick, which races the scan).
  /// Always true in realtime.
  [[nodiscard]] bool inputsReadyFor(std::uint64_t tick) const;
  /// Fuses the scan and returns the estimate to publish; nullptr when the scan was rejected.
  /// In lockstep the ack of the scan's tick is then in ack().
  const msg::TerrainEstimate* onHeightScan(const msg::HeightScan& scan, std::int64_t now_ns);
  /// Lockstep: the LockstepAck of the last scan fused (announces the next scan's tick); valid
  /// once acked().
  [[nodiscard]] const msg::LockstepAck& ack() const { return ack_; }
  [[nodiscard]] bool acked() const { return acked_; }
  /// Lockstep: a scan fused without its inputs after the app's bounded wait (counted as a
  /// fallback).
  void inputsMissed() { ++fallbacks_; }
  /// The watchdog: re-evaluates the mode at wall time now_ns. True when it changed.
  bool checkStale(std::int64_t now_ns);

  [[nodiscard]] msg::ServiceHealth health() const;
  [[nodiscard]] NodeMode mode() const { return mode_; }
  [[nodiscard]] const char* reason() const { return reason_.data(); }
  void setBusCounters(std::uint64_t rejected_invalid, std::uint64_t deadline_missed) {
    rejected_at_bus_ = rejected_invalid;
    deadline_missed_ = deadline_missed;
  }

  // introspection (tests, tools)
  const TerrainEstimator& estimator() const { return estimator_; }
  const msg::TerrainEstimate& estimate() const { return estimate_; }
  /// The same estimate in the interface's neutral form.
  const interface::TerrainEstimate& neutralEstimate() const { return neutral_; }
  int regionCount() const { return region_count_; }
  const std::array<Region, kMaxRegions>& regions() const { return regions_; }
  const std::array<RegionPlane, kMaxRegions>& planes() const { return planes_; }
  const FuseStats& lastFuse() const { return last_fuse_; }
  /// Sole frame placement of a foot from the last RobotState (valid after one state).
  const Eigen::Vector3d& solePosition(int foot) const {
    return sole_p_[static_cast<std::size_t>(foot)];
  }
  double lastUpdateUs() const { return loop_time_us_; }

 private:
  void setMode(NodeMode mode, const char* fmt, double value = 0.0);
  void updateKinematics();
  void placeRegions();

  const model::RobotModel* robot_;
  model::RobotData data_;
  PerceptionSettings settings_;
  std::string name_;
  TerrainEstimator estimator_;
  const TerrainTruth* truth_{nullptr};
  bool lockstep_{false};

  // inputs
  msg::RobotState state_{};
  bool have_state_{false}, kinematics_current_{false};
  std::int64_t state_wall_ns_{0};
  Eigen::VectorXd q_;
  std::array<Eigen::Vector3d, 2> sole_p_{};
  double yaw_{0.0};
  struct PlanSummary {
    bool valid{false};
    std::int64_t sim_time_ns{0};
    std::uint64_t tick{0}, next_tick{0};  // observation tick, and the next plan's (lockstep)
    msg::ContactMode contact_mode{msg::ContactMode::CONTACT_DOUBLE_SUPPORT};
    int next_count{0};
    std::array<int, 2> next_foot{};
    std::array<Eigen::Vector2d, 2> next_xy{};
  } plan_{}, plan_before_{};  // the newest plan, and the one before it
  const PlanSummary* plan_used_{&plan_};
  msg::LockstepAck ack_{};
  bool acked_{false};  // ack_ holds the ack of a fused scan
  bool have_scan_{false};
  std::int64_t scan_wall_ns_{0}, scan_sim_ns_{0};

  // outputs and workspace
  std::array<ScanSample, kMaxScanSamples> scan_buffer_{};
  std::array<Region, kMaxRegions> regions_{};
  std::array<RegionPlane, kMaxRegions> planes_{};
  int region_count_{0};
  bool landing_nominal_{false};
  HeightGrid grid_{};
  FuseStats last_fuse_{};
  interface::TerrainEstimate neutral_ {};
  msg::TerrainEstimate estimate_{};

  NodeMode mode_{NodeMode::kStarting};
  std::array<char, 128> reason_{};
  std::uint64_t messages_in_{0}, messages_out_{0}, rejected_invalid_{0}, rejected_at_bus_{0},
      deadline_missed_{0}, fallbacks_{0}, failed_fits_{0}, scans_fused_{0}, map_resets_{0};
  double loop_time_us_{0.0};
};

}  // namespace stride::perception
