// The plant's height scanner driven along a walking robot's path, without walking: the robot's
// configuration is set (Plant::reset) at each scan time so that the base moves at `speed` along +x
// and the feet follow a fixed-timing gait (right foot first): the stance foot stays on its
// foothold, the swing foot moves from the previous foothold to the next one, footholds `speed ·
// step_time` apart along x. The feet are placed by the hip pitch joints (solved on the model's
// kinematics), so the foot grids of the scan are where a walking robot's would be: a stance
// foot's grid stands still, the swing foot's sweeps forward, the grid ahead of the torso moves
// with the base. The scanner is the plant's own HeightScanner with its seeded noise and dropout.
// Used by stride-perception-walk, the accuracy tests and bench_perception.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <memory>

#include "stride/model/algorithms.hpp"
#include "stride/model/model.hpp"
#include "stride/perception/terrain_estimator.hpp"
#include "stride/plant/height_scanner.hpp"
#include "stride/plant/plant.hpp"

namespace stride::perception::walk {

inline const model::RobotModel& robotModel() {
  static const model::RobotModel robot = model::loadRobotModel(model::defaultModelPath());
  return robot;
}

struct WalkSettings {
  double x_start{0.0};     // first foothold of the right foot (sole x), m
  double x_end{3.0};       // the walk ends when the base passes this x
  double y{0.0};           // lateral offset of the path
  double speed{0.4};       // m/s
  double step_time{0.38};  // T_st, s
  plant::HeightScanSettings scan{};
};

class WalkingScanner {
 public:
  WalkingScanner(const model::RobotModel& robot, const plant::Terrain& terrain,
                 const WalkSettings& settings)
      : robot_(robot),
        data_(robot),
        settings_(settings),
        plant_model_(std::make_unique<plant::PlantModel>(robot, plant::PlantSettings{})),
        plant_(std::make_unique<plant::Plant>(*plant_model_, terrain)),
        scanner_(settings.scan),
        terrain_(terrain) {
    q_nominal_ = robot.nominalConfiguration();
    hip_[0] = 7 + robot.jointIndex("right_hip_pitch");
    hip_[1] = 7 + robot.jointIndex("left_hip_pitch");
    model::forwardKinematics(robot_, data_, q_nominal_);
    for (int f = 0; f < 2; ++f) {
      const Eigen::Vector3d p = solePosition(f);
      sole_offset_[f] = p.head<2>() - q_nominal_.head<2>();
    }
    samples_.fill(ScanSample{});
  }

  double stepLength() const { return settings_.speed * settings_.step_time; }
  double time() const { return t_; }
  int step() const { return static_cast<int>(std::floor(t_ / settings_.step_time)); }
  int stanceFoot() const { return step() % 2; }  // right (0) first
  int swingFoot() const { return 1 - stanceFoot(); }
  /// Foothold k (sole x, y) of foot k % 2.
  Eigen::Vector2d foothold(int k) const {
    return {settings_.x_start + k * stepLength(), settings_.y + sole_offset_[k % 2].y()};
  }
  Eigen::Vector2d nextFoothold() const { return foothold(step() + 1); }
  Eigen::Vector2d soleXY(int foot) const { return sole_[foot]; }
  Eigen::Vector3d basePosition() const { return q_.head<3>(); }
  const plant::Plant& plant() const { return *plant_; }

  /// Moves to the next scan time and scans; false once the base has passed x_end.
  bool advance() {
    t_ = scans_ / settings_.scan.rate_hz;
    ++scans_;
    const double base_x = settings_.x_start + settings_.speed * (t_ - 0.5 * settings_.step_time);
    if (base_x > settings_.x_end) return false;
    pose(base_x);
    const plant::HeightScanData& d = scanner_.scan(*plant_);
    view_.sim_time_ns = static_cast<std::int64_t>(std::llround(t_ * 1e9));
    view_.sensor_position = d.sensor_position;
    view_.count = d.sample_count;
    for (int i = 0; i < d.sample_count; ++i) {
      samples_[static_cast<std::size_t>(i)].position = d.position[static_cast<std::size_t>(i)];
      samples_[static_cast<std::size_t>(i)].valid = d.valid[static_cast<std::size_t>(i)];
    }
    view_.samples = samples_.data();
    return true;
  }
  const ScanView& scan() const { return view_; }
  const plant::HeightScanData& rawScan() const { return scanner_.last(); }

 private:
  Eigen::Vector3d solePosition(int foot) {
    return model::framePlacement(robot_, data_, robot_.footFrame(static_cast<model::Foot>(foot)))
        .translation;
  }

  void pose(double base_x) {
    const int k = step();
    const double phase = t_ / settings_.step_time - k;  // in [0, 1)
    Eigen::Vector2d target[2];
    target[stanceFoot()] = foothold(k);
    const Eigen::Vector2d from = foothold(k - 1), to = foothold(k + 1);
    const double s = 0.5 * (1.0 - std::cos(M_PI * phase));
    target[swingFoot()] = from + s * (to - from);
    q_ = q_nominal_;
    q_(0) = base_x;
    q_(1) = settings_.y;
    // hip pitch per leg by a secant iteration on the sole's x (the legs are independent)
    double d0[2] = {0.0, 0.0}, d1[2] = {0.1, 0.1}, e0[2], e1[2];
    auto errorAt = [&](const double delta[2], double err[2]) {
      for (int f = 0; f < 2; ++f) q_(hip_[f]) = q_nominal_(hip_[f]) + delta[f];
      model::forwardKinematics(robot_, data_, q_);
      for (int f = 0; f < 2; ++f) err[f] = solePosition(f).x() - target[f].x();
    };
    errorAt(d0, e0);
    for (int it = 0; it < 8; ++it) {
      errorAt(d1, e1);
      bool done = true;
      for (int f = 0; f < 2; ++f) {
        const double slope = (e1[f] - e0[f]) / (d1[f] - d0[f]);
        d0[f] = d1[f];
        e0[f] = e1[f];
        if (std::abs(e1[f]) > 1e-5 && std::abs(slope) > 1e-9) {
          d1[f] -= e1[f] / slope;
          done = false;
        }
      }
      if (done) break;
    }
    errorAt(d1, e1);
    // stand the base at its nominal height over the higher foot (the rays do not care)
    double ground = -1e9;
    for (int f = 0; f < 2; ++f) {
      const Eigen::Vector3d p = solePosition(f);
      ground = std::max(ground, terrain_.height(p.x(), p.y()) - p.z() + q_(2));
    }
    q_(2) = ground;
    model::forwardKinematics(robot_, data_, q_);
    for (int f = 0; f < 2; ++f) sole_[f] = solePosition(f).head<2>();
    plant_->reset(q_, Eigen::VectorXd::Zero(robot_.nv()));
  }

  const model::RobotModel& robot_;
  model::RobotData data_;
  WalkSettings settings_;
  std::unique_ptr<plant::PlantModel> plant_model_;
  std::unique_ptr<plant::Plant> plant_;
  plant::HeightScanner scanner_;
  const plant::Terrain& terrain_;
  Eigen::VectorXd q_nominal_, q_;
  int hip_[2]{};
  Eigen::Vector2d sole_offset_[2];
  Eigen::Vector2d sole_[2];
  double t_{0.0};
  int scans_{0};
  std::array<ScanSample, kMaxScanSamples> samples_{};
  ScanView view_{};
};

}  // namespace stride::perception::walk
