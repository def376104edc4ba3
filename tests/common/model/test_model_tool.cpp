// The stride-model tool: its JSON agrees with the library, and bad input exits non-zero with a
// message naming the problem.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "model_test_util.hpp"

namespace stride::model {
namespace {

struct RunResult {
  int exit_code{-1};
  std::string output;  // stdout and stderr
};

RunResult run(const std::string& args, const std::string& stdin_text = "") {
  const std::string tool = std::string(STRIDE_BINARY_DIR) + "/bin/stride-model";
  std::string command = tool + " " + args + " 2>&1";
  std::string input_file;
  if (!stdin_text.empty()) {
    input_file = std::string(::testing::TempDir()) + "/stride_model_stdin.json";
    std::ofstream(input_file) << stdin_text;
    command += " < " + input_file;
  }
  RunResult result;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    result.output.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

const std::string kModelArg =
    "--model " + std::string(STRIDE_SOURCE_DIR) + "/common/model/robots/mit_humanoid.urdf";

TEST(ModelTool, SummaryListsJointsInOrderAndTheTotalMass) {
  const RunResult r = run(kModelArg + " summary --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["nq"], 25);
  EXPECT_EQ(j["nv"], 24);
  EXPECT_NEAR(j["total_mass"].get<double>(), 24.253612, 1e-9);
  ASSERT_EQ(j["joints"].size(), 18u);
  EXPECT_EQ(j["joints"][0]["name"], "right_hip_yaw");
  EXPECT_EQ(j["joints"][17]["name"], "left_elbow");
  EXPECT_EQ(j["joints"][3]["effort"], 144.0);
  EXPECT_EQ(j["feet"][1]["l_toe"], 0.085);
  const RunResult text = run(kModelArg);
  ASSERT_EQ(text.exit_code, 0);
  EXPECT_NE(text.output.find("right_hip_yaw"), std::string::npos);
  EXPECT_NE(text.output.find("total mass = 24.2536 kg"), std::string::npos) << text.output;
}

TEST(ModelTool, EvalAgreesWithTheLibrary) {
  const RobotModel& model = test::humanoid();
  RobotData data(model);
  test::RandomStates rs(41);
  const Eigen::VectorXd q = rs.configuration(model);
  const Eigen::VectorXd v = rs.vector(model.nv(), 1.0);
  nlohmann::json input;
  input["q"] = std::vector<double>(q.data(), q.data() + q.size());
  input["v"] = std::vector<double>(v.data(), v.data() + v.size());
  input["frames"] = {"right_toe", "left_heel"};
  const RunResult r = run(kModelArg + " eval -", input.dump());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto out = nlohmann::json::parse(r.output);
  computeAllTerms(model, data, q, v);
  for (int row = 0; row < model.nv(); ++row) {
    for (int col = 0; col < model.nv(); ++col) {
      EXPECT_NEAR(out["H"][row][col].get<double>(), data.H(row, col), 1e-12);
    }
    EXPECT_NEAR(out["bias"][row].get<double>(), data.nle[row], 1e-9);
  }
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(out["com"][i].get<double>(), data.com[i], 1e-12);
  for (int col = 0; col < model.nv(); ++col) {
    EXPECT_NEAR(out["A_G"][4][col].get<double>(), data.A_G(4, col), 1e-12);
  }
  const int toe = model.frameIndex("right_toe");
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(out["frames"]["right_toe"]["position"][i].get<double>(),
                data.frame_placements[static_cast<std::size_t>(toe)].translation[i], 1e-12);
  }
  EXPECT_FALSE(out["frames"].contains("base"));
  // on the command line, with joints by name on top of the nominal posture
  const RunResult named = run(kModelArg + " eval '{\"joints\": {\"right_knee\": 1.2}}'");
  ASSERT_EQ(named.exit_code, 0) << named.output;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(named.output)["q"][7 + 3].get<double>(), 1.2);
}

TEST(ModelTool, BadInputExitsNonZeroNamingTheProblem) {
  RunResult r = run(kModelArg + " eval '{\"q\": [1, 2, 3]}'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("\"q\" has 3 entries, expected 25"), std::string::npos) << r.output;
  r = run(kModelArg + " eval -", "{not json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("invalid JSON"), std::string::npos) << r.output;
  r = run(kModelArg + " eval '{\"frames\": [\"nose\"]}'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("no frame named \"nose\""), std::string::npos) << r.output;
  r = run(kModelArg + " eval '{\"joints\": {\"right_knee\": 0.5}, \"q\": \"neutral\", \"vv\": 1}'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("unknown key \"vv\""), std::string::npos) << r.output;
  std::vector<double> q(25, 0.0);
  q[3] = 2.0;  // not a unit quaternion
  r = run(kModelArg + " eval '" + nlohmann::json({{"q", q}}).dump() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("base quaternion"), std::string::npos) << r.output;
  r = run(kModelArg + " frobnicate");
  EXPECT_EQ(r.exit_code, 2);
}

TEST(ModelTool, BadModelFileExitsOneWithTheFileName) {
  const std::string path = std::string(::testing::TempDir()) + "/stride_bad_model.urdf";
  std::ofstream(path) << "<robot name=\"x\"><link name=\"base\"><inertial><mass value=\"-1\"/>"
                         "<inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/>"
                         "</inertial></link></robot>";
  const RunResult r = run("--model " + path + " summary");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(path), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("mass value=\"-1\""), std::string::npos) << r.output;
}

}  // namespace
}  // namespace stride::model
