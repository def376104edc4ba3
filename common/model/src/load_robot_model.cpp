// Loading and validating a URDF into a RobotModel.
//
// Two passes over the file: our own TinyXML pass checks what urdfdom would silently drop or
// report without context (numbers with stray characters, joints that name a missing link, the
// file order of the joints, stride's nominal posture), then urdfdom builds the tree we convert.
#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "stride/model/algorithms.hpp"
#include "stride/model/robot_data.hpp"
#include "stride/model/robot_model.hpp"

#ifndef STRIDE_MODEL_SOURCE_PATH
#error "STRIDE_MODEL_SOURCE_PATH must be defined by the build"
#endif

namespace stride::model {

namespace {

// ---------------------------------------------------------------------------------------------
// strict number parsing (urdfdom 3.0 rejects "0.001502 ", we say so with the element's name)

bool parseStrictDouble(std::string_view text, double& out) {
  if (text.empty()) return false;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (*begin == '+') ++begin;  // "+1" is a number too
  const auto result = std::from_chars(begin, end, out);
  return result.ec == std::errc() && result.ptr == end && std::isfinite(out);
}

std::vector<std::string_view> splitWhitespace(std::string_view text) {
  std::vector<std::string_view> parts;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    std::size_t j = i;
    while (j < text.size() && !std::isspace(static_cast<unsigned char>(text[j]))) ++j;
    if (j > i) parts.push_back(text.substr(i, j - i));
    i = j;
  }
  return parts;
}

std::string quoted(std::string_view s) { return "\"" + std::string(s) + "\""; }

class XmlChecker {
 public:
  explicit XmlChecker(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw ModelError(source_ + ": " + where + ": " + what);
  }

  // a scalar attribute that must be a number without surrounding spaces
  void checkScalar(const TiXmlElement* e, const char* attr, const std::string& where,
                   bool required) const {
    const char* value = e->Attribute(attr);
    if (value == nullptr) {
      if (required) fail(where, std::string("missing attribute '") + attr + "'");
      return;
    }
    double parsed = 0.0;
    if (!parseStrictDouble(value, parsed)) {
      fail(where, std::string("attribute ") + attr + "=" + quoted(value) +
                      " is not a valid number (no spaces or other characters allowed)");
    }
  }

  // a vector attribute of `n` numbers separated by whitespace
  void checkVector(const TiXmlElement* e, const char* attr, int n, const std::string& where) const {
    const char* value = e->Attribute(attr);
    if (value == nullptr) return;  // urdfdom defaults missing xyz/rpy to zero
    const auto parts = splitWhitespace(value);
    double parsed = 0.0;
    bool ok = static_cast<int>(parts.size()) == n;
    for (const auto part : parts) ok = ok && parseStrictDouble(part, parsed);
    if (!ok) {
      fail(where, std::string("attribute ") + attr + "=" + quoted(value) + " is not " +
                      std::to_string(n) + " valid numbers");
    }
  }

  void checkOrigin(const TiXmlElement* parent, const std::string& where) const {
    for (const TiXmlElement* o = parent->FirstChildElement("origin"); o != nullptr;
         o = o->NextSiblingElement("origin")) {
      checkVector(o, "xyz", 3, where + " <origin>");
      checkVector(o, "rpy", 3, where + " <origin>");
    }
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

struct XmlFacts {
  std::vector<std::string> link_order;   // <link> names in file order
  std::vector<std::string> joint_order;  // <joint> names in file order (all types)
  std::vector<std::pair<std::string, std::string>> nominal;  // (joint, position text)
};

// Pass 1: well-formedness, numbers, references between joints and links, file order.
XmlFacts checkXml(const std::string& text, const XmlChecker& check) {
  TiXmlDocument doc;
  doc.Parse(text.c_str());
  if (doc.Error()) {
    check.fail(
        "line " + std::to_string(doc.ErrorRow()) + ", column " + std::to_string(doc.ErrorCol()),
        std::string("malformed XML: ") + doc.ErrorDesc());
  }
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) check.fail("document", "no <robot> element");

  XmlFacts facts;
  std::set<std::string> link_names;
  for (const TiXmlElement* link = robot->FirstChildElement("link"); link != nullptr;
       link = link->NextSiblingElement("link")) {
    const char* name = link->Attribute("name");
    if (name == nullptr || *name == '\0') check.fail("<link>", "missing attribute 'name'");
    const std::string where = std::string("link ") + quoted(name);
    if (!link_names.insert(name).second) check.fail(where, "duplicate link name");
    facts.link_order.emplace_back(name);
    if (const TiXmlElement* inertial = link->FirstChildElement("inertial")) {
      check.checkOrigin(inertial, where + " <inertial>");
      const TiXmlElement* mass = inertial->FirstChildElement("mass");
      if (mass == nullptr) check.fail(where + " <inertial>", "missing <mass>");
      check.checkScalar(mass, "value", where + " <inertial><mass>", true);
      const TiXmlElement* inertia = inertial->FirstChildElement("inertia");
      if (inertia == nullptr) check.fail(where + " <inertial>", "missing <inertia>");
      for (const char* attr : {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"}) {
        check.checkScalar(inertia, attr, where + " <inertial><inertia>", true);
      }
    }
    for (const TiXmlElement* col = link->FirstChildElement("collision"); col != nullptr;
         col = col->NextSiblingElement("collision")) {
      check.checkOrigin(col, where + " <collision>");
      if (const TiXmlElement* geom = col->FirstChildElement("geometry")) {
        if (const TiXmlElement* box = geom->FirstChildElement("box")) {
          check.checkVector(box, "size", 3, where + " <collision><box>");
        }
        if (const TiXmlElement* cyl = geom->FirstChildElement("cylinder")) {
          check.checkScalar(cyl, "radius", where + " <collision><cylinder>", true);
          check.checkScalar(cyl, "length", where + " <collision><cylinder>", true);
        }
        if (const TiXmlElement* sphere = geom->FirstChildElement("sphere")) {
          check.checkScalar(sphere, "radius", where + " <collision><sphere>", true);
        }
      }
    }
  }

  for (const TiXmlElement* joint = robot->FirstChildElement("joint"); joint != nullptr;
       joint = joint->NextSiblingElement("joint")) {
    const char* name = joint->Attribute("name");
    if (name == nullptr || *name == '\0') check.fail("<joint>", "missing attribute 'name'");
    const std::string where = std::string("joint ") + quoted(name);
    facts.joint_order.emplace_back(name);
    check.checkOrigin(joint, where);
    for (const char* role : {"parent", "child"}) {
      const TiXmlElement* e = joint->FirstChildElement(role);
      const char* link = e != nullptr ? e->Attribute("link") : nullptr;
      if (link == nullptr) check.fail(where, std::string("missing <") + role + " link=...>");
      if (link_names.count(link) == 0) {
        check.fail(where + " <" + role + " link=" + quoted(link) + ">", "no such link in the file");
      }
    }
    if (const TiXmlElement* axis = joint->FirstChildElement("axis")) {
      check.checkVector(axis, "xyz", 3, where + " <axis>");
    }
    if (const TiXmlElement* limit = joint->FirstChildElement("limit")) {
      for (const char* attr : {"lower", "upper", "effort", "velocity"}) {
        check.checkScalar(limit, attr, where + " <limit>", false);
      }
    }
  }

  if (const TiXmlElement* posture = robot->FirstChildElement("stride_nominal_posture")) {
    for (const TiXmlElement* j = posture->FirstChildElement("joint"); j != nullptr;
         j = j->NextSiblingElement("joint")) {
      const char* name = j->Attribute("name");
      if (name == nullptr) check.fail("<stride_nominal_posture><joint>", "missing 'name'");
      const std::string where =
          std::string("<stride_nominal_posture><joint name=") + quoted(name) + ">";
      check.checkScalar(j, "position", where, true);
      facts.nominal.emplace_back(name, j->Attribute("position"));
    }
  }
  return facts;
}

// urdfdom reports through console_bridge; we collect its messages for our exception text.
class CaptureOutput : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!messages.empty()) messages += "; ";
      messages += text;
    }
  }
  std::string messages;
};

Placement toPlacement(const urdf::Pose& pose) {
  double x = 0, y = 0, z = 0, w = 1;
  pose.rotation.getQuaternion(x, y, z, w);
  Placement X;
  X.rotation = Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  X.translation = Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

std::string formatNumber(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

}  // namespace

class RobotModelBuilder {
 public:
  static RobotModel build(const std::string& text, const std::string& source);
};

RobotModel RobotModelBuilder::build(const std::string& text, const std::string& source) {
  const XmlChecker check(source);
  const XmlFacts facts = checkXml(text, check);

  // pass 2: urdfdom
  CaptureOutput capture;
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr urdf_model;
  try {
    urdf_model = urdf::parseURDF(text);
  } catch (const std::exception& e) {
    console_bridge::restorePreviousOutputHandler();
    check.fail("urdfdom", e.what());
  }
  console_bridge::restorePreviousOutputHandler();
  if (!urdf_model) {
    check.fail("urdfdom", "rejected the file" +
                              (capture.messages.empty() ? std::string() : ": " + capture.messages));
  }
  const urdf::LinkConstSharedPtr root = urdf_model->getRoot();
  if (!root) check.fail("urdfdom", "no root link");

  RobotModel model;
  model.robot_name_ = urdf_model->getName();
  model.source_path_ = source;

  // where each link lives: its moving body and its placement in that body
  struct LinkPlace {
    int body{-1};
    Placement X_BL;
  };
  std::map<std::string, LinkPlace> place;

  auto jointOf = [&](const std::string& link_name) -> urdf::JointConstSharedPtr {
    const auto link = urdf_model->getLink(link_name);
    return link ? link->parent_joint : nullptr;
  };

  // actuated joints in file order
  std::vector<urdf::JointConstSharedPtr> actuated;
  for (const auto& name : facts.joint_order) {
    const auto joint = urdf_model->getJoint(name);
    if (!joint) check.fail("joint " + quoted(name), "urdfdom did not keep this joint");
    const std::string where = "joint " + quoted(name);
    switch (joint->type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
      case urdf::Joint::PRISMATIC:
        actuated.push_back(joint);
        break;
      case urdf::Joint::FIXED:
        break;
      default:
        check.fail(where,
                   "joint type not supported (use revolute, continuous, prismatic or "
                   "fixed; the floating base is implicit)");
    }
  }
  std::map<std::string, int> joint_index_of;
  for (std::size_t j = 0; j < actuated.size(); ++j) {
    joint_index_of[actuated[j]->name] = static_cast<int>(j);
  }

  // body 0: the root link, the floating base
  {
    Body base;
    base.name = root->name;
    base.joint_type = JointType::kFreeFlyer;
    model.bodies_.push_back(base);
    place[root->name] = {0, Placement::Identity()};
  }

  // resolve a link: moving links become bodies (parents first), fixed links map into their
  // moving ancestor
  std::function<const LinkPlace&(const std::string&, int)> resolve =
      [&](const std::string& link_name, int depth) -> const LinkPlace& {
    if (auto it = place.find(link_name); it != place.end()) return it->second;
    if (depth > 1000) check.fail("link " + quoted(link_name), "kinematic loop");
    const auto joint = jointOf(link_name);
    if (!joint) check.fail("link " + quoted(link_name), "not connected to the root link");
    const LinkPlace parent = resolve(joint->parent_link_name, depth + 1);
    const Placement X_PJ = parent.X_BL * toPlacement(joint->parent_to_joint_origin_transform);
    if (joint->type == urdf::Joint::FIXED) {
      place[link_name] = {parent.body, X_PJ};
      return place[link_name];
    }
    const std::string where = "joint " + quoted(joint->name);
    Body body;
    body.name = link_name;
    body.parent = parent.body;
    body.joint_type =
        joint->type == urdf::Joint::PRISMATIC ? JointType::kPrismatic : JointType::kRevolute;
    body.joint_name = joint->name;
    body.joint_index = joint_index_of.at(joint->name);
    body.idx_q = 7 + body.joint_index;
    body.idx_v = 6 + body.joint_index;
    const Vector3d axis(joint->axis.x, joint->axis.y, joint->axis.z);
    if (!(axis.norm() > 1e-9)) {
      check.fail(where + " <axis xyz=...>", "zero axis (" + formatNumber(axis.x()) + " " +
                                                formatNumber(axis.y()) + " " +
                                                formatNumber(axis.z()) + ")");
    }
    body.joint_axis = axis.normalized();
    body.X_PJ = X_PJ;
    model.bodies_.push_back(body);
    place[link_name] = {static_cast<int>(model.bodies_.size()) - 1, Placement::Identity()};
    return place[link_name];
  };

  for (const auto& joint : actuated) resolve(joint->child_link_name, 0);
  for (const auto& link_name : facts.link_order) resolve(link_name, 0);

  // joints: names, limits
  const int n_j = static_cast<int>(actuated.size());
  model.nq_ = 7 + n_j;
  model.nv_ = 6 + n_j;
  model.joint_lower_.resize(n_j);
  model.joint_upper_.resize(n_j);
  model.joint_effort_.resize(n_j);
  model.joint_velocity_.resize(n_j);
  model.joint_body_.assign(static_cast<std::size_t>(n_j), -1);
  for (int j = 0; j < n_j; ++j) {
    const auto& joint = actuated[static_cast<std::size_t>(j)];
    const std::string where = "joint " + quoted(joint->name) + " <limit>";
    model.joint_names_.push_back(joint->name);
    model.joint_body_[static_cast<std::size_t>(j)] = place.at(joint->child_link_name).body;
    const double inf = std::numeric_limits<double>::infinity();
    if (joint->type == urdf::Joint::CONTINUOUS) {
      model.joint_lower_[j] = -inf;
      model.joint_upper_[j] = inf;
    } else {
      if (!joint->limits) check.fail(where, "missing <limit>");
      model.joint_lower_[j] = joint->limits->lower;
      model.joint_upper_[j] = joint->limits->upper;
      if (!(joint->limits->lower <= joint->limits->upper)) {
        check.fail(where, "lower=" + quoted(formatNumber(joint->limits->lower)) +
                              " is above upper=" + quoted(formatNumber(joint->limits->upper)));
      }
    }
    model.joint_effort_[j] = joint->limits ? joint->limits->effort : inf;
    model.joint_velocity_[j] = joint->limits ? joint->limits->velocity : inf;
    if (!(model.joint_effort_[j] > 0.0)) {
      check.fail(where,
                 "effort=" + quoted(formatNumber(model.joint_effort_[j])) + " must be positive");
    }
    if (!(model.joint_velocity_[j] > 0.0)) {
      check.fail(where, "velocity=" + quoted(formatNumber(model.joint_velocity_[j])) +
                            " must be positive");
    }
  }

  // inertias: validate every link's, then lump fixed links into their bodies
  std::vector<SpatialInertia> lumped(model.bodies_.size());
  for (const auto& link_name : facts.link_order) {
    const auto link = urdf_model->getLink(link_name);
    const LinkPlace& lp = place.at(link_name);
    Body& body = model.bodies_[static_cast<std::size_t>(lp.body)];
    if (lp.body >= 0 && link_name != body.name) body.merged_links.push_back(link_name);
    const std::string where = "link " + quoted(link_name) + " <inertial>";
    if (!link->inertial) {
      if (link_name == body.name) {
        check.fail("link " + quoted(link_name),
                   "a moving link needs an <inertial> element (mass and inertia)");
      }
      continue;  // a massless fixed link: a pure frame
    }
    const urdf::Inertial& in = *link->inertial;
    if (!(in.mass > 0.0)) {
      check.fail(where + "<mass value=" + quoted(formatNumber(in.mass)) + ">",
                 "mass must be positive");
    }
    Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    const Eigen::SelfAdjointEigenSolver<Matrix3d> eig(I);
    const Vector3d ev = eig.eigenvalues();  // ascending
    const std::string inertia_text =
        "<inertia ixx=" + quoted(formatNumber(in.ixx)) + " ixy=" + quoted(formatNumber(in.ixy)) +
        " ixz=" + quoted(formatNumber(in.ixz)) + " iyy=" + quoted(formatNumber(in.iyy)) +
        " iyz=" + quoted(formatNumber(in.iyz)) + " izz=" + quoted(formatNumber(in.izz)) + ">";
    if (!(ev(0) > 0.0)) {
      check.fail(where + inertia_text, "inertia is not positive definite (eigenvalues " +
                                           formatNumber(ev(0)) + ", " + formatNumber(ev(1)) + ", " +
                                           formatNumber(ev(2)) + ")");
    }
    // principal moments of a real body satisfy the triangle inequality
    if (ev(0) + ev(1) < ev(2) * (1.0 - 1e-9)) {
      check.fail(where + inertia_text,
                 "inertia violates the triangle inequality (principal moments " +
                     formatNumber(ev(0)) + " + " + formatNumber(ev(1)) + " < " +
                     formatNumber(ev(2)) + "): no rigid body has it");
    }
    const Placement X_LI = toPlacement(in.origin);  // inertial frame in the link
    const Placement X_BI = lp.X_BL * X_LI;
    const SpatialInertia link_inertia = SpatialInertia::FromMassComInertia(
        in.mass, X_BI.translation, X_BI.rotation * I * X_BI.rotation.transpose());
    lumped[static_cast<std::size_t>(lp.body)] += link_inertia;
  }
  model.total_mass_ = 0.0;
  for (std::size_t i = 0; i < model.bodies_.size(); ++i) {
    Body& body = model.bodies_[i];
    body.mass = lumped[i].mass;
    body.com = lumped[i].com();
    body.inertia = lumped[i].rotationalAboutCom();
    model.total_mass_ += body.mass;
  }
  model.spatial_inertia_ = lumped;

  // collision shapes
  for (const auto& link_name : facts.link_order) {
    const auto link = urdf_model->getLink(link_name);
    const LinkPlace& lp = place.at(link_name);
    for (const auto& col : link->collision_array) {
      if (!col || !col->geometry) continue;
      CollisionShape shape;
      shape.link = link_name;
      shape.X_BG = lp.X_BL * toPlacement(col->origin);
      switch (col->geometry->type) {
        case urdf::Geometry::BOX: {
          const auto& box = static_cast<const urdf::Box&>(*col->geometry);
          shape.type = CollisionShape::Type::kBox;
          shape.size = Vector3d(box.dim.x, box.dim.y, box.dim.z);
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& cyl = static_cast<const urdf::Cylinder&>(*col->geometry);
          shape.type = CollisionShape::Type::kCylinder;
          shape.size = Vector3d(cyl.radius, cyl.length, 0.0);
          break;
        }
        case urdf::Geometry::SPHERE: {
          const auto& sphere = static_cast<const urdf::Sphere&>(*col->geometry);
          shape.type = CollisionShape::Type::kSphere;
          shape.size = Vector3d(sphere.radius, 0.0, 0.0);
          break;
        }
        default:
          check.fail("link " + quoted(link_name) + " <collision>",
                     "only box, cylinder and sphere collision shapes are supported");
      }
      if (!(shape.size.maxCoeff() > 0.0) || shape.size.minCoeff() < 0.0) {
        check.fail("link " + quoted(link_name) + " <collision>", "shape size must be positive");
      }
      model.bodies_[static_cast<std::size_t>(lp.body)].collisions.push_back(shape);
    }
  }

  // frames: one per link, in file order
  for (const auto& link_name : facts.link_order) {
    const LinkPlace& lp = place.at(link_name);
    model.frames_.push_back({link_name, lp.body, lp.X_BL});
  }
  model.base_frame_ = model.frameIndex(root->name);

  // feet: "<side>_foot" (sole frame {F}), "<side>_toe", "<side>_heel" on F's x axis
  const char* sides[kNumFeet] = {"right", "left"};  // Foot::kRight = 0, Foot::kLeft = 1
  for (int f = 0; f < kNumFeet; ++f) {
    FootFrames& ff = model.feet_[static_cast<std::size_t>(f)];
    const std::string side = sides[f];
    auto need = [&](const std::string& name) {
      const auto idx = model.findFrame(name);
      if (!idx)
        check.fail("link " + quoted(name),
                   "missing: stride needs the foot frames "
                   "<side>_foot, <side>_toe and <side>_heel");
      return *idx;
    };
    ff.sole = need(side + "_foot");
    ff.toe = need(side + "_toe");
    ff.heel = need(side + "_heel");
    const Frame& sole = model.frames_[static_cast<std::size_t>(ff.sole)];
    for (int point : {ff.toe, ff.heel}) {
      const Frame& pf = model.frames_[static_cast<std::size_t>(point)];
      if (pf.body != sole.body) {
        check.fail("link " + quoted(pf.name), "must be on the same body as " + sole.name);
      }
      const Vector3d p_F = sole.X_BF.inverse().act(pf.X_BF.translation);
      if (std::abs(p_F.y()) > 1e-9 || std::abs(p_F.z()) > 1e-9) {
        check.fail("link " + quoted(pf.name),
                   "must lie on the x axis of " + sole.name + " (offset " + formatNumber(p_F.x()) +
                       " " + formatNumber(p_F.y()) + " " + formatNumber(p_F.z()) + ")");
      }
      if (point == ff.toe) ff.l_toe = p_F.x();
      if (point == ff.heel) ff.l_heel = -p_F.x();
    }
    if (!(ff.l_toe > 0.0) || !(ff.l_heel > 0.0)) {
      check.fail("link " + quoted(side + "_toe"),
                 "the toe must be ahead of (+x) and the heel behind (-x) the sole frame");
    }
  }

  // configurations
  model.q_neutral_ = Eigen::VectorXd::Zero(model.nq_);
  model.q_neutral_(3) = 1.0;  // quaternion w
  model.q_nominal_ = model.q_neutral_;
  for (const auto& [joint_name, position_text] : facts.nominal) {
    const auto j = model.findJoint(joint_name);
    if (!j) {
      check.fail("<stride_nominal_posture><joint name=" + quoted(joint_name) + ">",
                 "no such actuated joint");
    }
    double position = 0.0;
    parseStrictDouble(position_text, position);
    if (position < model.joint_lower_[*j] || position > model.joint_upper_[*j]) {
      check.fail("<stride_nominal_posture><joint name=" + quoted(joint_name) + ">",
                 "position=" + quoted(position_text) + " is outside the joint limits");
    }
    model.q_nominal_(7 + *j) = position;
  }
  {
    RobotData data(model);
    forwardKinematics(model, data, model.q_nominal_);
    double lowest = std::numeric_limits<double>::infinity();
    for (const auto& foot : model.feet_) {
      lowest = std::min(lowest, framePlacement(model, data, foot.sole).translation.z());
    }
    model.q_nominal_(2) = -lowest;
  }
  return model;
}

RobotModel loadRobotModelFromString(const std::string& urdf_text, const std::string& source_name) {
  return RobotModelBuilder::build(urdf_text, source_name);
}

RobotModel loadRobotModel(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(path + ": cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  RobotModel model = RobotModelBuilder::build(text.str(), path);
  return model;
}

std::string defaultModelPath() {
  const char* env = std::getenv("STRIDE_MODEL");
  if (env != nullptr && *env != '\0') return env;
  return STRIDE_MODEL_SOURCE_PATH;
}

// ---------------------------------------------------------------------------------------------
// name lookups

namespace {
template <typename Range, typename Key>
std::optional<int> findByName(const Range& range, std::string_view name, Key key) {
  for (std::size_t i = 0; i < range.size(); ++i) {
    if (key(range[i]) == name) return static_cast<int>(i);
  }
  return std::nullopt;
}
}  // namespace

std::optional<int> RobotModel::findBody(std::string_view name) const {
  return findByName(bodies_, name, [](const Body& b) -> const std::string& { return b.name; });
}
int RobotModel::bodyIndex(std::string_view name) const {
  if (auto i = findBody(name)) return *i;
  throw ModelError(source_path_ + ": no body named " + quoted(name));
}
std::optional<int> RobotModel::findJoint(std::string_view name) const {
  return findByName(joint_names_, name,
                    [](const std::string& s) -> const std::string& { return s; });
}
int RobotModel::jointIndex(std::string_view name) const {
  if (auto i = findJoint(name)) return *i;
  throw ModelError(source_path_ + ": no actuated joint named " + quoted(name));
}
std::optional<int> RobotModel::findFrame(std::string_view name) const {
  return findByName(frames_, name, [](const Frame& f) -> const std::string& { return f.name; });
}
int RobotModel::frameIndex(std::string_view name) const {
  if (auto i = findFrame(name)) return *i;
  throw ModelError(source_path_ + ": no frame named " + quoted(name));
}

}  // namespace stride::model
