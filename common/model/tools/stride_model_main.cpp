// stride-model: inspect stride's robot model and evaluate its dynamics at a state.
//
//   stride-model [--model FILE] [summary] [--json]     joints, limits, bodies, frames, total mass
//   stride-model [--model FILE] eval JSON|-            frame placements, H, bias, CoM, A_G as JSON
//
// The input and output formats are documented in docs/model.md. Exit status: 0 on success, 1 for a
// model file error, 2 for a usage or input error.
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "stride/model/model.hpp"

namespace {

using nlohmann::json;
using namespace stride::model;

constexpr const char* kUsage =
    "usage: stride-model [--model FILE] [summary] [--json]\n"
    "       stride-model [--model FILE] eval JSON|-\n"
    "  summary  joints in order with limits, bodies, frames, feet, total mass (default)\n"
    "  eval     evaluate at a state given as JSON on the command line, or on stdin with '-':\n"
    "           {\"q\": [25 numbers] | \"nominal\" | \"neutral\", \"v\": [24 numbers],\n"
    "            \"joints\": {\"right_knee\": 0.9, ...}, \"frames\": [\"right_foot\", ...]}\n"
    "  --model  the URDF (default: $STRIDE_MODEL, else stride's mit_humanoid.urdf)\n"
    "See docs/model.md for the output format.\n";

// an input error: message to stderr, exit status 2
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

json vectorToJson(const Eigen::Ref<const Eigen::VectorXd>& v) {
  json out = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

json matrixToJson(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  json out = json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) out.push_back(vectorToJson(m.row(r).transpose()));
  return out;
}

Eigen::VectorXd readVector(const json& j, const char* name, int expected) {
  if (!j.is_array()) throw InputError(std::string("\"") + name + "\" must be an array of numbers");
  if (static_cast<int>(j.size()) != expected) {
    throw InputError(std::string("\"") + name + "\" has " + std::to_string(j.size()) +
                     " entries, expected " + std::to_string(expected));
  }
  Eigen::VectorXd v(expected);
  for (int i = 0; i < expected; ++i) {
    const json& x = j[static_cast<std::size_t>(i)];
    if (!x.is_number()) {
      throw InputError(std::string("\"") + name + "\"[" + std::to_string(i) + "] = " + x.dump() +
                       " is not a number");
    }
    v[i] = x.get<double>();
    if (!std::isfinite(v[i])) {
      throw InputError(std::string("\"") + name + "\"[" + std::to_string(i) + "] is not finite");
    }
  }
  return v;
}

const char* jointTypeName(JointType t) {
  switch (t) {
    case JointType::kFreeFlyer:
      return "free_flyer";
    case JointType::kRevolute:
      return "revolute";
    case JointType::kPrismatic:
      return "prismatic";
  }
  return "?";
}

// One top-level key per line, each value compact (a matrix row stays readable in a terminal, and
// the whole stays valid JSON for jq or a script).
std::string dumpReadable(const json& j) {
  if (!j.is_object()) return j.dump();
  std::string out = "{\n";
  bool first = true;
  for (const auto& [key, value] : j.items()) {
    if (!first) out += ",\n";
    first = false;
    out += "  " + json(key).dump() + ": ";
    if (value.is_object()) {
      out += "{\n";
      bool first_inner = true;
      for (const auto& [inner_key, inner_value] : value.items()) {
        if (!first_inner) out += ",\n";
        first_inner = false;
        out += "    " + json(inner_key).dump() + ": " + inner_value.dump();
      }
      out += "\n  }";
    } else {
      out += value.dump();
    }
  }
  return out + "\n}";
}

json placementToJson(const Placement& X) {
  const Eigen::Quaterniond quat(X.rotation);
  return {{"position", vectorToJson(X.translation)},
          {"rotation", matrixToJson(X.rotation)},
          {"quaternion_wxyz", {quat.w(), quat.x(), quat.y(), quat.z()}}};
}

json summaryJson(const RobotModel& model) {
  json out;
  out["model"] = model.sourcePath();
  out["robot"] = model.robotName();
  out["nq"] = model.nq();
  out["nv"] = model.nv();
  out["total_mass"] = model.totalMass();
  json joints = json::array();
  for (int j = 0; j < model.numJoints(); ++j) {
    const Body& body = model.body(model.jointBody(j));
    joints.push_back({{"index", j},
                      {"name", model.jointNames()[static_cast<std::size_t>(j)]},
                      {"q_index", body.idx_q},
                      {"v_index", body.idx_v},
                      {"type", jointTypeName(body.joint_type)},
                      {"axis", vectorToJson(body.joint_axis)},
                      {"lower", model.jointLowerLimits()[j]},
                      {"upper", model.jointUpperLimits()[j]},
                      {"effort", model.jointEffortLimits()[j]},
                      {"velocity", model.jointVelocityLimits()[j]}});
  }
  out["joints"] = joints;
  json bodies = json::array();
  for (int i = 0; i < model.numBodies(); ++i) {
    const Body& b = model.body(i);
    bodies.push_back({{"name", b.name},
                      {"parent", b.parent >= 0 ? json(model.body(b.parent).name) : json(nullptr)},
                      {"joint", b.joint_name},
                      {"mass", b.mass},
                      {"com", vectorToJson(b.com)},
                      {"inertia", matrixToJson(b.inertia)},
                      {"merged_links", b.merged_links},
                      {"collision_shapes", b.collisions.size()}});
  }
  out["bodies"] = bodies;
  json frames = json::array();
  for (const Frame& f : model.frames()) {
    frames.push_back({{"name", f.name},
                      {"body", model.body(f.body).name},
                      {"position_in_body", vectorToJson(f.X_BF.translation)}});
  }
  out["frames"] = frames;
  json feet = json::array();
  for (int f = 0; f < kNumFeet; ++f) {
    const FootFrames& ff = model.foot(f);
    feet.push_back({{"foot", f == 0 ? "right" : "left"},
                    {"sole", model.frame(ff.sole).name},
                    {"toe", model.frame(ff.toe).name},
                    {"heel", model.frame(ff.heel).name},
                    {"l_toe", ff.l_toe},
                    {"l_heel", ff.l_heel}});
  }
  out["feet"] = feet;
  out["nominal_q"] = vectorToJson(model.nominalConfiguration());
  return out;
}

void printSummaryText(const RobotModel& model, std::ostream& os) {
  os << "model: " << model.sourcePath() << "\n"
     << "robot: " << model.robotName() << "   nq = " << model.nq() << "   nv = " << model.nv()
     << "   total mass = " << std::setprecision(6) << model.totalMass() << " kg\n\n";
  os << "q = [p_WB (0..2), quat w x y z (3..6), joints (7..)]; v = [v_B (0..2), w_B (3..5), "
        "joints (6..)]\n\n";
  os << "joints (in q/v order):\n";
  os << "   #  name                    q   v   lower    upper    effort  velocity\n";
  for (int j = 0; j < model.numJoints(); ++j) {
    const Body& body = model.body(model.jointBody(j));
    char line[160];
    std::snprintf(line, sizeof line, "  %2d  %-22s %2d  %2d  %7.3f  %7.3f  %7.1f  %7.1f\n", j,
                  model.jointNames()[static_cast<std::size_t>(j)].c_str(), body.idx_q, body.idx_v,
                  model.jointLowerLimits()[j], model.jointUpperLimits()[j],
                  model.jointEffortLimits()[j], model.jointVelocityLimits()[j]);
    os << line;
  }
  os << "\nbodies:\n";
  for (int i = 0; i < model.numBodies(); ++i) {
    const Body& b = model.body(i);
    char line[200];
    std::snprintf(line, sizeof line, "  %2d  %-18s parent %-18s mass %8.5f kg\n", i, b.name.c_str(),
                  b.parent >= 0 ? model.body(b.parent).name.c_str() : "(world, free)", b.mass);
    os << line;
  }
  os << "\nframes:\n";
  for (const Frame& f : model.frames()) {
    char line[200];
    std::snprintf(line, sizeof line, "  %-18s on %-18s at (%7.4f, %7.4f, %7.4f)\n", f.name.c_str(),
                  model.body(f.body).name.c_str(), f.X_BF.translation.x(), f.X_BF.translation.y(),
                  f.X_BF.translation.z());
    os << line;
  }
  os << "\nfeet (line contacts):\n";
  for (int f = 0; f < kNumFeet; ++f) {
    const FootFrames& ff = model.foot(f);
    os << "  " << (f == 0 ? "0 right" : "1 left ") << "  sole " << model.frame(ff.sole).name
       << "  l_toe " << ff.l_toe << " m  l_heel " << ff.l_heel << " m\n";
  }
  os << "\nnominal q: " << model.nominalConfiguration().transpose() << "\n";
}

json evaluate(const RobotModel& model, const json& input) {
  if (!input.is_object()) throw InputError("the input must be a JSON object");
  for (const auto& [key, value] : input.items()) {
    (void)value;
    if (key != "q" && key != "v" && key != "joints" && key != "frames") {
      throw InputError("unknown key \"" + key + "\" (expected q, v, joints, frames)");
    }
  }
  Eigen::VectorXd q = model.nominalConfiguration();
  if (input.contains("q")) {
    const json& jq = input["q"];
    if (jq.is_string()) {
      const std::string name = jq.get<std::string>();
      if (name == "nominal") {
        q = model.nominalConfiguration();
      } else if (name == "neutral") {
        q = model.neutralConfiguration();
      } else {
        throw InputError("\"q\": \"" + name + "\" is not \"nominal\", \"neutral\" or an array");
      }
    } else {
      q = readVector(jq, "q", model.nq());
    }
  }
  if (input.contains("joints")) {
    const json& joints = input["joints"];
    if (!joints.is_object()) throw InputError("\"joints\" must be an object {name: position}");
    for (const auto& [name, value] : joints.items()) {
      const auto j = model.findJoint(name);
      if (!j) throw InputError("\"joints\": no joint named \"" + name + "\"");
      if (!value.is_number()) throw InputError("\"joints\".\"" + name + "\" is not a number");
      q[7 + *j] = value.get<double>();
    }
  }
  const double quat_norm = q.segment<4>(3).norm();
  if (std::abs(quat_norm - 1.0) > 1e-3) {
    std::ostringstream os;
    os << "\"q\"[3..6], the base quaternion (w, x, y, z), has norm " << quat_norm
       << "; expected a unit quaternion";
    throw InputError(os.str());
  }
  normalizeConfiguration(model, q);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(model.nv());
  if (input.contains("v")) v = readVector(input["v"], "v", model.nv());
  std::vector<int> frames;
  if (input.contains("frames")) {
    if (!input["frames"].is_array()) throw InputError("\"frames\" must be an array of names");
    for (const json& name : input["frames"]) {
      if (!name.is_string()) throw InputError("\"frames\" entries must be strings");
      const auto f = model.findFrame(name.get<std::string>());
      if (!f) throw InputError("\"frames\": no frame named " + name.dump());
      frames.push_back(*f);
    }
  } else {
    for (int f = 0; f < model.numFrames(); ++f) frames.push_back(f);
  }

  RobotData data(model);
  computeAllTerms(model, data, q, v);
  computeGeneralizedGravity(model, data, q);
  compositeInertiaAboutCom(model, data, q);
  centroidalMomentumBias(model, data, q, v);

  json out;
  out["model"] = model.sourcePath();
  out["q"] = vectorToJson(q);
  out["v"] = vectorToJson(v);
  json jframes = json::object();
  Matrix6Xd J(6, model.nv());
  forwardKinematics(model, data, q, v);
  computeJointJacobians(model, data, q);
  for (int f : frames) {
    json jf = placementToJson(framePlacement(model, data, f));
    jf["velocity_world_aligned"] =
        vectorToJson(frameVelocity(model, data, f, ReferenceFrame::kWorldAligned));
    jf["jdot_v_world_aligned"] =
        vectorToJson(frameJdotQdot(model, data, f, ReferenceFrame::kWorldAligned));
    jframes[model.frame(f).name] = jf;
  }
  out["frames"] = jframes;
  out["H"] = matrixToJson(data.H);
  out["bias"] = vectorToJson(data.nle);
  out["gravity"] = vectorToJson(data.g);
  out["total_mass"] = model.totalMass();
  out["com"] = vectorToJson(data.com);
  out["com_velocity"] = vectorToJson(data.com_velocity);
  out["A_G"] = matrixToJson(data.A_G);
  out["h_G"] = vectorToJson(data.h_G);
  out["Adot_G_v"] = vectorToJson(data.dA_G_v);
  out["composite_inertia_about_com"] = matrixToJson(data.I_com);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string model_path;
  std::string command = "summary";
  std::string eval_arg;
  bool as_json = false;
  bool have_command = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::cout << kUsage;
      return 0;
    } else if (arg == "--model") {
      if (i + 1 >= argc) {
        std::cerr << "stride-model: --model needs a file\n" << kUsage;
        return 2;
      }
      model_path = argv[++i];
    } else if (arg == "--json") {
      as_json = true;
    } else if (!have_command && (arg == "summary" || arg == "eval")) {
      command = arg;
      have_command = true;
      if (arg == "eval") {
        if (i + 1 >= argc) {
          std::cerr << "stride-model: eval needs a JSON argument or '-' for stdin\n" << kUsage;
          return 2;
        }
        eval_arg = argv[++i];
      }
    } else {
      std::cerr << "stride-model: unknown argument \"" << arg << "\"\n" << kUsage;
      return 2;
    }
  }
  if (model_path.empty()) model_path = defaultModelPath();

  RobotModel model;
  try {
    model = loadRobotModel(model_path);
  } catch (const ModelError& e) {
    std::cerr << "stride-model: " << e.what() << "\n";
    return 1;
  }

  if (command == "summary") {
    if (as_json) {
      std::cout << summaryJson(model).dump(2) << "\n";
    } else {
      printSummaryText(model, std::cout);
    }
    return 0;
  }

  const std::string source = eval_arg == "-" ? "stdin" : "the command line";
  try {
    std::string text;
    if (eval_arg == "-") {
      text.assign(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
    } else {
      text = eval_arg;
    }
    json input;
    try {
      input = json::parse(text);
    } catch (const json::parse_error& e) {
      throw InputError(std::string("invalid JSON: ") + e.what());
    }
    std::cout << dumpReadable(evaluate(model, input)) << "\n";
  } catch (const InputError& e) {
    std::cerr << "stride-model: eval input from " << source << ": " << e.what() << "\n";
    return 2;
  }
  return 0;
}
