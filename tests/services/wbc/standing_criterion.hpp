// The standing tests' criterion, one function used by the tests of the real controller and by the
// regression check that a joint PD on the nominal posture fails it (issue #19: a criterion that
// accepts the stand-in cannot tell the task-space controller from a PD).
#pragma once

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace stride::wbc::testing {

/// Bounds on a lockstep standing run's summary (deploy/scenarios/stand_flat.yaml or stand_30s.yaml,
/// 3 s from the nominal posture). Measured with the real controller, the same to the last digit in
/// process and over DDS on both vendors, and under 4 busy loops: max |pitch| 7.2e-3 rad (at
/// 0.2 s, while the standing reference moves the CoM over the centre of the heel/toe points) and
/// 4.7e-3 rad after 1 s, max |roll| 9.2e-5 rad, torso 1.2 mm below its start at the lowest, CoM
/// drift 0.0207 m and base drift 0.0245 m (the reference's shift, about 2.1 cm back). The plant's
/// joint PD on the nominal posture (kp 400, kd 8) stands too, but pitches 0.0325 rad (0.029
/// after 1 s), rolls 4.7e-4 rad and sinks 4.7 mm; it is refused on each of those.
struct StandingBounds {
  double max_abs_pitch_rad{0.015};           // 2.1x the measured 7.2e-3 (the PD: 0.0325)
  double max_abs_pitch_after_1s_rad{0.010};  // 2.1x the measured 4.7e-3 (the PD: 0.029)
  double max_abs_roll_rad{2e-4};             // 2.2x the measured 9.2e-5 (the PD: 4.7e-4)
  double max_torso_sink_m{0.0025};           // below the start; 2.1x the measured 1.2 mm (PD: 4.7)
  double max_com_drift_m{0.025};             // the reference's planned 2.07 cm shift, + 4 mm
  double max_base_drift_m{0.03};             // measured 0.0245 (the same shift)
};

/// Whether a lockstep run's summary shows the robot standing as the task-space controller holds
/// it; the message lists every quantity against its bound.
inline ::testing::AssertionResult standsLikeTheController(const nlohmann::json& summary,
                                                          const StandingBounds& b = {}) {
  if (summary.is_null()) return ::testing::AssertionFailure() << "no summary";
  std::ostringstream why;
  bool ok = true;
  auto check = [&](bool pass, const std::string& what, double value, double bound) {
    why << (pass ? "" : "FAILED ") << what << " " << value << " (bound " << bound << "); ";
    ok = ok && pass;
  };
  const bool fell = summary["fell"].get<bool>();
  why << (fell ? "FAILED fell; " : "");
  ok = ok && !fell && summary["end_reason"].get<std::string>() == "duration";
  why << "end " << summary["end_reason"].get<std::string>() << "; ";
  const double pitch = summary["max_abs_pitch_rad"].get<double>();
  const double pitch_1s = summary["max_abs_pitch_after_1s_rad"].get<double>();
  const double roll = summary["max_abs_roll_rad"].get<double>();
  const double sink =
      summary["initial_torso_height_m"].get<double>() - summary["min_torso_height_m"].get<double>();
  const double com = summary["max_com_drift_m"].get<double>();
  const double base = summary["max_base_drift_m"].get<double>();
  check(pitch <= b.max_abs_pitch_rad, "max |pitch| (rad)", pitch, b.max_abs_pitch_rad);
  check(pitch_1s <= b.max_abs_pitch_after_1s_rad, "max |pitch| after 1 s (rad)", pitch_1s,
        b.max_abs_pitch_after_1s_rad);
  check(roll <= b.max_abs_roll_rad, "max |roll| (rad)", roll, b.max_abs_roll_rad);
  check(sink <= b.max_torso_sink_m, "torso sink below its start (m)", sink, b.max_torso_sink_m);
  check(com <= b.max_com_drift_m, "max CoM drift (m)", com, b.max_com_drift_m);
  check(base <= b.max_base_drift_m, "max base drift (m)", base, b.max_base_drift_m);
  return ok ? ::testing::AssertionSuccess() << why.str()
            : ::testing::AssertionFailure() << why.str();
}

}  // namespace stride::wbc::testing
