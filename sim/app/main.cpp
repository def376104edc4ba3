// stride-sim: the plant, the planner and the whole-body controller in one process, no bus, in
// lockstep (stride/sim/loop.hpp). Writes the plant's CSV log, its events and its JSON summary.
//
//   stride-sim --scenario FILE [--planner mpc|wmg|hlip|none] [--planner-config FILE]
//              [--log-dir DIR] [--duration S]
//              [--tsc FILE] [--mpc FILE] [--gait FILE] [--model URDF] [--trace CSV]
//              [--oracle-disturbance] [--oracle-disturbance-wbc] [--quiet]
//              [--perception FILE] [--perception-ground-truth]
// --perception runs the perception node in the loop, its TerrainEstimate to the MPC (terrain_source
// estimate); --perception-ground-truth the same with the scenario's true terrain (A/B).
// --trace writes one row per control tick (references, wrenches, the observer's estimate and the
// true disturbance); --oracle-disturbance hands the scenario's true push to the MPC instead of the
// observer's estimate, --oracle-disturbance-wbc also to the controller's QP dynamics
// (diagnostics, not controllers).
#include <cstdio>
#include <exception>
#include <string>

#include "stride/app/cli.hpp"
#include "stride/app/exit_codes.hpp"
#include "stride/model/model.hpp"
#include "stride/sim/loop.hpp"

int main(int argc, char** argv) {
  using namespace stride;
  app::CommandLine cli(
      "stride-sim",
      "--scenario FILE [--planner mpc|wmg|hlip|none] [--planner-config FILE]\n"
      "                  [--log-dir DIR] [--duration S]\n"
      "                  [--tsc FILE] [--mpc FILE] [--gait FILE] [--model URDF] [--trace CSV]\n"
      "                  [--oracle-disturbance] [--oracle-disturbance-wbc] [--quiet]\n"
      "                  [--perception FILE] [--perception-ground-truth]");
  cli.option("scenario")
      .option("planner")
      .option("planner-config")
      .option("log-dir")
      .option("duration")
      .option("tsc");
  cli.option("mpc").option("gait").option("model").option("trace").flag("quiet").flag(
      "oracle-disturbance");
  cli.flag("oracle-disturbance-wbc");
  cli.option("perception").flag("perception-ground-truth");  // issue #12: perception in the loop
  if (!cli.parse(argc, argv)) return cli.exitCode();
  sim::LoopOptions options;
  std::unique_ptr<model::RobotModel> robot;
  try {
    if (!cli.has("scenario")) throw app::ConfigError("stride-sim: --scenario is required");
    options.scenario = plant::loadScenario(*cli.value("scenario"));
    if (cli.has("log-dir")) options.scenario.log.folder = *cli.value("log-dir");
    if (cli.has("duration")) options.scenario.duration = cli.seconds("duration", 0.0, true);
    const std::string planner = cli.value("planner", "mpc");
    bool known = false;
    for (const sim::Planner p :
         {sim::Planner::kMpc, sim::Planner::kWmg, sim::Planner::kHlip, sim::Planner::kNone}) {
      if (planner == sim::toString(p)) {
        options.planner = p;
        known = true;
      }
    }
    if (!known)
      throw app::ConfigError("stride-sim: --planner = '" + planner +
                             "': expected mpc, wmg, hlip or none");
    options.baseline_config = cli.value("planner-config", "");
    options.tsc = wbc::loadTscSettings(cli.value("tsc", app::configPath("tsc.yaml")));
    options.mpc = mpc::loadMpcSettings(cli.value("mpc", app::configPath("mpc.yaml")));
    options.gait =
        interface::loadGaitSettings(cli.value("gait", interface::defaultGaitConfigPath()));
    // perception (issue #12): --perception FILE (perception.yaml) or --perception-ground-truth
    options.perception = cli.has("perception") || cli.has("perception-ground-truth");
    options.perception_ground_truth = cli.has("perception-ground-truth");
    if (options.perception) {
      options.perception_settings = perception::loadPerceptionSettings(
          cli.value("perception", app::configPath("perception.yaml")));
      options.mpc.terrain_source = mpc::TerrainSource::kEstimate;
    }
    robot = std::make_unique<model::RobotModel>(
        model::loadRobotModel(cli.value("model", model::defaultModelPath())));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stride-sim: %s\n", e.what());
    return app::kExitBadInput;
  }
  options.quiet = cli.has("quiet");
  options.trace_path = cli.value("trace", "");
  options.oracle_disturbance = cli.has("oracle-disturbance");
  options.oracle_disturbance_wbc = cli.has("oracle-disturbance-wbc");
  try {
    const sim::LoopResult r = sim::runLoop(options, *robot);
    std::fprintf(stderr,
                 "stride-sim: %s: sim %.3f s in %.3f s wall (x%.2f), fell %s, steps %llu, "
                 "wbc QP failures %llu, planner failures %llu, summary %s\n",
                 options.scenario.name.c_str(), r.summary.sim_time, r.wall_seconds,
                 r.summary.sim_time / std::max(1e-9, r.wall_seconds), r.summary.fell ? "yes" : "no",
                 static_cast<unsigned long long>(r.summary.steps),
                 static_cast<unsigned long long>(r.wbc_qp_failures),
                 static_cast<unsigned long long>(r.mpc_solver_failures), r.summary_path.c_str());
    return app::kExitOk;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stride-sim: %s\n", e.what());
    return app::kExitFailure;
  }
}
