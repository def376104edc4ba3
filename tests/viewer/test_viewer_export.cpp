// stride-view-export on the committed standing-and-pushed run (tests/data/view_push_xy): the poses
// are common/model's forward kinematics of the logged rows, frames are logged rows at the rate,
// the optional signal files are read when present and reported absent otherwise, and bad input
// is a one-line error naming the file and the field.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "stride/model/model.hpp"
#include "stride/plant/scenario.hpp"
#include "stride/plant/terrain.hpp"
#include "stride/viewer/scene_export.hpp"

namespace {
namespace fs = std::filesystem;
namespace sv = stride::viewer;
namespace sm = stride::model;
using nlohmann::json;

const std::string kRunDir = std::string(STRIDE_SOURCE_DIR) + "/tests/data/view_push_xy";

class ViewerExport : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = new sm::RobotModel(sm::loadRobotModel(sm::defaultModelPath()));
  }
  static void TearDownTestSuite() { delete model_; }

  // a scratch copy of the committed run, so that files can be added or broken
  fs::path scratchCopy(const std::string& name) {
    const fs::path dir = fs::path(STRIDE_BINARY_DIR) / "viewer_test" / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    for (const auto& e : fs::directory_iterator(kRunDir))
      fs::copy_file(e.path(), dir / e.path().filename());
    return dir;
  }

  static sm::RobotModel* model_;
};
sm::RobotModel* ViewerExport::model_ = nullptr;

void writeFile(const fs::path& p, const std::string& text) {
  std::ofstream f(p);
  f << text;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const sv::InputError& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(ViewerFrames, FramesAreTheFirstLoggedRowsAtOrAfterEachPeriod) {
  std::vector<double> t;
  for (int i = 0; i <= 1000; ++i) t.push_back(i * 1e-3);  // 1 kHz for 1 s
  const auto rows = sv::selectFrameRows(t, 100.0);
  ASSERT_EQ(rows.size(), 101u);
  for (std::size_t k = 0; k < rows.size(); ++k) EXPECT_EQ(rows[k], 10 * k);
  // a log coarser than the rate: every row is a frame
  std::vector<double> coarse = {0.0, 0.02, 0.04, 0.06};
  EXPECT_EQ(sv::selectFrameRows(coarse, 100.0).size(), 4u);
  // the last row is always shown
  std::vector<double> odd = {0.0, 0.004, 0.013};
  EXPECT_EQ(sv::selectFrameRows(odd, 100.0), (std::vector<std::size_t>{0, 2}));
}

TEST_F(ViewerExport, PosesAreForwardKinematicsOfTheLoggedRows) {
  const sv::RunFiles run = sv::discoverRun(kRunDir);
  const json doc = sv::exportRun(run, *model_, {});
  const sv::CsvTable log = sv::CsvTable::read(run.plant_csv);
  const int nb = model_->numBodies();
  const std::size_t frames = doc["frames"]["count"];
  ASSERT_GT(frames, 100u);
  ASSERT_EQ(doc["frames"]["body_pose"].size(), frames * static_cast<std::size_t>(nb) * 7);
  sm::RobotData data(*model_);
  Eigen::VectorXd q(model_->nq());
  double worst_p = 0.0, worst_R = 0.0;
  for (std::size_t k = 0; k < frames; k += 7) {
    const std::size_t r = doc["frames"]["csv_row"][k];
    EXPECT_DOUBLE_EQ(doc["frames"]["t"][k].get<double>(),
                     std::round(log.col("time")[r] * 1e6) / 1e6);
    const char* base[7] = {"base_x", "base_y", "base_z", "quat_w", "quat_x", "quat_y", "quat_z"};
    for (int i = 0; i < 7; ++i) q(i) = log.col(base[i])[r];
    for (int j = 0; j < model_->numJoints(); ++j)
      q(7 + j) = log.col("q_" + model_->jointNames()[j])[r];
    q.segment<4>(3).normalize();
    sm::forwardKinematics(*model_, data, q);
    for (int b = 0; b < nb; ++b) {
      const json& P = doc["frames"]["body_pose"];
      const std::size_t o = (k * nb + b) * 7;
      const Eigen::Vector3d p(P[o], P[o + 1], P[o + 2]);
      const Eigen::Quaterniond qq(P[o + 3].get<double>(), P[o + 4].get<double>(),
                                  P[o + 5].get<double>(), P[o + 6].get<double>());
      const sm::Placement& X = data.body_placements[b];
      worst_p = std::max(worst_p, (p - X.translation).norm());
      worst_R = std::max(worst_R, (qq.normalized().toRotationMatrix() - X.rotation).norm());
    }
  }
  // rounded to 1e-6 in the file
  EXPECT_LT(worst_p, 2e-6);
  EXPECT_LT(worst_R, 1e-5);
  // the standing robot's feet stay on the ground: the foot bodies are near z = 0.04 (ankle above
  // the sole) in every frame, which a wrong column mapping would break
  const int rf = model_->bodyIndex("right_foot_link");
  for (std::size_t k = 0; k < frames; ++k) {
    const double z = doc["frames"]["body_pose"][(k * nb + rf) * 7 + 2];
    ASSERT_NEAR(z, 0.04, 0.01) << "frame " << k;
  }
}

TEST_F(ViewerExport, TodaysRunHasNoPlanNoSolverTimesAndSaysSo) {
  const json doc = sv::exportRun(sv::discoverRun(kRunDir), *model_, {});
  EXPECT_TRUE(doc["footsteps"]["planned"].is_null());
  EXPECT_TRUE(doc["solver"].is_null());
  EXPECT_TRUE(doc["deadline_misses"]["events"].is_null());
  EXPECT_TRUE(doc["deadline_misses"]["totals"].is_object());
  EXPECT_EQ(doc["terrain"]["type"], "flat");
  EXPECT_TRUE(doc["summary"].is_object());
  // both feet stand the whole run: one stance each, the foothold between heel and toe
  ASSERT_EQ(doc["footsteps"]["actual"].size(), 2u);
  for (const json& s : doc["footsteps"]["actual"]) {
    const double y = s["position"][1];
    EXPECT_NEAR(std::abs(y), 0.09, 0.05);
    EXPECT_EQ(s["foot"].get<int>() == 0, y < 0) << "right foot on the right (-y)";
    EXPECT_NEAR(s["position"][2].get<double>(), 0.0, 0.005);
  }
  // the two pushes of push_xy.yaml: 20 N in x at 1 s, in y at 3 s, 0.2 s each
  ASSERT_EQ(doc["pushes"].size(), 2u);
  EXPECT_NEAR(doc["pushes"][0]["start"].get<double>(), 1.0, 0.021);
  EXPECT_NEAR(doc["pushes"][0]["end"].get<double>(), 1.2, 0.021);
  EXPECT_DOUBLE_EQ(doc["pushes"][0]["force"][0].get<double>(), 20.0);
  EXPECT_DOUBLE_EQ(doc["pushes"][1]["force"][1].get<double>(), 20.0);
  // the command comes from the scenario: standing still
  for (const json& v : doc["signals"]["cmd_vx"]) EXPECT_EQ(v.get<double>(), 0.0);
  // the CoM stays over the feet, at about its standing height
  const json& com = doc["frames"]["com"];
  for (std::size_t i = 0; i + 2 < com.size(); i += 3)
    ASSERT_NEAR(com[i + 2].get<double>(), 0.6, 0.1);
}

TEST_F(ViewerExport, OptionalSignalFilesAreRead) {
  const fs::path dir = scratchCopy("optional");
  writeFile(dir / "footsteps_planned.csv",
            "time,foot,x,y,touchdown_time\n0.5,0,0.20,-0.09,0.9\n0.5,1,0.40,0.09,1.3\n"
            "0.6,0,0.22,-0.10,0.9\n");
  writeFile(
      dir / "solver_times.csv",
      "time,service,solve_us,total_us,deadline_us\n0.0,mpc,800,900,20000\n0.001,wbc,40,60,1000\n"
      "0.05,mpc,750,,20000\n");
  writeFile(dir / "deadline_misses.csv", "time,source\n1.25,stride/joint_command\n");
  const json doc = sv::exportRun(sv::discoverRun(dir.string()), *model_, {});
  ASSERT_EQ(doc["footsteps"]["planned"].size(), 3u);
  EXPECT_EQ(doc["footsteps"]["planned"][1]["foot"], 1);
  EXPECT_DOUBLE_EQ(doc["footsteps"]["planned"][1]["position"][0].get<double>(), 0.40);
  EXPECT_DOUBLE_EQ(doc["footsteps"]["planned"][0]["position"][2].get<double>(), 0.0);  // terrain
  EXPECT_DOUBLE_EQ(doc["footsteps"]["planned"][2]["touchdown_time"].get<double>(), 0.9);
  ASSERT_TRUE(doc["solver"].contains("mpc"));
  EXPECT_EQ(doc["solver"]["mpc"]["t"].size(), 2u);
  EXPECT_TRUE(doc["solver"]["mpc"]["total_us"][1].is_null());
  EXPECT_DOUBLE_EQ(doc["solver"]["wbc"]["deadline_us"].get<double>(), 1000.0);
  ASSERT_EQ(doc["deadline_misses"]["events"].size(), 1u);
  EXPECT_EQ(doc["deadline_misses"]["events"][0]["source"], "stride/joint_command");
}

TEST_F(ViewerExport, TerrainIsTheScenariosHeightfield) {
  const fs::path dir = scratchCopy("wave");
  const std::string wave = std::string(STRIDE_SOURCE_DIR) + "/deploy/scenarios/wave_field.yaml";
  const json doc = sv::exportRun(sv::discoverRun(dir.string(), wave), *model_, {});
  ASSERT_EQ(doc["terrain"]["type"], "wave_field");
  const json& g = doc["terrain"]["grid"];
  const stride::plant::Terrain terrain(stride::plant::loadScenario(wave).terrain);
  const int nx = g["nx"], ny = g["ny"];
  ASSERT_EQ(g["z"].size(), static_cast<std::size_t>(nx * ny));
  double zmax = 0.0;
  for (int iy = 0; iy < ny; iy += 7)
    for (int ix = 0; ix < nx; ix += 3) {
      const double x = g["x0"].get<double>() + ix * g["step"].get<double>();
      const double y = g["y0"].get<double>() + iy * g["step"].get<double>();
      const double z = g["z"][iy * nx + ix];
      ASSERT_NEAR(z, terrain.height(x, y), 1e-6);
      zmax = std::max(zmax, z);
    }
  EXPECT_GT(zmax, 0.05);  // the ridges are there (2 a = 0.1 m peak)
}

TEST_F(ViewerExport, BadInputIsOneLineNamingFileAndField) {
  const fs::path dir = scratchCopy("bad");
  const fs::path csv = dir / "push_xy.csv";
  std::ifstream in(csv);
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  // the first data row's base_x (third field) becomes a word
  const std::size_t row2 = s.find('\n') + 1;
  const std::size_t f2 = s.find(',', s.find(',', row2) + 1) + 1;
  const std::size_t f3 = s.find(',', f2);
  std::string broken = s.substr(0, f2) + "abc" + s.substr(f3);
  writeFile(csv, broken);
  std::string msg = errorOf([&] { sv::exportRun(sv::discoverRun(dir.string()), *model_, {}); });
  EXPECT_NE(msg.find("push_xy.csv:2: column 'base_x' = 'abc': not a number"), std::string::npos)
      << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos);

  // a missing joint column
  std::string header = s.substr(0, s.find('\n'));
  const std::size_t at = header.find("q_right_knee");
  writeFile(csv, s.substr(0, at) + "q_right_kneX" + s.substr(at + 12));
  msg = errorOf([&] { sv::exportRun(sv::discoverRun(dir.string()), *model_, {}); });
  EXPECT_NE(msg.find("push_xy.csv: no column 'q_right_knee'"), std::string::npos) << msg;

  // an optional file with a bad foot index
  writeFile(csv, s);
  writeFile(dir / "footsteps_planned.csv", "time,foot,x,y\n0.5,2,0.2,-0.1\n");
  msg = errorOf([&] { sv::exportRun(sv::discoverRun(dir.string()), *model_, {}); });
  EXPECT_NE(msg.find("footsteps_planned.csv:2: column 'foot' = 2"), std::string::npos) << msg;

  // not a run folder
  msg = errorOf([&] { sv::discoverRun((dir / "nope").string()); });
  EXPECT_NE(msg.find("nope: not a folder"), std::string::npos) << msg;

  // the binary exits 2 with the message on stderr
  const std::string cmd = std::string(STRIDE_BINARY_DIR) + "/bin/stride-view-export " +
                          dir.string() + " --out " + (dir / "run.js").string() + " 2>" +
                          (dir / "err.txt").string();
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  std::ifstream err(dir / "err.txt");
  std::string line;
  std::getline(err, line);
  EXPECT_NE(line.find("footsteps_planned.csv:2: column 'foot'"), std::string::npos) << line;
  const std::string cmd2 = std::string(STRIDE_BINARY_DIR) + "/bin/stride-view-export " +
                           dir.string() + " --rate fast 2>/dev/null";
  const int status2 = std::system(cmd2.c_str());
  EXPECT_EQ(WEXITSTATUS(status2), 2);
}

}  // namespace
