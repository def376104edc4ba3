#include "stride/viewer/scene_export.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>

#include "stride/math/rotation.hpp"
#include "stride/model/model.hpp"
#include "stride/plant/scenario.hpp"
#include "stride/plant/terrain.hpp"

namespace stride::viewer {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Rounded for the page: 1 µm, 1e-6 of a unit quaternion, 1 mN. Keeps the file small; the page
// draws at far coarser resolution.
double r6(double x) { return std::isfinite(x) ? std::round(x * 1e6) / 1e6 : x; }
double r3(double x) { return std::isfinite(x) ? std::round(x * 1e3) / 1e3 : x; }

json vec(const Eigen::Vector3d& p) { return json::array({r6(p.x()), r6(p.y()), r6(p.z())}); }
json quatWxyz(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  return json::array({r6(q.w()), r6(q.x()), r6(q.y()), r6(q.z())});
}

// NaN is not JSON: a missing sample becomes null.
json num(double x, bool fine = false) {
  if (!std::isfinite(x)) return nullptr;
  return fine ? r6(x) : r3(x);
}

const char* shapeType(model::CollisionShape::Type t) {
  switch (t) {
    case model::CollisionShape::Type::kBox:
      return "box";
    case model::CollisionShape::Type::kCylinder:
      return "cylinder";
    case model::CollisionShape::Type::kSphere:
      return "sphere";
  }
  return "box";
}

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// stance phases from a contact flag column at the CSV's full rate
struct Stance {
  std::size_t on, off;  // rows [on, off]
};
std::vector<Stance> stancePhases(const std::vector<double>& contact) {
  std::vector<Stance> out;
  bool in = false;
  std::size_t on = 0;
  for (std::size_t i = 0; i < contact.size(); ++i) {
    const bool c = contact[i] > 0.5;
    if (c && !in) on = i;
    if (!c && in) out.push_back({on, i - 1});
    in = c;
  }
  if (in) out.push_back({on, contact.size() - 1});
  return out;
}

}  // namespace

std::vector<std::size_t> selectFrameRows(const std::vector<double>& time, double frame_rate_hz) {
  std::vector<std::size_t> rows;
  if (time.empty()) return rows;
  const double period = 1.0 / frame_rate_hz;
  const double t0 = time.front();
  long next = 0;
  for (std::size_t i = 0; i < time.size(); ++i) {
    // the first row at or after t0 + k period (1 µs of slack for the log's printed precision)
    if (time[i] - t0 >= next * period - 1e-6) {
      rows.push_back(i);
      next = static_cast<long>(std::floor((time[i] - t0) / period + 1e-6)) + 1;
    }
  }
  if (rows.back() != time.size() - 1) rows.push_back(time.size() - 1);
  return rows;
}

json exportGeometry(const model::RobotModel& model, double foot_radius) {
  json bodies = json::array();
  for (int b = 0; b < model.numBodies(); ++b) {
    const model::Body& body = model.body(b);
    json shapes = json::array();
    for (const model::CollisionShape& s : body.collisions) {
      json size;
      switch (s.type) {
        case model::CollisionShape::Type::kBox:
          size = vec(s.size);
          break;
        case model::CollisionShape::Type::kCylinder:
          size = json::array({r6(s.size.x()), r6(s.size.y())});
          break;
        case model::CollisionShape::Type::kSphere:
          size = json::array({r6(s.size.x())});
          break;
      }
      shapes.push_back({{"type", shapeType(s.type)},
                        {"link", s.link},
                        {"size", size},
                        {"position", vec(s.X_BG.translation)},
                        {"quaternion_wxyz", quatWxyz(s.X_BG.rotation)}});
    }
    // bones: from the body origin (its joint) to each child's joint and to the body's named
    // frames (sole, hand), so that links without collision geometry are drawn too
    json bones = json::array();
    for (int c = 0; c < model.numBodies(); ++c)
      if (model.body(c).parent == b && model.body(c).X_PJ.translation.norm() > 1e-3)
        bones.push_back(vec(model.body(c).X_PJ.translation));
    for (const model::Frame& f : model.frames())
      if (f.body == b && f.name != body.name && !endsWith(f.name, "_toe") &&
          !endsWith(f.name, "_heel") && f.X_BF.translation.norm() > 1e-2)
        bones.push_back(vec(f.X_BF.translation));
    bodies.push_back({{"name", body.name},
                      {"parent", body.parent},
                      {"joint", body.joint_name},
                      {"shapes", shapes},
                      {"bones", bones}});
  }
  json feet = json::array();
  for (int f = 0; f < model::kNumFeet; ++f) {
    const model::FootFrames& ff = model.foot(f);
    const model::Frame& heel = model.frame(ff.heel);
    const model::Frame& toe = model.frame(ff.toe);
    feet.push_back({{"foot", f == 0 ? "right" : "left"},
                    {"body", heel.body},
                    {"heel", vec(heel.X_BF.translation)},
                    {"toe", vec(toe.X_BF.translation)},
                    {"radius", foot_radius}});
  }
  return {{"robot", model.robotName()},
          {"source", model.sourcePath()},
          {"total_mass_kg", model.totalMass()},
          {"bodies", bodies},
          {"feet", feet}};
}

json exportRun(const RunFiles& run, const model::RobotModel& model,
               const ExportSettings& settings) {
  const CsvTable log = CsvTable::read(run.plant_csv);
  if (log.rows() == 0) throw InputError(run.plant_csv + ": no data rows");
  json warnings = json::array();

  // scenario: terrain, command schedule, foot radius
  std::optional<plant::Scenario> scenario;
  if (run.scenario) {
    try {
      scenario = plant::loadScenario(*run.scenario);
    } catch (const std::exception& e) {
      throw InputError(e.what());
    }
  } else {
    warnings.push_back(
        "no scenario file (none given, none in the folder, the summary's source "
        "not found): the terrain is drawn flat and the command is unknown");
  }
  std::optional<plant::Terrain> terrain;
  if (scenario) terrain.emplace(scenario->terrain);
  const double foot_radius =
      scenario ? scenario->physics.contact.foot_radius : settings.foot_radius;

  // required columns: the configuration q
  const std::vector<double>& time = log.col("time");
  const char* base_cols[7] = {"base_x", "base_y", "base_z", "quat_w", "quat_x", "quat_y", "quat_z"};
  std::vector<const std::vector<double>*> qcols;
  for (const char* c : base_cols) qcols.push_back(&log.col(c));
  for (const std::string& j : model.jointNames()) qcols.push_back(&log.col("q_" + j));

  const std::vector<std::size_t> rows = selectFrameRows(time, settings.frame_rate_hz);
  const int nb = model.numBodies();
  model::RobotData data(model);
  Eigen::VectorXd q(model.nq());

  json t_frames = json::array(), row_index = json::array(), poses = json::array(),
       com = json::array(), push_point = json::array();
  // where the plant applied the push: the whole-body CoM when its summary says so (issue #11),
  // else (older runs) the torso body's CoM
  bool push_at_whole_body_com = false;
  if (run.summary) {
    const json j = readJsonFile(*run.summary);
    push_at_whole_body_com =
        j.value("disturbance_application_point", std::string()) == "whole-body centre of mass";
  }
  std::map<std::string, json> sig;
  auto put = [&sig](const std::string& name, double v, bool fine = false) {
    sig[name].push_back(num(v, fine));
  };
  const auto* vbx = log.find("v_B_x");
  const auto* vby = log.find("v_B_y");
  const auto* vbz = log.find("v_B_z");
  const auto* wbx = log.find("omega_B_x");
  const auto* wby = log.find("omega_B_y");
  const auto* wbz = log.find("omega_B_z");
  const bool have_twist = vbx && vby && vbz && wbx && wby && wbz;
  const auto* cmd_vx = log.find("cmd_vx");
  const auto* cmd_vy = log.find("cmd_vy");
  const auto* cmd_wz = log.find("cmd_yaw_rate");
  const std::vector<std::string> passthrough = {
      "torso_height", "right_contact", "left_contact",    "right_fx",   "right_fy",
      "right_fz",     "left_fx",       "left_fy",         "left_fz",    "right_cop_x",
      "right_cop_y",  "right_cop_z",   "left_cop_x",      "left_cop_y", "left_cop_z",
      "dist_fx",      "dist_fy",       "dist_fz",         "dist_tx",    "dist_ty",
      "dist_tz",      "max_depth",     "saturation_total"};

  for (std::size_t k = 0; k < rows.size(); ++k) {
    const std::size_t r = rows[k];
    for (int i = 0; i < 7 + model.numJoints(); ++i) {
      const double x = (*qcols[static_cast<std::size_t>(i)])[r];
      if (!std::isfinite(x))
        throw InputError(run.plant_csv + ":" + std::to_string(r + 2) + ": column '" +
                         (i < 7 ? std::string(base_cols[i]) : "q_" + model.jointNames()[i - 7]) +
                         "' is not finite");
      q(i) = x;
    }
    const double qn = q.segment<4>(3).norm();
    if (std::abs(qn - 1.0) > 1e-3)
      throw InputError(run.plant_csv + ":" + std::to_string(r + 2) + ": base quaternion has norm " +
                       std::to_string(qn) + ", expected 1");
    q.segment<4>(3) /= qn;
    model::forwardKinematics(model, data, q);
    t_frames.push_back(r6(time[r]));
    row_index.push_back(r);
    for (int b = 0; b < nb; ++b) {
      const model::Placement& X = data.body_placements[static_cast<std::size_t>(b)];
      const json p = vec(X.translation);
      const json o = quatWxyz(X.rotation);
      for (int i = 0; i < 3; ++i) poses.push_back(p[i]);
      for (int i = 0; i < 4; ++i) poses.push_back(o[i]);
    }
    const Eigen::Vector3d p_com = model::centerOfMass(model, data, q);
    for (int i = 0; i < 3; ++i) com.push_back(r6(p_com(i)));
    const Eigen::Vector3d p_push =
        push_at_whole_body_com ? p_com : data.body_placements[0].act(model.body(0).com);
    for (int i = 0; i < 3; ++i) push_point.push_back(r6(p_push(i)));

    // torso attitude and velocities in the heading frame
    const Eigen::Matrix3d R = data.body_placements[0].rotation;
    const Eigen::Vector3d rpy = math::rotationToRpy(R);
    put("roll", rpy.x(), true);
    put("pitch", rpy.y(), true);
    put("yaw", rpy.z(), true);
    if (have_twist) {
      const Eigen::Vector3d v_W = R * Eigen::Vector3d((*vbx)[r], (*vby)[r], (*vbz)[r]);
      const Eigen::Vector3d w_W = R * Eigen::Vector3d((*wbx)[r], (*wby)[r], (*wbz)[r]);
      const double c = std::cos(rpy.z()), s = std::sin(rpy.z());
      put("v_forward", c * v_W.x() + s * v_W.y(), true);
      put("v_lateral", -s * v_W.x() + c * v_W.y(), true);
      put("v_z", v_W.z(), true);
      put("yaw_rate", w_W.z(), true);
    }
    if (cmd_vx && cmd_vy && cmd_wz) {
      put("cmd_vx", (*cmd_vx)[r], true);
      put("cmd_vy", (*cmd_vy)[r], true);
      put("cmd_yaw_rate", (*cmd_wz)[r], true);
    } else if (scenario) {
      plant::VelocityCommandPoint cmd;
      for (const plant::VelocityCommandPoint& p : scenario->velocity_commands) {
        if (p.time > time[r]) break;
        cmd = p;
      }
      put("cmd_vx", cmd.vx, true);
      put("cmd_vy", cmd.vy, true);
      put("cmd_yaw_rate", cmd.yaw_rate, true);
    }
    for (const std::string& name : passthrough)
      if (const auto* c = log.find(name))
        put(name, (*c)[r], name == "max_depth" || name.find("cop") != std::string::npos);
    if (!log.has("torso_height") && terrain)
      put("torso_height", q(2) - terrain->height(q(0), q(1)), true);
  }
  json signals = json::object();
  for (auto& [name, values] : sig) signals[name] = std::move(values);

  // actual footholds: one per stance phase, the force-weighted mean CoP over the stance
  json actual = json::array();
  for (int f = 0; f < model::kNumFeet; ++f) {
    const std::string side = f == 0 ? "right" : "left";
    const auto* contact = log.find(side + "_contact");
    const auto* fz = log.find(side + "_fz");
    const auto* cx = log.find(side + "_cop_x");
    const auto* cy = log.find(side + "_cop_y");
    const auto* cz = log.find(side + "_cop_z");
    if (!contact || !fz || !cx || !cy || !cz) continue;
    for (const Stance& s : stancePhases(*contact)) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      double w = 0.0;
      for (std::size_t i = s.on; i <= s.off; ++i)
        if (std::isfinite((*fz)[i]) && (*fz)[i] > 0.0) {
          sum += (*fz)[i] * Eigen::Vector3d((*cx)[i], (*cy)[i], (*cz)[i]);
          w += (*fz)[i];
        }
      if (w <= 0.0) continue;
      const Eigen::Vector3d p = sum / w;
      actual.push_back({{"foot", f},
                        {"t_on", r6(time[s.on])},
                        {"t_off", r6(time[s.off])},
                        {"position", vec(p)}});
    }
  }
  if (actual.empty())
    warnings.push_back("no actual footholds: the log has no <side>_contact/_fz/_cop_* columns");

  // planned footholds (optional file)
  json planned = nullptr;
  if (run.footsteps_planned) {
    const CsvTable t = CsvTable::read(*run.footsteps_planned);
    const auto& pt = t.col("time");
    const auto& pf = t.col("foot");
    const auto& px = t.col("x");
    const auto& py = t.col("y");
    const auto* pz = t.find("z");
    const auto* ptd = t.find("touchdown_time");
    const auto* pyaw = t.find("yaw");
    planned = json::array();
    for (std::size_t i = 0; i < t.rows(); ++i) {
      if (pf[i] != 0.0 && pf[i] != 1.0)
        throw InputError(t.path() + ":" + std::to_string(i + 2) + ": column 'foot' = " +
                         std::to_string(pf[i]) + ": expected 0 (right) or 1 (left)");
      double z = pz ? (*pz)[i] : std::nan("");
      if (!std::isfinite(z)) z = terrain ? terrain->height(px[i], py[i]) : 0.0;
      json e = {{"time", r6(pt[i])},
                {"foot", static_cast<int>(pf[i])},
                {"position", vec(Eigen::Vector3d(px[i], py[i], z))}};
      if (ptd) e["touchdown_time"] = num((*ptd)[i], true);
      if (pyaw) e["yaw"] = num((*pyaw)[i], true);
      planned.push_back(e);
    }
  } else if (run.plant_touchdowns) {
    // the plant's touchdown record: the foothold each step was planned for, at its lift-off
    const CsvTable t = CsvTable::read(*run.plant_touchdowns, {"kind"});
    const auto& pf = t.col("foot");
    const auto& lift = t.col("liftoff_time");
    const auto& planned_time = t.col("planned_time");
    const auto& px = t.col("planned_x");
    const auto& py = t.col("planned_y");
    const auto& pz = t.col("planned_z");
    planned = json::array();
    for (std::size_t i = 0; i < t.rows(); ++i) {
      if (!std::isfinite(px[i]) || !std::isfinite(py[i])) continue;  // a step with no plan
      double z = pz[i];
      if (!std::isfinite(z)) z = terrain ? terrain->height(px[i], py[i]) : 0.0;
      planned.push_back({{"time", r6(lift[i])},
                         {"foot", static_cast<int>(pf[i])},
                         {"position", vec(Eigen::Vector3d(px[i], py[i], z))},
                         {"touchdown_time", num(planned_time[i], true)}});
    }
  }

  // solver times (optional file, long format: one row per solve)
  json solver = nullptr;
  if (run.solver_times) {
    const CsvTable t = CsvTable::read(*run.solver_times, {"service"});
    const auto& st = t.col("time");
    const auto& svc = t.text("service");
    const auto& su = t.col("solve_us");
    const auto* tu = t.find("total_us");
    const auto* du = t.find("deadline_us");
    solver = json::object();
    for (std::size_t i = 0; i < t.rows(); ++i) {
      json& s = solver[svc[i].empty() ? "unnamed" : svc[i]];
      s["t"].push_back(r6(st[i]));
      s["solve_us"].push_back(num(su[i]));
      if (tu) s["total_us"].push_back(num((*tu)[i]));
      if (du && std::isfinite((*du)[i])) s["deadline_us"] = (*du)[i];
    }
  } else if (run.plant_plans) {
    // the plans the plant saw, each with its planner's solve and total time
    const CsvTable t = CsvTable::read(*run.plant_plans, {"source", "status"});
    const auto& st = t.col("time");
    const auto& src = t.text("source");
    const auto& su = t.col("solve_time_us");
    const auto& tu = t.col("total_time_us");
    solver = json::object();
    for (std::size_t i = 0; i < t.rows(); ++i) {
      json& s = solver[src[i].empty() ? "unnamed" : src[i]];
      s["t"].push_back(r6(st[i]));
      s["solve_us"].push_back(num(su[i]));
      s["total_us"].push_back(num(tu[i]));
    }
  }

  // deadline misses: the summary's totals, and events when a service logs them
  json misses = {{"totals", nullptr}, {"events", nullptr}};
  json summary = nullptr;
  if (run.summary) {
    summary = readJsonFile(*run.summary);
    if (summary.contains("deadline_misses")) misses["totals"] = summary["deadline_misses"];
  }
  if (run.deadline_misses) {
    const CsvTable t = CsvTable::read(*run.deadline_misses, {"source"});
    misses["events"] = json::array();
    for (std::size_t i = 0; i < t.rows(); ++i)
      misses["events"].push_back({{"time", r6(t.col("time")[i])}, {"source", t.text("source")[i]}});
  }

  // pushes: windows where the logged disturbance is non-zero (full rate)
  json pushes = json::array();
  {
    const char* dc[6] = {"dist_fx", "dist_fy", "dist_fz", "dist_tx", "dist_ty", "dist_tz"};
    std::vector<const std::vector<double>*> d;
    for (const char* c : dc) d.push_back(log.find(c));
    if (std::all_of(d.begin(), d.end(), [](auto* p) { return p != nullptr; })) {
      bool in_push = false;
      std::size_t on = 0;
      auto active = [&](std::size_t i) {
        for (auto* c : d)
          if (std::isfinite((*c)[i]) && (*c)[i] != 0.0) return true;
        return false;
      };
      for (std::size_t i = 0; i <= log.rows(); ++i) {
        const bool a = i < log.rows() && active(i);
        if (a && !in_push) on = i;
        if (!a && in_push) {
          json w = json::array();
          for (auto* c : d) w.push_back(r3((*c)[on]));
          pushes.push_back({{"start", r6(time[on])},
                            {"end", r6(time[i - 1])},
                            {"force", {w[0], w[1], w[2]}},
                            {"torque", {w[3], w[4], w[5]}}});
        }
        in_push = a;
      }
    }
  }

  // terrain, sampled from the scenario's analytic height
  json terrain_json = {{"type", scenario ? plant::toString(scenario->terrain.type) : "unknown"}};
  if (terrain && !terrain->isFlat()) {
    const plant::TerrainSpec& s = terrain->spec();
    const double step =
        std::max({settings.terrain_step, (s.x_max - s.x_min) / 400.0, (s.y_max - s.y_min) / 400.0});
    const int nx = static_cast<int>(std::floor((s.x_max - s.x_min) / step)) + 1;
    const int ny = static_cast<int>(std::floor((s.y_max - s.y_min) / step)) + 1;
    json z = json::array();
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < nx; ++ix)
        z.push_back(r6(terrain->height(s.x_min + ix * step, s.y_min + iy * step)));
    terrain_json["grid"] = {{"x0", s.x_min}, {"y0", s.y_min}, {"step", step},
                            {"nx", nx},      {"ny", ny},      {"z", z}};
    terrain_json["max_slope_deg"] = terrain->maxSlope() * 180.0 / M_PI;
  }

  json out;
  out["format"] = "stride-view/1";
  out["run"] = {
      {"dir", run.dir},
      {"name", fs::path(run.plant_csv).stem().string()},
      {"csv", run.plant_csv},
      {"csv_rows", log.rows()},
      {"scenario", run.scenario ? json(*run.scenario) : json(nullptr)},
      {"summary_file", run.summary ? json(*run.summary) : json(nullptr)},
      {"footsteps_planned_file", run.footsteps_planned  ? json(*run.footsteps_planned)
                                 : run.plant_touchdowns ? json(*run.plant_touchdowns)
                                                        : json(nullptr)},
      {"solver_times_file", run.solver_times  ? json(*run.solver_times)
                            : run.plant_plans ? json(*run.plant_plans)
                                              : json(nullptr)},
      {"deadline_misses_file", run.deadline_misses ? json(*run.deadline_misses) : json(nullptr)},
      {"warnings", warnings}};
  out["summary"] = summary;
  out["model"] = exportGeometry(model, foot_radius);
  out["terrain"] = terrain_json;
  out["frames"] = {{"count", rows.size()},    {"rate_hz", settings.frame_rate_hz},
                   {"t", t_frames},           {"csv_row", row_index},
                   {"body_pose", poses},      {"com", com},
                   {"push_point", push_point}};
  out["signals"] = signals;
  out["footsteps"] = {{"actual", actual}, {"planned", planned}};
  out["pushes"] = pushes;
  out["solver"] = solver;
  out["deadline_misses"] = misses;
  return out;
}

}  // namespace stride::viewer
