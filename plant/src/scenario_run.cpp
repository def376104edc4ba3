#include "stride/plant/scenario_run.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "stride/math/rotation.hpp"

namespace stride::plant {

ScenarioRun::ScenarioRun(const Scenario& scenario, const PlantModel& model)
    : scenario_(scenario),
      terrain_(std::make_unique<Terrain>(scenario.terrain)),
      plant_(std::make_unique<Plant>(model, *terrain_)),
      scanner_(scenario.height_scan) {
  plant_->reset(initialConfiguration(scenario_, *plant_), initialVelocity(scenario_, *plant_));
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
  com_start_xy_ = centerOfMass().head<2>();
  base_start_xy_ = plant_->state().q.head<2>();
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
  // the wrench acts over the step [t, t + dt): sample it at the step's start
  const PlantState& s = plant_->step(command, disturbanceAt(plant_->state().time));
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
  if (csv_ && s.tick % static_cast<uint64_t>(scenario_.log.decimation) == 0) writeCsvRow();
  return s;
}

bool ScenarioRun::dueAtRate(double hz) const {
  const auto every =
      std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(scenario_.rates.physics_hz / hz)));
  return plant_->state().tick % every == 0;
}

bool ScenarioRun::scanDue() const {
  return scenario_.height_scan.enabled && dueAtRate(scenario_.height_scan.rate_hz);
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
  h += ",dist_fx,dist_fy,dist_fz,dist_tx,dist_ty,dist_tz,max_depth,saturation_total\n";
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
  for (int i = 0; i < 3; ++i) std::fprintf(csv_, ",%.9g", s.disturbance.force(i));
  for (int i = 0; i < 3; ++i) std::fprintf(csv_, ",%.9g", s.disturbance.torque(i));
  std::fprintf(csv_, ",%.9g,%llu\n", s.max_depth,
               static_cast<unsigned long long>(s.saturation_total));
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
  j["failure_torso_height_below_m"] = scenario_.failure.torso_height_below;
  j["terrain"] = toString(scenario_.terrain.type);
  j["terrain_max_slope_deg"] = terrain_->maxSlope() * 180.0 / M_PI;
  j["csv"] = csv_path_;
  const std::string path =
      (std::filesystem::path(scenario_.log.folder) / (scenario_.name + "_summary.json")).string();
  std::ofstream out(path);
  out << j.dump(2) << "\n";
  return path;
}

}  // namespace stride::plant
