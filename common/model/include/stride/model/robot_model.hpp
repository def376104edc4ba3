// The immutable robot description: a floating-base kinematic tree loaded from stride's URDF.
//
// Generalized coordinates (the one convention used everywhere in stride):
//   q = [p_WB (3), quaternion of R_WB as (w, x, y, z) (4), joint positions (n_j)]   nq = 7 + n_j
//   v = [v_B  linear velocity of the base origin, in base (body) axes (3),
//        ω_B  angular velocity of the base, in base (body) axes (3),
//        joint velocities (n_j)]                                                    nv = 6 + n_j
//   v̇ (the "a" of rnea) is the time derivative of v; for the base that is the derivative of the
//   body-frame twist, so the classical acceleration of the base origin is R_WB (v̇_B + ω_B × v_B).
// For the MIT Humanoid n_j = 18, nq = 25, nv = 24. Joint order is the order of the <joint> elements
// in the file (actuated joints only): right leg, left leg, right arm, left arm.
// Spatial quantities (Jacobian rows, wrenches, momentum) are ordered [linear; angular].
//
// URDF fixed joints do not create bodies: a fixed-jointed link is merged into its moving ancestor
// (its mass and inertia are lumped, its collision shapes are re-expressed in the ancestor's frame)
// and it becomes a named frame. Every body also has a frame with its own name.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "stride/model/spatial.hpp"

namespace stride::model {

/// Thrown for bad model files and bad names: the message names the file, the element and the value.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class JointType : std::uint8_t {
  kFreeFlyer,  // the floating base (6 DoF, q: 7, v: 6)
  kRevolute,   // rotation about joint_axis (URDF revolute and continuous)
  kPrismatic,  // translation along joint_axis
};

/// A collision shape attached to a body, placed in the body frame (URDF <collision>).
struct CollisionShape {
  enum class Type : std::uint8_t { kBox, kCylinder, kSphere };
  Type type{Type::kBox};
  std::string link;  // URDF link it came from (e.g. "right_toe", merged into the foot body)
  Placement X_BG;    // placement of the geometry frame G in the body frame B
  Vector3d size{Vector3d::Zero()};  // box: full extents (x, y, z); cylinder: (radius, length, 0)
                                    // along G's z axis; sphere: (radius, 0, 0)
};

/// One rigid body of the tree (a moving URDF link with its merged fixed-jointed descendants).
/// Bodies are ordered so that parent < child; body 0 is the floating base.
struct Body {
  std::string name;  // URDF link name
  int parent{-1};    // index into RobotModel::bodies(), -1 for the base
  JointType joint_type{JointType::kFreeFlyer};
  std::string joint_name;                  // URDF joint name, "" for the base
  int joint_index{-1};                     // actuated joint index 0..n_j-1, -1 for the base
  int idx_q{0};                            // first index of this joint's coordinates in q
  int idx_v{0};                            // first index of this joint's velocities in v
  Vector3d joint_axis{Vector3d::UnitZ()};  // unit axis in the body (= joint) frame
  Placement X_PJ;  // joint origin: pose of this body's frame in the parent body frame at zero joint
                   // position (URDF <joint><origin>); identity for the base
  double mass{0.0};                        // kg, including merged fixed links
  Vector3d com{Vector3d::Zero()};          // p_BCm_B: centre of mass in the body frame
  Matrix3d inertia{Matrix3d::Zero()};      // rotational inertia about the CoM, body axes
  std::vector<CollisionShape> collisions;  // in this body's frame, merged links included
  std::vector<std::string> merged_links;   // fixed-jointed links lumped into this body
};

/// A named frame rigidly attached to a body. Every body has a frame of the same name.
struct Frame {
  std::string name;
  int body{0};     // index into RobotModel::bodies()
  Placement X_BF;  // pose of the frame in its body's frame
};

/// Foot index convention: 0 = right, 1 = left.
enum class Foot : int { kRight = 0, kLeft = 1 };
inline constexpr int kNumFeet = 2;

/// A line foot (the paper's Sec. "Line-Foot Contact"): the sole frame {F} below the ankle, and
/// toe/heel points on F's x axis at +l_toe and -l_heel.
struct FootFrames {
  int sole{-1};        // frame index of "<side>_foot"
  int toe{-1};         // frame index of "<side>_toe"
  int heel{-1};        // frame index of "<side>_heel"
  double l_toe{0.0};   // l_t: distance from the origin of {F} to the toe, m
  double l_heel{0.0};  // l_h: distance from the origin of {F} to the heel, m
};

class RobotModel {
 public:
  // sizes
  int nq() const { return nq_; }
  int nv() const { return nv_; }
  int numJoints() const { return static_cast<int>(joint_names_.size()); }
  int numBodies() const { return static_cast<int>(bodies_.size()); }
  int numFrames() const { return static_cast<int>(frames_.size()); }

  const std::string& robotName() const { return robot_name_; }
  const std::string& sourcePath() const { return source_path_; }

  // body tree (what the plant builds its simulation from)
  const std::vector<Body>& bodies() const { return bodies_; }
  const Body& body(int index) const { return bodies_.at(static_cast<std::size_t>(index)); }
  /// Index of the body with this URDF link name; throws ModelError when there is none.
  int bodyIndex(std::string_view name) const;
  std::optional<int> findBody(std::string_view name) const;

  // actuated joints, in file order; limits are per joint (size n_j)
  const std::vector<std::string>& jointNames() const { return joint_names_; }
  /// Index 0..n_j-1 of the joint with this name; throws ModelError when there is none.
  int jointIndex(std::string_view name) const;
  std::optional<int> findJoint(std::string_view name) const;
  int jointBody(int joint_index) const {
    return joint_body_.at(static_cast<std::size_t>(joint_index));
  }
  const Eigen::VectorXd& jointLowerLimits() const { return joint_lower_; }        // rad (n_j)
  const Eigen::VectorXd& jointUpperLimits() const { return joint_upper_; }        // rad (n_j)
  const Eigen::VectorXd& jointEffortLimits() const { return joint_effort_; }      // N m (n_j)
  const Eigen::VectorXd& jointVelocityLimits() const { return joint_velocity_; }  // rad/s (n_j)

  // frames
  const std::vector<Frame>& frames() const { return frames_; }
  const Frame& frame(int index) const { return frames_.at(static_cast<std::size_t>(index)); }
  /// Index of the frame with this name; throws ModelError naming the frame when there is none.
  int frameIndex(std::string_view name) const;
  std::optional<int> findFrame(std::string_view name) const;
  /// The frame of the floating base body ("base").
  int baseFrame() const { return base_frame_; }

  // feet (line contacts)
  const FootFrames& foot(Foot f) const { return feet_[static_cast<std::size_t>(f)]; }
  const FootFrames& foot(int f) const { return feet_.at(static_cast<std::size_t>(f)); }
  int footFrame(Foot f) const { return foot(f).sole; }
  int toeFrame(Foot f) const { return foot(f).toe; }
  int heelFrame(Foot f) const { return foot(f).heel; }
  double lToe(Foot f) const { return foot(f).l_toe; }
  double lHeel(Foot f) const { return foot(f).l_heel; }

  // inertial
  double totalMass() const { return total_mass_; }
  /// Gravity in the world frame, m/s^2: (0, 0, -9.81).
  const Vector3d& gravity() const { return gravity_; }
  /// Spatial inertia of each body about its own frame origin, in body axes.
  const SpatialInertia& bodySpatialInertia(int index) const {
    return spatial_inertia_.at(static_cast<std::size_t>(index));
  }

  // configurations
  /// Base at the origin, identity orientation, all joints zero (size nq).
  const Eigen::VectorXd& neutralConfiguration() const { return q_neutral_; }
  /// The standing posture from the file's <stride_nominal_posture>, with the base height chosen so
  /// that the lowest sole frame is at z = 0 (size nq).
  const Eigen::VectorXd& nominalConfiguration() const { return q_nominal_; }

 private:
  friend RobotModel loadRobotModel(const std::string& path);
  friend RobotModel loadRobotModelFromString(const std::string& urdf_text,
                                             const std::string& source_name);
  friend class RobotModelBuilder;

  std::string robot_name_;
  std::string source_path_;
  int nq_{7};
  int nv_{6};
  std::vector<Body> bodies_;
  std::vector<SpatialInertia> spatial_inertia_;
  std::vector<std::string> joint_names_;
  std::vector<int> joint_body_;
  Eigen::VectorXd joint_lower_;
  Eigen::VectorXd joint_upper_;
  Eigen::VectorXd joint_effort_;
  Eigen::VectorXd joint_velocity_;
  std::vector<Frame> frames_;
  int base_frame_{0};
  std::array<FootFrames, kNumFeet> feet_{};
  double total_mass_{0.0};
  Vector3d gravity_{0.0, 0.0, -9.81};
  Eigen::VectorXd q_neutral_;
  Eigen::VectorXd q_nominal_;
};

/// Loads and validates a URDF through urdfdom. Throws ModelError, naming the file, the element and
/// the offending value, for: unreadable or malformed XML, a value that is not a number, a missing
/// link, a moving link without <inertial>, a non-positive mass, an inertia that is not positive
/// definite, a zero joint axis, a joint without limits, a kinematic loop, or missing foot frames
/// ("right_foot", "right_toe", "right_heel", and the same for "left").
/// Load at start-up, from one thread at a time: urdfdom reports through console_bridge's global
/// output handler, which the loader swaps while it parses.
RobotModel loadRobotModel(const std::string& path);

/// As loadRobotModel, from URDF text; `source_name` stands for the file name in error messages.
RobotModel loadRobotModelFromString(const std::string& urdf_text,
                                    const std::string& source_name = "<string>");

/// stride's MIT Humanoid URDF: $STRIDE_MODEL when set and non-empty, else the file in the source
/// tree (common/model/robots/mit_humanoid.urdf).
std::string defaultModelPath();

}  // namespace stride::model
