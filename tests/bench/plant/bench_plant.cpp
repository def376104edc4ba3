// Plant step time on the real URDF: standing under the joint PD on flat ground and in a trough of
// the wave field (heightfield contacts), with both ODE steppers. The counter real_time_factor is
// sim seconds per CPU second (target >= 10 at 1 kHz). Also the height scan (25 Hz) on its own.
#include <benchmark/benchmark.h>

#include "stride/model/model.hpp"
#include "stride/plant/height_scanner.hpp"
#include "stride/plant/plant.hpp"
#include "stride/test_support/plant.hpp"
#include "stride/test_support/robot.hpp"

namespace {

using namespace stride;
using test_support::robotModel;

plant::TerrainSpec terrainSpec(bool wave) {
  plant::TerrainSpec t;
  if (wave) {
    t.type = plant::TerrainType::kWaveField;
    t.wave = {0.05, 0.6, 0.6, 8};
    t.x_min = -2.0;
    t.x_max = 8.0;
    t.y_min = -2.0;
    t.y_max = 2.0;
  }
  return t;
}

// state.range(0): 0 world_step, else quick_step with that many sweeps (40: the default);
// range(1): 1 = standing in a trough of the wave field
void BM_PlantStepStanding(benchmark::State& state) {
  plant::PlantSettings settings;
  settings.step_method =
      state.range(0) > 0 ? plant::StepMethod::kQuickStep : plant::StepMethod::kWorldStep;
  if (state.range(0) > 0) settings.quickstep_iterations = static_cast<int>(state.range(0));
  const bool wave = state.range(1) != 0;
  const plant::PlantModel pm(robotModel(), settings);
  const plant::Terrain terrain(terrainSpec(wave));
  plant::Plant plant(pm, terrain);
  Eigen::VectorXd q = robotModel().nominalConfiguration();
  if (wave) q(0) = 1.2;  // a trough: both flanks under each foot
  plant.reset(plant.placeOnGround(q), Eigen::VectorXd::Zero(robotModel().nv()));
  const plant::PlantCommand cmd = test_support::nominalJointPd(plant);
  for (int k = 0; k < 500; ++k) plant.step(cmd);  // settle on the ground
  for (auto _ : state) {
    const plant::PlantState& s = plant.step(cmd);
    benchmark::DoNotOptimize(s.q.data());
  }
  if (!(plant.state().feet[0].in_contact && plant.state().feet[1].in_contact))
    state.SkipWithError("the robot is not standing");
  state.counters["real_time_factor"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * settings.dt, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PlantStepStanding)
    ->ArgNames({"quickstep_iters", "wave"})
    ->Args({0, 0})
    ->Args({20, 0})
    ->Args({40, 0})
    ->Args({0, 1})
    ->Args({20, 1})
    ->Args({40, 1})
    ->Unit(benchmark::kMicrosecond);

void BM_HeightScan(benchmark::State& state) {
  const plant::PlantModel pm(robotModel(), plant::PlantSettings{});
  const plant::Terrain terrain(terrainSpec(true));
  const plant::Plant plant(pm, terrain);
  plant::HeightScanner scanner(plant::HeightScanSettings{});
  for (auto _ : state) benchmark::DoNotOptimize(scanner.scan(plant).sample_count);
  state.counters["rays"] = scanner.samplesPerScan();
}
BENCHMARK(BM_HeightScan)->Unit(benchmark::kMicrosecond);

}  // namespace
