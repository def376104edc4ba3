#include "stride/perception/node.hpp"

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "stride/interface/lockstep.hpp"
#include "stride/model/algorithms.hpp"
#include "stride/perception/messages.hpp"

namespace stride::perception {

namespace {
constexpr int kRight = 0, kLeft = 1;
double seconds(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }
}  // namespace

const char* toString(NodeMode mode) {
  switch (mode) {
    case NodeMode::kStarting:
      return "starting";
    case NodeMode::kOk:
      return "ok";
    case NodeMode::kNoState:
      return "no_state";
    case NodeMode::kScanStale:
      return "scan_stale";
    case NodeMode::kStateStale:
      return "state_stale";
  }
  return "?";
}

PerceptionNode::PerceptionNode(const model::RobotModel& robot, const PerceptionSettings& settings,
                               std::string name)
    : robot_(&robot),
      data_(robot),
      settings_(settings),
      name_(std::move(name)),
      estimator_(settings.estimator),
      q_(robot.nominalConfiguration()) {
  setMode(NodeMode::kStarting, "no HeightScan yet");
  for (auto& p : sole_p_) p.setZero();
}

void PerceptionNode::setMode(NodeMode mode, const char* fmt, double value) {
  mode_ = mode;
  std::snprintf(reason_.data(), reason_.size(), fmt, value);
}

void PerceptionNode::onRobotState(const msg::RobotState& state, std::int64_t now_ns) {
  ++messages_in_;
  const Eigen::Quaterniond quat(state.base_orientation[0], state.base_orientation[1],
                                state.base_orientation[2], state.base_orientation[3]);
  if (!(std::abs(quat.norm() - 1.0) < 1e-3)) {  // NaN fails too
    ++rejected_invalid_;
    return;
  }
  state_ = state;
  have_state_ = true;
  kinematics_current_ = false;
  state_wall_ns_ = now_ns;
}

void PerceptionNode::onPlan(const msg::LocomotionPlan& plan, std::int64_t /*now_ns*/) {
  ++messages_in_;
  PlanSummary p;
  p.valid = true;
  p.sim_time_ns = plan.header.sim_time_ns;
  p.tick = plan.observation_tick;
  p.next_tick = plan.next_observation_tick;
  p.contact_mode = plan.contact_mode;
  const auto n = std::min<std::uint32_t>(plan.next_footstep_count, 2);
  for (std::uint32_t k = 0; k < n; ++k) {
    const msg::Footstep& f = plan.next_footsteps[k];
    if (f.foot > 1) continue;
    const auto i = static_cast<std::size_t>(p.next_count++);
    p.next_foot[i] = static_cast<int>(f.foot);
    p.next_xy[i] = Eigen::Vector2d(f.position[0], f.position[1]);
  }
  if (static_cast<std::uint32_t>(p.contact_mode) >= msg::kContactModeCount) {
    ++rejected_invalid_;
    return;
  }
  if (plan_.valid && p.tick != plan_.tick) plan_before_ = plan_;
  plan_ = p;
}

bool PerceptionNode::inputsReadyFor(std::uint64_t tick) const {
  if (!lockstep_) return true;
  if (!have_state_ || state_.tick < tick) return false;
  // a plan announced for a tick before the scan's has not arrived
  return !(plan_.valid && plan_.next_tick != 0 && plan_.next_tick < tick);
}

void PerceptionNode::updateKinematics() {
  if (kinematics_current_ || !have_state_) return;
  for (int i = 0; i < 3; ++i) q_(i) = state_.base_position[static_cast<std::size_t>(i)];
  const Eigen::Quaterniond quat =
      Eigen::Quaterniond(state_.base_orientation[0], state_.base_orientation[1],
                         state_.base_orientation[2], state_.base_orientation[3])
          .normalized();
  q_(3) = quat.w();
  q_(4) = quat.x();
  q_(5) = quat.y();
  q_(6) = quat.z();
  for (int j = 0; j < robot_->numJoints(); ++j)
    q_(7 + j) = state_.joint_position[static_cast<std::size_t>(j)];
  model::forwardKinematics(*robot_, data_, q_);
  for (int f = 0; f < 2; ++f)
    sole_p_[static_cast<std::size_t>(f)] =
        model::framePlacement(*robot_, data_, robot_->footFrame(static_cast<model::Foot>(f)))
            .translation;
  const Eigen::Matrix3d R = quat.toRotationMatrix();
  yaw_ = std::atan2(R(1, 0), R(0, 0));
  kinematics_current_ = true;
}

void PerceptionNode::placeRegions() {
  region_count_ = 0;
  landing_nominal_ = false;
  if (!have_state_) return;
  updateKinematics();
  const PlanSummary& plan = *plan_used_;  // lockstep: of a tick before the scan's
  const bool plan_fresh =
      plan.valid && std::abs(seconds(state_.header.sim_time_ns - plan.sim_time_ns)) <=
                        settings_.landing.plan_timeout_s;
  std::array<bool, 2> stance{state_.foot_contact[0], state_.foot_contact[1]};
  if (plan_fresh) {
    switch (plan.contact_mode) {
      case msg::ContactMode::CONTACT_DOUBLE_SUPPORT:
        stance = {true, true};
        break;
      case msg::ContactMode::CONTACT_RIGHT_STANCE:
        stance = {true, false};
        break;
      case msg::ContactMode::CONTACT_LEFT_STANCE:
        stance = {false, true};
        break;
      case msg::ContactMode::CONTACT_FLIGHT:
        stance = {false, false};
        break;
    }
  }
  if (!stance[0] && !stance[1]) stance = {true, true};  // flight: the ground under both feet
  for (int f = kRight; f <= kLeft; ++f) {
    if (!stance[static_cast<std::size_t>(f)]) continue;
    regions_[static_cast<std::size_t>(region_count_++)] = {
        f, RegionRole::kStance, RegionSource::kKinematics,
        sole_p_[static_cast<std::size_t>(f)].head<2>()};
  }
  if (plan_fresh && plan.next_count > 0) {
    for (int k = 0; k < plan.next_count && region_count_ < kMaxRegions; ++k)
      regions_[static_cast<std::size_t>(region_count_++)] = {
          plan.next_foot[static_cast<std::size_t>(k)], RegionRole::kLanding, RegionSource::kPlan,
          plan.next_xy[static_cast<std::size_t>(k)]};
    return;
  }
  // the nominal step: each foot that will step lands ahead of the other foot
  landing_nominal_ = true;
  const Eigen::Rotation2Dd R_yaw(yaw_);
  for (int f = kRight; f <= kLeft && region_count_ < kMaxRegions; ++f) {
    const int other = 1 - f;
    const bool steps = !stance[static_cast<std::size_t>(f)] || (stance[0] && stance[1]);
    if (!steps) continue;
    const double side = f == kLeft ? 1.0 : -1.0;  // +y is the robot's left
    const Eigen::Vector2d offset(settings_.landing.step_length,
                                 side * settings_.landing.step_width);
    regions_[static_cast<std::size_t>(region_count_++)] = {
        f, RegionRole::kLanding, RegionSource::kNominalStep,
        sole_p_[static_cast<std::size_t>(other)].head<2>() + R_yaw * offset};
  }
}

const msg::TerrainEstimate* PerceptionNode::onHeightScan(const msg::HeightScan& scan,
                                                         std::int64_t now_ns) {
  const auto t_begin = std::chrono::steady_clock::now();
  ++messages_in_;
  if (scan.sample_count > scan.samples.size()) {
    ++rejected_invalid_;
    return nullptr;
  }
  // lockstep: the plant re-sends a tick's scan while it waits (a reader that matched late missed
  // it); a scan already fused is answered with the same estimate and ack, not fused twice
  if (lockstep_ && acked_ && scan.tick == ack_.tick && scan.header.sim_time_ns == scan_sim_ns_)
    return &estimate_;
  // a plant that restarted: its sim time runs from zero again, and the old map is another run's
  if (have_scan_ && scan.header.sim_time_ns < scan_sim_ns_) {
    estimator_.map().clear();
    plan_ = PlanSummary{};
    ++map_resets_;
  }
  const ScanView view = readHeightScan(scan, scan_buffer_);
  plan_used_ = &plan_;
  if (lockstep_ && plan_.valid && plan_.tick >= scan.tick) plan_used_ = &plan_before_;
  Eigen::Vector2d center = view.sensor_position.head<2>();
  if (have_state_) {
    updateKinematics();
    center = Eigen::Vector2d(state_.base_position[0], state_.base_position[1]) +
             settings_.map_center_ahead * Eigen::Vector2d(std::cos(yaw_), std::sin(yaw_));
  }
  last_fuse_ = estimator_.fuse(view, center);
  have_scan_ = true;
  scan_wall_ns_ = now_ns;
  scan_sim_ns_ = view.sim_time_ns;
  ++scans_fused_;

  placeRegions();
  for (int k = 0; k < region_count_; ++k) {
    const Region& region = regions_[static_cast<std::size_t>(k)];
    planes_[static_cast<std::size_t>(k)] =
        truth_ ? estimator_.truthPlane(*truth_, region)
               : estimator_.fitRegion(region, view.sim_time_ns, settings_.estimator.fit.model);
  }
  if (truth_)
    estimator_.fillTruthGrid(*truth_, grid_);
  else
    estimator_.fillGrid(grid_);

  // the estimate in the interface's neutral form, then the one conversion to the message
  interface::TerrainEstimate& e = neutral_;
  e.t = view.sim_time_ns;
  e.plane_count = 0;
  for (int k = 0; k < region_count_; ++k) {
    const RegionPlane& p = planes_[static_cast<std::size_t>(k)];
    if (!p.fit.valid) {
      ++failed_fits_;
      continue;
    }
    e.planes[static_cast<std::size_t>(e.plane_count++)] = toTerrainPlane(p);
  }
  for (int k = e.plane_count; k < interface::kMaxTerrainPlanes; ++k)
    e.planes[static_cast<std::size_t>(k)] = interface::TerrainPlane {};
  writeHeightGrid(grid_, e);
  e.scan_seq = scan.header.seq;
  e.scans_fused = scans_fused_;
  e.state_t = have_state_ ? state_.header.sim_time_ns : 0;
  e.ground_truth = truth_ != nullptr;
  e.scan_tick = scan.tick;
  e.next_scan_tick = lockstep_ ? scan.next_tick : 0;
  interface::writeTerrainEstimate(e, estimate_);
  estimate_.header.source_id.assign(name_);
  if (lockstep_) {
    interface::writeLockstepAck({scan.tick, name_, scan.next_tick}, ack_);
    acked_ = true;
    ack_.header.sim_time_ns = scan.header.sim_time_ns;
    ack_.header.source_id.assign(name_);
  }
  if (landing_nominal_ && have_state_) ++fallbacks_;
  ++messages_out_;
  checkStale(now_ns);
  loop_time_us_ =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t_begin).count();
  return &estimate_;
}

bool PerceptionNode::checkStale(std::int64_t now_ns) {
  const NodeMode before = mode_;
  const double scan_age_wall = seconds(now_ns - scan_wall_ns_);
  const double state_age_wall = seconds(now_ns - state_wall_ns_);
  const double scan_lag_sim = have_state_ ? seconds(state_.header.sim_time_ns - scan_sim_ns_) : 0.0;
  const HealthSettings& h = settings_.health;
  if (!have_scan_) {
    setMode(NodeMode::kStarting, "no HeightScan yet");
  } else if (!lockstep_ && scan_age_wall > h.scan_stale_s) {
    setMode(NodeMode::kScanStale, "HeightScan stale: none for %.2f s", scan_age_wall);
  } else if (scan_lag_sim > h.scan_stale_s) {
    setMode(NodeMode::kScanStale, "HeightScan stale: %.2f s of sim time behind RobotState",
            scan_lag_sim);
  } else if (!have_state_) {
    setMode(NodeMode::kNoState, "no RobotState yet: no foothold regions");
  } else if (!lockstep_ && state_age_wall > h.state_stale_s) {
    setMode(NodeMode::kStateStale, "RobotState stale: none for %.2f s", state_age_wall);
  } else if (mode_ != NodeMode::kOk) {
    setMode(NodeMode::kOk, "");
  }
  return mode_ != before;
}

msg::ServiceHealth PerceptionNode::health() const {
  msg::ServiceHealth h;
  h.header.sim_time_ns = have_scan_ ? scan_sim_ns_ : 0;
  h.header.source_id.assign(name_);
  h.service.assign(name_);
  h.mode = mode_ == NodeMode::kOk ? msg::HealthMode::HEALTH_OK : msg::HealthMode::HEALTH_DEGRADED;
  h.reason.assign(reason_.data());
  h.messages_in = messages_in_;
  h.messages_out = messages_out_;
  h.deadline_missed = deadline_missed_;
  h.rejected_invalid = rejected_invalid_ + rejected_at_bus_;
  h.fallbacks = fallbacks_;
  h.solver_failures = failed_fits_;
  h.loop_time_us = loop_time_us_;
  return h;
}

}  // namespace stride::perception
