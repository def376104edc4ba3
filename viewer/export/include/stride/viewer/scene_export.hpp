// Turns a run folder into what the replay page draws (docs/viewer.md, "What the page receives"):
// the robot's geometry from stride's URDF, one pose per body per frame from common/model's forward
// kinematics (the page never computes kinematics), the terrain sampled from the scenario, the
// signals of the linked plots, and the footholds.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "stride/model/robot_model.hpp"
#include "stride/viewer/run_log.hpp"

namespace stride::viewer {

struct ExportSettings {
  double frame_rate_hz{100.0};  // frames (poses and plot samples) per second of sim time
  double terrain_step{0.05};    // m between drawn terrain samples (capped at 400 per axis)
  double foot_radius{0.005};    // m, the line foot's capsule (the scenario's physics.foot_radius)
};

/// Frame k shows CSV row `frameRows()[k]`: the first row at or after k / frame_rate_hz (no
/// interpolation, so what is drawn is a logged state). The last row is always a frame.
std::vector<std::size_t> selectFrameRows(const std::vector<double>& time, double frame_rate_hz);

/// The whole document (format "stride-view/1"). Throws InputError for bad input (a missing
/// required column, a non-finite base pose, a bad optional file), naming the file and the field.
nlohmann::json exportRun(const RunFiles& run, const model::RobotModel& model,
                         const ExportSettings& settings);

/// The robot's drawable geometry alone (bodies, shapes, bones, line feet), in body frames.
nlohmann::json exportGeometry(const model::RobotModel& model, double foot_radius);

}  // namespace stride::viewer
