#include "stride/plant/scenario_run.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string_view>

#include "stride/math/rotation.hpp"

namespace stride::plant {

ScenarioRun::ScenarioRun(const Scenario& scenario, const PlantModel& model)
    : scenario_(scenario),
      terrain_(std::make_unique<Terrain>(scenario.terrain)),
      plant_(std::make_unique<Plant>(model, *terrain_)),
      scanner_(scenario.height_scan) {
  plant_->reset(initialConfiguration(scenario_, *plant_), initialVelocity(scenario_, *plant_));
  // the impacts record: bounded, allocated and touched here, not in a tick (docs/reliability.md
  // "The soak": a record filled tick by tick grew the plant's RSS)
  impacts_.reserve(1 << 14);
  impacts_.resize(impacts_.capacity());
  impacts_.clear();
  if (scenario_.log.enabled) {
    std::error_code ec;
    std::filesystem::create_directories(scenario_.log.folder, ec);
    csv_path_ = (std::filesystem::path(scenario_.log.folder) / (scenario_.name + ".csv")).string();
    csv_ = std::fopen(csv_path_.c_str(), "w");
    if (!csv_)
      throw ScenarioError(scenario_.source + ": log.folder = '" + scenario_.log.folder +
                          "': cannot write " + csv_path_);
    writeCsvHeader();
    writeCsvRow();
  }
  min_torso_height_ = torsoHeight();
  initial_torso_height_ = min_torso_height_;
  com_start_xy_ = centerOfMass().head<2>();
  base_start_xy_ = plant_->state().q.head<2>();
  // the mean velocities are taken over the last 10 s (at least the part after the first second)
  velocity_window_start_ = std::max(1.0, scenario_.duration - 10.0);
}

ScenarioRun::~ScenarioRun() {
  if (csv_) std::fclose(csv_);
}

Wrench ScenarioRun::disturbanceAt(double t) const {
  Wrench w;
  for (const auto* list : {&scenario_.disturbances, &injected_})
    for (const DisturbanceEvent& e : *list)
      if (e.activeAt(t)) {
        w.force += e.force;
        w.torque += e.torque;
      }
  return w;
}

void ScenarioRun::injectDisturbance(const DisturbanceEvent& event) { injected_.push_back(event); }

VelocityCommandPoint ScenarioRun::velocityCommandAt(double t) const {
  VelocityCommandPoint out;
  out.time = t;
  for (const VelocityCommandPoint& p : scenario_.velocity_commands) {
    if (p.time > t) break;
    out = p;
  }
  return out;
}

Eigen::Vector3d ScenarioRun::centerOfMassVelocity() const {
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  double mass = 0.0;
  for (int b = 0; b < plant_->model().robot().numBodies(); ++b) {
    const double m = plant_->bodyMass(b);
    weighted += m * plant_->bodyLinearVelocity(b);
    mass += m;
  }
  return weighted / mass;
}

Eigen::Vector3d ScenarioRun::centerOfMass() const {
  // Σ m_i p_i / Σ m_i over the ODE bodies (each sits at its link's centre of mass)
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  double mass = 0.0;
  for (int b = 0; b < plant_->model().robot().numBodies(); ++b) {
    const double m = plant_->bodyMass(b);
    weighted += m * plant_->bodyComWorld(b);
    mass += m;
  }
  return weighted / mass;
}

double ScenarioRun::torsoHeight() const {
  const Eigen::VectorXd& q = plant_->state().q;
  return q(2) - terrain_->height(q(0), q(1));
}

const PlantState& ScenarioRun::step(const PlantCommand& command) {
  // The scenario's wrench acts about the whole-body CoM (the paper's "applied at the CoM"). ODE
  // applies a body force at that body's CoM, so the force goes to the torso body with the moment
  // (p_G − p_T) × F that makes the wrench about p_G exactly the scenario's. It is sampled at the
  // start of the step and held over [t, t + dt).
  disturbance_at_com_ = disturbanceAt(plant_->state().time);
  Wrench applied = disturbance_at_com_;
  if (applied.force.squaredNorm() > 0.0) {
    const Eigen::Vector3d p_G = centerOfMass(), p_T = plant_->bodyComWorld(0);
    applied.torque += (p_G - p_T).cross(applied.force);
  }
  const PlantState& s = plant_->step(command, applied);
  const double h = torsoHeight();
  min_torso_height_ = std::min(min_torso_height_, h);
  const Eigen::Vector3d rpy =
      math::quaternionToRpy(Eigen::Quaterniond(s.q(3), s.q(4), s.q(5), s.q(6)));
  max_abs_roll_ = std::max(max_abs_roll_, std::abs(rpy.x()));
  max_abs_pitch_ = std::max(max_abs_pitch_, std::abs(rpy.y()));
  max_penetration_ = std::max(max_penetration_, s.max_depth);
  max_com_drift_ = std::max(max_com_drift_, (centerOfMass().head<2>() - com_start_xy_).norm());
  max_base_drift_ = std::max(max_base_drift_, (s.q.head<2>() - base_start_xy_).norm());
  if (!fell_ && h < scenario_.failure.torso_height_below) {
    fell_ = true;
    fall_time_ = s.time;
  }
  updateMetrics(s);
  if (csv_ && s.tick % static_cast<uint64_t>(scenario_.log.decimation) == 0) writeCsvRow();
  return s;
}

void ScenarioRun::updateMetrics(const PlantState& s) {
  const double dt = scenario_.physics.dt;
  const Eigen::Vector3d rpy =
      math::quaternionToRpy(Eigen::Quaterniond(s.q(3), s.q(4), s.q(5), s.q(6)));
  unwrapped_yaw_ += math::wrapAngle(rpy.z() - last_yaw_);
  last_yaw_ = rpy.z();
  if (s.time >= 1.0) {
    max_abs_roll_late_ = std::max(max_abs_roll_late_, std::abs(rpy.x()));
    max_abs_pitch_late_ = std::max(max_abs_pitch_late_, std::abs(rpy.y()));
    max_height_deviation_ =
        std::max(max_height_deviation_, std::abs(torsoHeight() - initial_torso_height_));
  }
  if (s.time >= velocity_window_start_) {
    if (velocity_samples_ == 0) yaw_window_start_ = unwrapped_yaw_;
    const VelocityCommandPoint c = velocityCommandAt(s.time);
    commanded_sum_ += Eigen::Vector3d(c.vx, c.vy, c.yaw_rate);
    // the CoM velocity in the heading frame of the torso
    const Eigen::Vector3d v = centerOfMassVelocity();
    const double cy = std::cos(rpy.z()), sy = std::sin(rpy.z());
    achieved_sum_.x() += cy * v.x() + sy * v.y();
    achieved_sum_.y() += -sy * v.x() + cy * v.y();
    ++velocity_samples_;
  }
  // contact onsets and their peak normal force; the slip of each loaded stance
  constexpr double kLoad = 20.0;            // N: a foot carrying load
  constexpr double kImpactWindow = 0.06;    // s after the onset
  constexpr double kOffBeforeOnset = 0.03;  // s unloaded before a load counts as a new onset
  constexpr double kSlipThreshold = 0.01;   // m of sliding in one stance counts as a slip
  for (int f = 0; f < 2; ++f) {
    FootTracker& ft = feet_[static_cast<size_t>(f)];
    const FootContactState& fc = s.feet[static_cast<size_t>(f)];
    const bool loaded = fc.normal_force > kLoad;
    if (loaded && !ft.loaded) {
      if (ft.unload_time < 0.0 || s.time - ft.unload_time >= kOffBeforeOnset) {
        if (s.time > dt * 1.5) {  // the feet start on the ground: not an impact
          ft.onset = s.time;
          ft.peak = 0.0;
          ft.in_window = true;
        }
      }
      ft.slip = 0.0;
      ft.load_time = s.time;
    }
    if (ft.in_window) {
      ft.peak = std::max(ft.peak, fc.normal_force);
      if (s.time - ft.onset >= kImpactWindow) {
        if (impacts_.size() < impacts_.capacity()) impacts_.push_back({f, ft.onset, ft.peak});
        ft.in_window = false;
      }
    }
    if (loaded) ft.slip += fc.sole_velocity_W.head<2>().norm() * dt;
    if (!loaded && ft.loaded) {
      ft.unload_time = s.time;
      if (ft.slip > kSlipThreshold) ++slips_;
      max_slip_ = std::max(max_slip_, ft.slip);
    }
    ft.loaded = loaded;
  }
}

bool ScenarioRun::dueAtRate(double hz) const {
  const auto every =
      std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(scenario_.rates.physics_hz / hz)));
  return plant_->state().tick % every == 0;
}

bool ScenarioRun::scanDue() const {
  return scenario_.height_scan.enabled && dueAtRate(scenario_.height_scan.rate_hz);
}
std::uint64_t ScenarioRun::scanPeriodTicks() const {
  if (!scenario_.height_scan.enabled) return 0;
  return std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(scenario_.rates.physics_hz /
                                                                  scenario_.height_scan.rate_hz)));
}
bool ScenarioRun::healthDue() const { return dueAtRate(scenario_.rates.health_hz); }
bool ScenarioRun::velocityCommandDue() const {
  return dueAtRate(scenario_.rates.velocity_command_hz);
}

bool ScenarioRun::finished() const {
  if (fell_ && scenario_.failure.stop_on_fall) return true;
  return plant_->state().time >= scenario_.duration - 0.5 * scenario_.physics.dt;
}

uint64_t ScenarioRun::deadlineMissesTotal() const {
  uint64_t n = 0;
  for (const auto& [topic, count] : deadline_misses_) n += count;
  return n;
}

void ScenarioRun::writeCsvHeader() {
  std::string h =
      "time,tick,base_x,base_y,base_z,quat_w,quat_x,quat_y,quat_z,roll,pitch,yaw,"
      "v_B_x,v_B_y,v_B_z,omega_B_x,omega_B_y,omega_B_z,torso_height";
  const auto& names = plant_->model().robot().jointNames();
  for (const char* prefix : {"q_", "qd_", "tau_"})
    for (const std::string& n : names) h += std::string(",") + prefix + n;
  for (const char* foot : {"right", "left"}) {
    const std::string f(foot);
    h += "," + f + "_contact," + f + "_points," + f + "_fx," + f + "_fy," + f + "_fz," + f +
         "_mx," + f + "_my," + f + "_mz," + f + "_cop_x," + f + "_cop_y," + f + "_cop_z";
  }
  h += ",dist_fx,dist_fy,dist_fz,dist_tx,dist_ty,dist_tz,max_depth,saturation_total";
  h += ",com_x,com_y,com_z,com_vx,com_vy,com_vz,cmd_vx,cmd_vy,cmd_yaw_rate,right_fn,left_fn\n";
  std::fputs(h.c_str(), csv_);
}

void ScenarioRun::writeCsvRow() {
  const PlantState& s = plant_->state();
  const Eigen::Vector3d rpy =
      math::quaternionToRpy(Eigen::Quaterniond(s.q(3), s.q(4), s.q(5), s.q(6)));
  std::fprintf(csv_, "%.6f,%llu", s.time, static_cast<unsigned long long>(s.tick));
  for (int i = 0; i < 7; ++i) std::fprintf(csv_, ",%.9g", s.q(i));
  for (int i = 0; i < 3; ++i) std::fprintf(csv_, ",%.9g", rpy(i));
  for (int i = 0; i < 6; ++i) std::fprintf(csv_, ",%.9g", s.v(i));
  std::fprintf(csv_, ",%.9g", torsoHeight());
  const int nj = plant_->model().numJoints();
  for (int j = 0; j < nj; ++j) std::fprintf(csv_, ",%.9g", s.q(7 + j));
  for (int j = 0; j < nj; ++j) std::fprintf(csv_, ",%.9g", s.v(6 + j));
  for (int j = 0; j < nj; ++j) std::fprintf(csv_, ",%.9g", s.tau(j));
  for (const FootContactState& f : s.feet) {
    std::fprintf(csv_, ",%d,%d", f.in_contact ? 1 : 0, f.points);
    for (int i = 0; i < 3; ++i) std::fprintf(csv_, ",%.9g", f.force_W(i));
    for (int i = 0; i < 3; ++i) std::fprintf(csv_, ",%.9g", f.torque_W(i));
    for (int i = 0; i < 3; ++i) std::fprintf(csv_, ",%.9g", f.cop_W(i));
  }
  // the disturbance as the scenario states it: about the whole-body CoM
  for (int i = 0; i < 3; ++i) std::fprintf(csv_, ",%.9g", disturbance_at_com_.force(i));
  for (int i = 0; i < 3; ++i) std::fprintf(csv_, ",%.9g", disturbance_at_com_.torque(i));
  std::fprintf(csv_, ",%.9g,%llu", s.max_depth,
               static_cast<unsigned long long>(s.saturation_total));
  const Eigen::Vector3d com = centerOfMass(), com_v = centerOfMassVelocity();
  const VelocityCommandPoint c = velocityCommandAt(s.time);
  for (int i = 0; i < 3; ++i) std::fprintf(csv_, ",%.9g", com(i));
  for (int i = 0; i < 3; ++i) std::fprintf(csv_, ",%.9g", com_v(i));
  std::fprintf(csv_, ",%.9g,%.9g,%.9g,%.9g,%.9g\n", c.vx, c.vy, c.yaw_rate, s.feet[0].normal_force,
               s.feet[1].normal_force);
}

RunSummary ScenarioRun::summary(double wall_seconds, const std::string& end_reason) const {
  const PlantState& s = plant_->state();
  RunSummary r;
  r.scenario = scenario_.name;
  r.mode = toString(scenario_.mode);
  r.end_reason = end_reason;
  r.fell = fell_;
  r.fall_time = fall_time_;
  r.sim_time = s.time;
  r.ticks = s.tick;
  r.wall_time = wall_seconds;
  r.real_time_factor = wall_seconds > 0.0 ? s.time / wall_seconds : 0.0;
  r.min_torso_height = min_torso_height_;
  r.max_abs_pitch = max_abs_pitch_;
  r.max_abs_roll = max_abs_roll_;
  r.max_penetration = max_penetration_;
  r.max_com_drift = max_com_drift_;
  r.final_com_drift = (centerOfMass().head<2>() - com_start_xy_).norm();
  r.max_base_drift = max_base_drift_;
  r.final_base_drift = (s.q.head<2>() - base_start_xy_).norm();
  r.saturation_total = s.saturation_total;
  const auto& names = plant_->model().robot().jointNames();
  for (size_t j = 0; j < names.size(); ++j)
    r.saturation_per_joint[names[j]] = s.saturation_per_joint[j];
  r.deadline_misses = deadline_misses_;
  r.hold_ticks = hold_ticks_;
  r.damping_ticks = damping_ticks_;
  r.invalid_commands = invalid_commands_;
  r.max_abs_pitch_after_1s = max_abs_pitch_late_;
  r.max_abs_roll_after_1s = max_abs_roll_late_;
  r.initial_torso_height = initial_torso_height_;
  r.max_torso_height_deviation_after_1s = max_height_deviation_;
  r.velocity_window_start = velocity_window_start_;
  r.velocity_window_end = s.time;
  if (velocity_samples_ > 0) {
    const double n = static_cast<double>(velocity_samples_);
    r.mean_commanded_velocity = commanded_sum_ / n;
    r.mean_achieved_velocity = achieved_sum_ / n;
    const double span = s.time - velocity_window_start_;
    r.mean_achieved_velocity.z() = span > 0.0 ? (unwrapped_yaw_ - yaw_window_start_) / span : 0.0;
  }
  r.impacts = impacts_;
  r.slips = slips_;
  r.max_slip_distance = max_slip_;
  return r;
}

std::string ScenarioRun::writeSummary(const RunSummary& r) const {
  if (!scenario_.log.enabled) return {};
  if (csv_) std::fflush(csv_);
  nlohmann::json j;
  j["scenario"] = r.scenario;
  j["source"] = scenario_.source;
  j["mode"] = r.mode;
  j["end_reason"] = r.end_reason;
  j["fell"] = r.fell;
  j["fall_time_s"] = r.fell ? nlohmann::json(r.fall_time) : nlohmann::json(nullptr);
  j["sim_time_s"] = r.sim_time;
  j["ticks"] = r.ticks;
  j["wall_time_s"] = r.wall_time;
  j["real_time_factor"] = r.real_time_factor;
  j["min_torso_height_m"] = r.min_torso_height;
  j["max_abs_pitch_rad"] = r.max_abs_pitch;
  j["max_abs_roll_rad"] = r.max_abs_roll;
  j["max_penetration_m"] = r.max_penetration;
  j["max_com_drift_m"] = r.max_com_drift;
  j["final_com_drift_m"] = r.final_com_drift;
  j["max_base_drift_m"] = r.max_base_drift;
  j["final_base_drift_m"] = r.final_base_drift;
  j["torque_saturation"] = {{"total", r.saturation_total}, {"per_joint", r.saturation_per_joint}};
  j["deadline_misses"] = r.deadline_misses;
  j["realtime_hold_ticks"] = r.hold_ticks;
  j["realtime_damping_ticks"] = r.damping_ticks;
  j["invalid_commands"] = r.invalid_commands;
  {
    // realtime: the JointCommand gaps that reached joint damping (the controller killed or hung)
    nlohmann::json gaps = nlohmann::json::array();
    double longest = 0.0;
    for (const CommandGapRecord& g : r.command_gaps) {
      const bool back = g.back_at >= 0.0;
      gaps.push_back({{"held_from_s", g.held_from},
                      {"damping_from_s", g.damping_from},
                      {"back_at_s", back ? nlohmann::json(g.back_at) : nlohmann::json(nullptr)},
                      {"wall_s", back ? nlohmann::json(g.wall_s) : nlohmann::json(nullptr)},
                      {"damping_ticks", g.damping_ticks}});
      longest = std::max(longest, (back ? g.back_at : r.sim_time) - g.held_from);
    }
    j["realtime_command_gaps"] = {{"count", r.command_gaps.size()},
                                  {"longest_s", longest},
                                  {"hold_only", r.hold_only_gaps},
                                  {"gaps", gaps}};
  }
  j["failure_torso_height_below_m"] = scenario_.failure.torso_height_below;
  j["terrain"] = toString(scenario_.terrain.type);
  j["terrain_max_slope_deg"] = terrain_->maxSlope() * 180.0 / M_PI;
  j["csv"] = csv_path_;
  j["disturbance_application_point"] = "whole-body centre of mass";
  // walking
  j["max_abs_pitch_after_1s_rad"] = r.max_abs_pitch_after_1s;
  j["max_abs_roll_after_1s_rad"] = r.max_abs_roll_after_1s;
  j["initial_torso_height_m"] = r.initial_torso_height;
  j["max_torso_height_deviation_after_1s_m"] = r.max_torso_height_deviation_after_1s;
  const auto vec3 = [](const Eigen::Vector3d& v) { return nlohmann::json{v.x(), v.y(), v.z()}; };
  j["velocity"] = {{"window_s", {r.velocity_window_start, r.velocity_window_end}},
                   {"commanded_vx_vy_yaw_rate", vec3(r.mean_commanded_velocity)},
                   {"achieved_vx_vy_yaw_rate", vec3(r.mean_achieved_velocity)}};
  {
    std::vector<double> peaks;
    for (const ImpactRecord& i : r.impacts) peaks.push_back(i.peak_force);
    std::vector<double> sorted = peaks;
    std::sort(sorted.begin(), sorted.end());
    const double weight = plant_->model().robot().totalMass() * 9.81;
    const double max = sorted.empty() ? 0.0 : sorted.back();
    const double median = sorted.empty() ? 0.0 : sorted[sorted.size() / 2];
    j["touchdown_impacts"] = {{"count", peaks.size()},
                              {"max_peak_force_N", max},
                              {"median_peak_force_N", median},
                              {"max_peak_force_body_weights", max / weight}};
  }
  j["slips"] = r.slips;
  j["lockstep_acks_dropped"] = r.lockstep_acks_dropped;
  j["lockstep_state_resends"] = r.lockstep_state_resends;
  j["lockstep_state_resends_after_start"] = r.lockstep_state_resends_after_start;
  j["lockstep_ignored_answers"] = r.lockstep_ignored_answers;
  j["max_slip_distance_m"] = r.max_slip_distance;
  {
    std::vector<double> errors;
    for (const TouchdownRecord& t : r.touchdowns)
      if (t.kind != "forced") errors.push_back((t.planned - t.actual).head<2>().norm());
    std::sort(errors.begin(), errors.end());
    j["gait"] = {
        {"steps", r.steps},
        {"early_touchdowns", r.early_touchdowns},
        {"on_time_touchdowns", r.on_time_touchdowns},
        {"late_touchdowns", r.late_touchdowns},
        {"forced_touchdowns", r.forced_touchdowns},
        {"recorded_touchdowns", r.touchdowns.size()},
        {"median_foot_placement_error_m",
         errors.empty() ? nlohmann::json(nullptr) : nlohmann::json(errors[errors.size() / 2])},
        {"max_foot_placement_error_m",
         errors.empty() ? nlohmann::json(nullptr) : nlohmann::json(errors.back())}};
  }
  {
    std::vector<double> solve;
    uint64_t not_solved = 0, degraded = 0;
    for (const PlanRecord& p : r.plans) {
      solve.push_back(p.solve_time_us);
      not_solved += std::string_view(p.status) != "solved";
      degraded += p.degraded;
    }
    std::sort(solve.begin(), solve.end());
    j["plans"] = {{"count", r.plans.size()},
                  {"not_solved", not_solved},
                  {"degraded", degraded},
                  {"median_solve_time_us", solve.empty() ? nlohmann::json(nullptr)
                                                         : nlohmann::json(solve[solve.size() / 2])},
                  {"max_solve_time_us",
                   solve.empty() ? nlohmann::json(nullptr) : nlohmann::json(solve.back())}};
  }
  // the events as CSV beside the log (for plots and the viewer)
  {
    const auto base = std::filesystem::path(scenario_.log.folder) / scenario_.name;
    std::ofstream td(base.string() + "_touchdowns.csv");
    td << "foot,kind,tick,time,planned_time,liftoff_time,swing_time,planned_x,planned_y,planned_z,"
          "actual_x,actual_y,actual_z,placement_error,terrain_minus_plan\n";
    for (const TouchdownRecord& t : r.touchdowns) {
      char line[512];
      std::snprintf(line, sizeof(line),
                    "%d,%s,%llu,%.6f,%.6f,%.6f,%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
                    t.foot, t.kind.c_str(), static_cast<unsigned long long>(t.tick), t.time,
                    t.planned_time, t.liftoff_time, t.time - t.liftoff_time, t.planned.x(),
                    t.planned.y(), t.planned.z(), t.actual.x(), t.actual.y(), t.actual.z(),
                    (t.planned - t.actual).head<2>().norm(), t.terrain_minus_plan);
      td << line;
    }
    std::ofstream pl(base.string() + "_plans.csv");
    pl << "time,source,status,iterations,solve_time_us,total_time_us,degraded\n";
    for (const PlanRecord& p : r.plans) {
      char line[256];
      std::snprintf(line, sizeof(line), "%.6f,%s,%s,%d,%.3f,%.3f,%d\n", p.time, p.source.c_str(),
                    p.status, p.iterations, p.solve_time_us, p.total_time_us, p.degraded ? 1 : 0);
      pl << line;
    }
    std::ofstream im(base.string() + "_impacts.csv");
    im << "foot,time,peak_normal_force\n";
    for (const ImpactRecord& i : r.impacts)
      im << i.foot << "," << i.time << "," << i.peak_force << "\n";
  }
  const std::string path =
      (std::filesystem::path(scenario_.log.folder) / (scenario_.name + "_summary.json")).string();
  std::ofstream out(path);
  out << j.dump(2) << "\n";
  return path;
}

}  // namespace stride::plant
