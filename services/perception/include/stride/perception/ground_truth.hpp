// The A/B mode's ground truth: the plant's analytic terrain (from the scenario file) behind the
// estimator's TerrainTruth interface: stride-perception --ground-truth and stride-sim
// --perception-ground-truth. Header only; its user links stride::plant.
#pragma once

#include "stride/perception/terrain_estimator.hpp"
#include "stride/plant/terrain.hpp"

namespace stride::perception {

class PlantTerrainTruth final : public TerrainTruth {
 public:
  explicit PlantTerrainTruth(plant::TerrainSpec spec) : terrain_(std::move(spec)) {}
  bool hasGround(double x, double y) const override {
    const plant::TerrainSpec& s = terrain_.spec();
    return terrain_.isFlat() || (x >= s.x_min && x <= s.x_max && y >= s.y_min && y <= s.y_max);
  }
  double height(double x, double y) const override { return terrain_.height(x, y); }
  Eigen::Vector3d normal(double x, double y) const override { return terrain_.normal(x, y); }
  const plant::Terrain& terrain() const { return terrain_; }

 private:
  plant::Terrain terrain_;
};

}  // namespace stride::perception
