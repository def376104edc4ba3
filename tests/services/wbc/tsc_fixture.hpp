// Shared set-up of the TSC tests: the real URDF (test_support::robotModel) at its nominal standing
// configuration.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>

#include "stride/model/model.hpp"
#include "stride/test_support/robot.hpp"
#include "stride/wbc/tsc.hpp"

namespace stride::wbc::testing {

using test_support::robotModel;  // the real URDF, loaded once

inline TscSettings testSettings() {
  TscSettings s = TscSettings::paperDefaults();
  s.safety.qp_dump_dir =
      (std::filesystem::temp_directory_path() / "stride_wbc_test_dumps").string();
  std::filesystem::create_directories(s.safety.qp_dump_dir);
  return s;
}

/// Nominal standing configuration (soles on z = 0) at rest.
inline Eigen::VectorXd standingQ() { return robotModel().nominalConfiguration(); }
inline Eigen::VectorXd zeroV() { return Eigen::VectorXd::Zero(robotModel().nv()); }

/// CoM height above the soles at q (for the standing reference).
inline double comHeightAboveSoles(const TscWorkspace& ws) {
  return ws.data.com.z() - 0.5 * (ws.X_WF[0].translation.z() + ws.X_WF[1].translation.z());
}

}  // namespace stride::wbc::testing
