// Settings of stride-perception (deploy/config/perception.yaml; docs/perception.md lists every
// key), read with the one YAML reader (stride/app/config.hpp). A bad file throws SettingsError
// (app::ConfigError) with one line naming the file, the line, the key and the value:
// "perception.yaml:7: map.sigma_m = 'abc': not a number". Unknown keys are errors too.
#pragma once

#include <string>

#include "stride/app/config.hpp"
#include "stride/perception/terrain_estimator.hpp"
#include "stride/perception/terrain_planes.hpp"

namespace stride::perception {

using SettingsError = app::ConfigError;

/// Where the landing region goes when no fresh LocomotionPlan names the next footstep: the other
/// foot's sole + R_z(yaw) (step_length, ±step_width), the sign towards the stepping foot's side.
struct LandingSettings {
  double step_length{0.15};     // m ahead of the stance foot (0.4 m/s × T_st 0.38 s)
  double step_width{0.20};      // m lateral spacing (mpc.yaml step_width)
  double plan_timeout_s{0.25};  // s of sim time: an older LocomotionPlan is not used
};

struct HealthSettings {
  double scan_stale_s{0.25};   // no HeightScan for this long (wall, or sim behind RobotState)
  double state_stale_s{0.25};  // no RobotState for this long (wall; not in lockstep)
  double period_s{1.0};        // ServiceHealth period (also sent on every mode change)
};

struct PerceptionSettings {
  EstimatorSettings estimator{};
  double map_center_ahead{0.30};  // m: the map window is centred this far ahead of the torso
  LandingSettings landing{};
  HealthSettings health{};
};

/// Throws SettingsError naming the file, line, key and value.
PerceptionSettings loadPerceptionSettings(const std::string& path);
/// The same from YAML text; source_name stands for the file in messages.
PerceptionSettings parsePerceptionSettings(const std::string& yaml_text,
                                           const std::string& source_name = "<string>");

/// app::configPath("perception.yaml"): $STRIDE_CONFIG_DIR, else deploy/config of the source tree.
std::string defaultSettingsPath();

}  // namespace stride::perception
