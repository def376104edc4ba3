// A real plant standing under the joint PD, scanned by its own HeightScanner, with its messages
// made by the plant service's own conversions: what stride-perception receives, without a bus.
#pragma once

#include <memory>

#include "stride/perception/node.hpp"
#include "stride/plant/height_scanner.hpp"
#include "stride/plant/node.hpp"
#include "stride/plant/plant.hpp"
#include "stride/test_support/plant.hpp"
#include "walk_scan.hpp"  // services/perception/tools

namespace stride::perception::testing {

using walk::robotModel;
using walk::WalkingScanner;
using walk::WalkSettings;

inline plant::TerrainSpec wave22() {
  plant::TerrainSpec s;
  s.type = plant::TerrainType::kWaveField;
  s.wave = {0.0386, 0.6, 0.6, 5};
  s.x_min = -2.0;
  s.x_max = 6.0;
  s.y_min = -2.0;
  s.y_max = 2.0;
  return s;
}

class StandingPlant {
 public:
  /// Stands the robot with its base at (base_x, 0) (a trough of the wave at 1.2 m).
  StandingPlant(const plant::TerrainSpec& spec, double base_x,
                const plant::HeightScanSettings& scan = {})
      : terrain_(spec),
        model_(std::make_unique<plant::PlantModel>(robotModel(), plant::PlantSettings{})),
        plant_(std::make_unique<plant::Plant>(*model_, terrain_)),
        scanner_(scan),
        period_ticks_(static_cast<int>(std::lround(1.0 / (scan.rate_hz * 0.001)))) {
    Eigen::VectorXd q = robotModel().nominalConfiguration();
    q(0) = base_x;
    plant_->reset(plant_->placeOnGround(q), Eigen::VectorXd::Zero(robotModel().nv()));
    pd_ = test_support::nominalJointPd(*plant_);
    scan_msg_ = std::make_unique<msg::HeightScan>();
  }

  /// Steps to the next scan time and fills the state and scan messages of that tick.
  void next() {
    for (int k = 0; k < period_ticks_; ++k) plant_->step(pd_);
    plant::writeRobotState(plant_->state(), state_msg_);
    plant::writeHeightScan(scanner_.scan(*plant_), *scan_msg_);
    state_msg_.header.seq = ++seq_;
    scan_msg_->header.seq = seq_;
  }
  const msg::RobotState& state() const { return state_msg_; }
  const msg::HeightScan& scan() const { return *scan_msg_; }
  msg::HeightScan& scan() { return *scan_msg_; }
  const plant::Terrain& terrain() const { return terrain_; }
  const plant::Plant& plant() const { return *plant_; }

 private:
  plant::Terrain terrain_;
  std::unique_ptr<plant::PlantModel> model_;
  std::unique_ptr<plant::Plant> plant_;
  plant::HeightScanner scanner_;
  plant::PlantCommand pd_;
  int period_ticks_;
  msg::RobotState state_msg_{};
  std::unique_ptr<msg::HeightScan> scan_msg_;
  std::uint64_t seq_{0};
};

/// The analytic terrain as the A/B mode's truth.
class AnalyticTruth final : public TerrainTruth {
 public:
  explicit AnalyticTruth(const plant::Terrain& t) : t_(t) {}
  bool hasGround(double x, double y) const override {
    const auto& s = t_.spec();
    return x >= s.x_min && x <= s.x_max && y >= s.y_min && y <= s.y_max;
  }
  double height(double x, double y) const override { return t_.height(x, y); }
  Eigen::Vector3d normal(double x, double y) const override { return t_.normal(x, y); }

 private:
  const plant::Terrain& t_;
};

}  // namespace stride::perception::testing
