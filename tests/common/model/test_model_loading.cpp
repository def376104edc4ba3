// Loading stride's URDF: the facts other modules rely on, and clear errors for bad files.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>

#include "model_test_util.hpp"
#include "stride/test_support/files.hpp"

namespace stride::model {
namespace {

using stride::test_support::readFile;
using test::humanoid;

const std::string kUrdfPath =
    std::string(STRIDE_SOURCE_DIR) + "/common/model/robots/mit_humanoid.urdf";

TEST(ModelLoading, SizesAndJointOrderFollowTheConvention) {
  const RobotModel& model = humanoid();
  EXPECT_EQ(model.nq(), 25);
  EXPECT_EQ(model.nv(), 24);
  EXPECT_EQ(model.numJoints(), 18);
  EXPECT_EQ(model.numBodies(), 19);
  const std::vector<std::string> expected = {
      "right_hip_yaw",      "right_hip_abad", "right_hip_pitch",      "right_knee",
      "right_ankle",        "left_hip_yaw",   "left_hip_abad",        "left_hip_pitch",
      "left_knee",          "left_ankle",     "right_shoulder_pitch", "right_shoulder_abad",
      "right_shoulder_yaw", "right_elbow",    "left_shoulder_pitch",  "left_shoulder_abad",
      "left_shoulder_yaw",  "left_elbow"};
  EXPECT_EQ(model.jointNames(), expected);
  // each joint's body carries the joint, and its v index is 6 + its joint index
  for (int j = 0; j < model.numJoints(); ++j) {
    const Body& body = model.body(model.jointBody(j));
    EXPECT_EQ(body.joint_name, expected[static_cast<std::size_t>(j)]);
    EXPECT_EQ(body.idx_v, 6 + j);
    EXPECT_EQ(body.idx_q, 7 + j);
    EXPECT_LT(body.parent, model.jointBody(j));
  }
}

TEST(ModelLoading, LimitsEffortsAndVelocitiesComeFromTheFile) {
  const RobotModel& model = humanoid();
  const int knee = model.jointIndex("right_knee");
  EXPECT_DOUBLE_EQ(model.jointLowerLimits()[knee], 0.0);
  EXPECT_DOUBLE_EQ(model.jointUpperLimits()[knee], 3.0);
  EXPECT_DOUBLE_EQ(model.jointEffortLimits()[knee], 144.0);
  EXPECT_DOUBLE_EQ(model.jointVelocityLimits()[knee], 20.0);
  const int ankle = model.jointIndex("left_ankle");
  EXPECT_DOUBLE_EQ(model.jointLowerLimits()[ankle], -1.5);
  EXPECT_DOUBLE_EQ(model.jointEffortLimits()[ankle], 68.0);
  EXPECT_DOUBLE_EQ(model.jointEffortLimits()[model.jointIndex("left_hip_pitch")], 72.0);
  EXPECT_DOUBLE_EQ(model.jointEffortLimits()[model.jointIndex("right_elbow")], 55.0);
  EXPECT_DOUBLE_EQ(model.jointVelocityLimits()[model.jointIndex("right_hip_yaw")], 48.0);
  EXPECT_THROW(model.jointIndex("01_right_hip_yaw"), ModelError);
}

TEST(ModelLoading, TotalMassEqualsTheSumOfTheFilesMasses) {
  // an independent sum over every <mass value="..."> of the text
  const std::string text = readFile(kUrdfPath);
  const std::regex mass_re("<mass value=\"([^\"]+)\"");
  double sum = 0.0;
  int count = 0;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), mass_re);
       it != std::sregex_iterator(); ++it) {
    sum += std::stod((*it)[1].str());
    ++count;
  }
  EXPECT_EQ(count, 25);  // 19 bodies + toe, heel (x2) and hands (x2)
  EXPECT_NEAR(humanoid().totalMass(), sum, 1e-12);
  EXPECT_NEAR(humanoid().totalMass(), 24.2536, 5e-5);  // the reference R_ht file's total
}

TEST(ModelLoading, FootIyyIsTheCadValueOnBothFeet) {
  const RobotModel& model = humanoid();
  for (const char* name : {"right_foot_link", "left_foot_link"}) {
    const Body& foot = model.body(model.bodyIndex(name));
    // the lumped toe and heel point masses add ~1e-6 kg m^2 about y
    EXPECT_NEAR(foot.inertia(1, 1), 0.000806, 2e-5) << name;
    EXPECT_EQ(foot.merged_links.size(), 3u) << name;  // sole frame, toe, heel
  }
}

TEST(ModelLoading, FootFramesGiveThePapersLineFoot) {
  const RobotModel& model = humanoid();
  for (Foot f : {Foot::kRight, Foot::kLeft}) {
    const std::string side = f == Foot::kRight ? "right" : "left";
    EXPECT_EQ(model.footFrame(f), model.frameIndex(side + "_foot"));
    EXPECT_EQ(model.toeFrame(f), model.frameIndex(side + "_toe"));
    EXPECT_EQ(model.heelFrame(f), model.frameIndex(side + "_heel"));
    EXPECT_DOUBLE_EQ(model.lToe(f), 0.085);
    EXPECT_DOUBLE_EQ(model.lHeel(f), 0.05);
    const Frame& sole = model.frame(model.footFrame(f));
    EXPECT_EQ(sole.body, model.bodyIndex(side + "_foot_link"));
    EXPECT_TRUE(sole.X_BF.translation.isApprox(Vector3d(0, 0, -0.04)));
    // the toe and heel collision boxes of the reference, on the foot body
    const Body& foot = model.body(sole.body);
    ASSERT_EQ(foot.collisions.size(), 2u);
    for (const CollisionShape& box : foot.collisions) {
      EXPECT_EQ(box.type, CollisionShape::Type::kBox);
      const bool toe = box.link == side + "_toe";
      EXPECT_TRUE(box.X_BG.translation.isApprox(Vector3d(toe ? 0.085 : -0.05, 0, -0.03)))
          << box.X_BG.translation.transpose();
      EXPECT_TRUE(box.size.isApprox(Vector3d(toe ? 0.08 : 0.06, 0.04, 0.02)));
    }
  }
  EXPECT_EQ(model.baseFrame(), model.frameIndex("base"));
  EXPECT_THROW(model.frameIndex("no_such_frame"), ModelError);
}

TEST(ModelLoading, NominalConfigurationStandsLevelOnTheGround) {
  const RobotModel& model = humanoid();
  RobotData data(model);
  const Eigen::VectorXd& q = model.nominalConfiguration();
  forwardKinematics(model, data, q);
  for (Foot f : {Foot::kRight, Foot::kLeft}) {
    for (int frame : {model.footFrame(f), model.toeFrame(f), model.heelFrame(f)}) {
      EXPECT_NEAR(framePlacement(model, data, frame).translation.z(), 0.0, 1e-6)
          << model.frame(frame).name;
    }
  }
  EXPECT_NEAR(q.segment<4>(3).norm(), 1.0, 1e-15);
}

TEST(ModelLoading, CenterOfMassMatchesHandComputations) {
  const RobotModel& model = humanoid();
  RobotData data(model);
  // zero joint angles, base at z = 0.7: this is the figure of the reference notes,
  // (0.014, 0.000, 0.704) (DART cross-check)
  const Vector3d zero_pose = centerOfMass(model, data, test::referencePosture(model, 0, 0, 0));
  EXPECT_NEAR(zero_pose.x(), 0.014, 5e-4);
  EXPECT_NEAR(zero_pose.y(), 0.000, 5e-4);
  EXPECT_NEAR(zero_pose.z(), 0.704, 5e-4);
  // hip pitch -0.4, knee 0.9, ankle -0.45 on both legs. An independent script (Python/NumPy
  // chain of the URDF origins and axes, over the reference R_ht file) gives
  // (0.0208704, 0.0003045, 0.7074915); stride's file moves the 1 g hands' CoM up by 0.27 m
  // (see the file header), which raises z by 2.2e-5.
  const Vector3d bent = centerOfMass(model, data, test::referencePosture(model, -0.4, 0.9, -0.45));
  EXPECT_NEAR(bent.x(), 0.0208704, 1e-6);
  EXPECT_NEAR(bent.y(), 0.0003045, 1e-6);
  EXPECT_NEAR(bent.z(), 0.7074915 + 0.001 * 2 * 0.27 / 24.253612, 1e-6);
}

TEST(ModelLoading, DefaultModelPathHonoursTheEnvironment) {
  ::unsetenv("STRIDE_MODEL");
  EXPECT_EQ(defaultModelPath(), kUrdfPath);
  ::setenv("STRIDE_MODEL", "/tmp/other.urdf", 1);
  EXPECT_EQ(defaultModelPath(), "/tmp/other.urdf");
  ::setenv("STRIDE_MODEL", "", 1);
  EXPECT_EQ(defaultModelPath(), kUrdfPath);
  ::unsetenv("STRIDE_MODEL");
  EXPECT_NO_THROW(loadRobotModel(defaultModelPath()));
}

// ---------------------------------------------------------------------------------------------
// bad files: small URDFs written inline

// A valid two-body robot with line feet, with hooks to break one thing at a time.
std::string tinyRobot(const std::string& base_mass = "1.0",
                      const std::string& base_inertia =
                          "ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"",
                      const std::string& leg_child = "leg", const std::string& axis = "0 1 0",
                      bool with_left_heel = true) {
  std::string s = R"(<?xml version="1.0"?>
<robot name="tiny">
  <link name="base">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value=")" +
                  base_mass + R"("/><inertia )" + base_inertia + R"(/></inertial>
  </link>
  <joint name="hip" type="revolute">
    <origin xyz="0 0 -0.1" rpy="0 0 0"/><parent link="base"/><child link=")" +
                  leg_child + R"("/>
    <axis xyz=")" +
                  axis + R"("/><limit lower="-1" upper="1" effort="10" velocity="5"/>
  </joint>
  <link name="leg">
    <inertial><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
)";
  for (const std::string side : {"right", "left"}) {
    s += "<joint name=\"" + side +
         "_foot_j\" type=\"fixed\"><origin xyz=\"0 0 -0.3\"/><parent link=\"leg\"/><child link=\"" +
         side + "_foot\"/></joint><link name=\"" + side + "_foot\"/>\n";
    s +=
        "<joint name=\"" + side +
        "_toe_j\" type=\"fixed\"><origin xyz=\"0.1 0 -0.3\"/><parent link=\"leg\"/><child link=\"" +
        side + "_toe\"/></joint><link name=\"" + side + "_toe\"/>\n";
    if (side == "right" || with_left_heel) {
      s += "<joint name=\"" + side +
           "_heel_j\" type=\"fixed\"><origin xyz=\"-0.05 0 -0.3\"/><parent link=\"leg\"/><child "
           "link=\"" +
           side + "_heel\"/></joint><link name=\"" + side + "_heel\"/>\n";
    }
  }
  s += "</robot>\n";
  return s;
}

// Loads `text` expecting a ModelError whose message contains every fragment.
void expectModelError(const std::string& text, const std::vector<std::string>& fragments) {
  try {
    loadRobotModelFromString(text, "bad.urdf");
    ADD_FAILURE() << "no error for a bad file";
  } catch (const ModelError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("bad.urdf"), std::string::npos) << message;
    for (const auto& fragment : fragments) {
      EXPECT_NE(message.find(fragment), std::string::npos)
          << "missing \"" << fragment << "\" in: " << message;
    }
  }
}

TEST(ModelLoadingErrors, TheTinyRobotIsValid) {
  const RobotModel model = loadRobotModelFromString(tinyRobot(), "tiny.urdf");
  EXPECT_EQ(model.nq(), 8);
  EXPECT_EQ(model.nv(), 7);
  EXPECT_DOUBLE_EQ(model.totalMass(), 1.5);
  EXPECT_DOUBLE_EQ(model.lToe(Foot::kLeft), 0.1);
}

TEST(ModelLoadingErrors, MalformedXml) {
  expectModelError("<robot name=\"x\"><link name=\"base\"></robot>", {"malformed XML", "line"});
  expectModelError("<notarobot/>", {"no <robot> element"});
}

TEST(ModelLoadingErrors, NumberWithASpaceNamesLinkAttributeAndValue) {
  expectModelError(tinyRobot("0.842752 "), {"link \"base\"", "<mass>", "\"0.842752 \""});
  expectModelError(
      tinyRobot("1.0", "ixx=\"0.001502 \" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\""),
      {"link \"base\"", "<inertia>", "ixx=\"0.001502 \""});
  expectModelError(tinyRobot("abc"), {"<mass>", "\"abc\"", "not a valid number"});
}

TEST(ModelLoadingErrors, MissingLink) {
  expectModelError(
      tinyRobot("1.0", "ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"",
                "thigh"),
      {"joint \"hip\"", "<child link=\"thigh\">", "no such link"});
}

TEST(ModelLoadingErrors, NonPositiveMass) {
  expectModelError(tinyRobot("-2"), {"link \"base\"", "mass value=\"-2\"", "must be positive"});
  expectModelError(tinyRobot("0"), {"link \"base\"", "mass value=\"0\"", "must be positive"});
}

TEST(ModelLoadingErrors, InertiaNotPositiveDefinite) {
  expectModelError(
      tinyRobot("1.0", "ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"-0.1\" iyz=\"0\" izz=\"0.1\""),
      {"link \"base\"", "iyy=\"-0.1\"", "not positive definite"});
  expectModelError(tinyRobot("1.0", "ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\""),
                   {"link \"base\"", "not positive definite"});
  // the reference file's foot: Iyy = 0.08 with Ixx = 0.000092, Izz = 0.000769
  expectModelError(
      tinyRobot("1.0",
                "ixx=\"0.000092\" ixy=\"0\" ixz=\"0\" iyy=\"0.08\" iyz=\"0\" izz=\"0.000769\""),
      {"link \"base\"", "iyy=\"0.08\"", "triangle inequality"});
}

TEST(ModelLoadingErrors, ZeroAxisAndMissingFootFrames) {
  expectModelError(
      tinyRobot("1.0", "ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"", "leg",
                "0 0 0"),
      {"joint \"hip\"", "axis"});
  expectModelError(
      tinyRobot("1.0", "ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"", "leg",
                "0 1 0", false),
      {"left_heel", "missing"});
}

TEST(ModelLoadingErrors, UnreadableFile) {
  try {
    loadRobotModel("/nonexistent/dir/robot.urdf");
    ADD_FAILURE() << "no error";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/robot.urdf"), std::string::npos);
  }
}

TEST(ModelLoadingErrors, TheReferenceFileIsRejectedWithItsFirstBadValue) {
  // the public reference URDF has "0.842752"-style values with spaces: say where. Its head (the
  // base, the first hip link and joint, verbatim) is committed under tests/data.
  const std::string reference = STRIDE_SOURCE_DIR "/tests/data/humanoid_R_ht_head.urdf";
  ASSERT_TRUE(std::ifstream(reference)) << "missing: " << reference;
  try {
    loadRobotModel(reference);
    ADD_FAILURE() << "the reference file loaded";
  } catch (const ModelError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("humanoid_R_ht_head.urdf"), std::string::npos) << message;
    EXPECT_NE(message.find("link \"left_hip_yaw\""), std::string::npos) << message;
    EXPECT_NE(message.find("0.842752"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace stride::model
