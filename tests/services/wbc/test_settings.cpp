// TscSettings: the defaults are the paper's Table II, deploy/config/tsc.yaml loads to the same
// values, and every malformed entry is reported with the file, the key and the value.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "stride/wbc/settings.hpp"

namespace {

using stride::wbc::SettingsError;
using stride::wbc::TscSettings;

std::string configPath() { return std::string(STRIDE_SOURCE_DIR) + "/deploy/config/tsc.yaml"; }

// The message of the SettingsError thrown by parsing `yaml`, or "" when it does not throw.
std::string errorOf(const std::string& yaml) {
  try {
    (void)stride::wbc::parseTscSettings(yaml, "test.yaml");
  } catch (const SettingsError& e) {
    return e.what();
  }
  return "";
}

TEST(TscSettings, DefaultsAreTableII) {
  const TscSettings s = TscSettings::paperDefaults();
  EXPECT_EQ(s.K_P_t, (Eigen::Matrix<double, 6, 1>() << 100, 100, 100, 10, 10, 20).finished());
  EXPECT_EQ(s.K_D_t, (Eigen::Matrix<double, 6, 1>() << 30, 30, 50, 50, 50, 50).finished());
  EXPECT_EQ(s.K_P_sw, (Eigen::Matrix<double, 5, 1>() << 350, 350, 560, 70, 70).finished());
  EXPECT_EQ(s.K_D_sw, (Eigen::Matrix<double, 5, 1>() << 10, 10, 17, 7, 7).finished());
  EXPECT_EQ(s.K_P_q, 1.0);
  EXPECT_EQ(s.K_D_q, 0.2);
  EXPECT_EQ(s.K_D_CM, 3.0);
  EXPECT_EQ(s.Q_t, 1.0);
  EXPECT_EQ(s.Q_sw, 0.7);
  EXPECT_EQ(s.Q_q, 0.02);
  EXPECT_EQ(s.Q_qdd, 0.005);
  EXPECT_EQ(s.Q_CM, 0.3);
  EXPECT_EQ(s.R_tau, 1e-8);
  EXPECT_EQ(s.R_u, 0.01);
  EXPECT_EQ(s.qdd_max, 200.0);
}

TEST(TscSettings, DeployedFileDepartsFromTableIIOnlyWhereTheDocsSay) {
  // docs/wbc.md "Where stride departs from Table II": the posture gains, the swing weight and the
  // wrench weight, each measured on the walking robot; everything else is Table II
  const TscSettings file = stride::wbc::loadTscSettings(configPath());
  const TscSettings paper = TscSettings::paperDefaults();
  EXPECT_EQ(file.K_P_t, paper.K_P_t);
  EXPECT_EQ(file.K_D_t, paper.K_D_t);
  EXPECT_EQ(file.K_P_sw, paper.K_P_sw);
  EXPECT_EQ(file.K_D_sw, paper.K_D_sw);
  EXPECT_EQ(file.K_D_CM, paper.K_D_CM);
  EXPECT_EQ(file.Q_t, paper.Q_t);
  EXPECT_EQ(file.Q_q, paper.Q_q);
  EXPECT_EQ(file.Q_qdd, paper.Q_qdd);
  EXPECT_EQ(file.Q_CM, paper.Q_CM);
  EXPECT_EQ(file.R_tau, paper.R_tau);
  EXPECT_EQ(file.qdd_max, paper.qdd_max);
  EXPECT_TRUE(file.q_nominal_from_model);
  EXPECT_EQ(file.K_P_q, 20.0);
  EXPECT_EQ(file.K_D_q, 9.0);
  EXPECT_EQ(file.Q_sw, 5.0);
  EXPECT_EQ(file.R_u, 1.0);
  // not a weight of Table II: where the tasks' feedforward comes from (docs/wbc.md)
  EXPECT_EQ(file.plan_feedforward, TscSettings::PlanFeedforward::kContactWrench);
  EXPECT_EQ(paper.plan_feedforward, TscSettings::PlanFeedforward::kPlannedStates);
}

TEST(TscSettings, ValuesAreRead) {
  const TscSettings s = stride::wbc::parseTscSettings(
      "Q_t: 2.5\nK_P_sw: [1, 2, 3, 4, 5]\ncontact: {mu: 0.4}\nsafety: {qp_dump_dir: /x}\n"
      "q_nominal: [0,0,0,0,0, 0,0,0,0,0, 0,0,0,0, 0,0,0,1]\n",
      "inline");
  EXPECT_EQ(s.Q_t, 2.5);
  EXPECT_EQ(s.K_P_sw(4), 5.0);
  EXPECT_EQ(s.contact.mu, 0.4);
  EXPECT_EQ(s.safety.qp_dump_dir, "/x");
  EXPECT_FALSE(s.q_nominal_from_model);
  EXPECT_EQ(s.q_nominal(17), 1.0);
  EXPECT_EQ(s.Q_sw, 0.7);  // untouched keys keep Table II
}

TEST(TscSettings, NotANumberNamesFileKeyAndValue) {
  const std::string msg = errorOf("Q_t: abc\n");
  EXPECT_NE(msg.find("test.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Q_t"), std::string::npos) << msg;
  EXPECT_NE(msg.find("abc"), std::string::npos) << msg;
}

TEST(TscSettings, OutOfRangeNamesKeyAndValue) {
  const std::string msg = errorOf("contact:\n  mu: -0.5\n");
  EXPECT_NE(msg.find("contact.mu"), std::string::npos) << msg;
  EXPECT_NE(msg.find("-0.5"), std::string::npos) << msg;
  EXPECT_NE(errorOf("R_u: 0\n"), "");  // R_u must stay positive: it keeps the Hessian definite
  EXPECT_NE(errorOf("qdd_max: .nan\n"), "");
}

TEST(TscSettings, WrongLengthVectorIsRejected) {
  const std::string msg = errorOf("K_P_t: [1, 2, 3]\n");
  EXPECT_NE(msg.find("K_P_t"), std::string::npos) << msg;
  EXPECT_NE(msg.find("6"), std::string::npos) << msg;
}

TEST(TscSettings, UnknownKeyIsRejected) {
  const std::string msg = errorOf("Q_tt: 1\n");
  EXPECT_NE(msg.find("Q_tt"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown"), std::string::npos) << msg;
  EXPECT_NE(errorOf("contact: {l_x: 1}\n").find("contact.l_x"), std::string::npos);
}

TEST(TscSettings, MalformedYamlAndMissingFile) {
  EXPECT_NE(errorOf("Q_t: [1, 2\n").find("test.yaml"), std::string::npos);
  try {
    (void)stride::wbc::loadTscSettings("/nonexistent/tsc.yaml");
    FAIL() << "a missing file must throw";
  } catch (const SettingsError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/tsc.yaml"), std::string::npos);
  }
}

TEST(TscSettings, FileErrorNamesThePath) {
  const auto path = std::filesystem::temp_directory_path() / "stride_wbc_bad_settings.yaml";
  {
    std::ofstream out(path);
    out << "K_D_CM: fast\n";
  }
  try {
    (void)stride::wbc::loadTscSettings(path.string());
    FAIL() << "a bad value must throw";
  } catch (const SettingsError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("K_D_CM"), std::string::npos) << msg;
    EXPECT_NE(msg.find("fast"), std::string::npos) << msg;
  }
  std::filesystem::remove(path);
}

}  // namespace
