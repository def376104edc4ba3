// stride-perception-walk: the estimator offline, along a walking robot's path over a scenario's
// terrain (the plant's HeightScanner and terrain, no bus, no walking: tools/walk_scan.hpp), with
// the plane of every stance and landing region against the analytic terrain, as CSV for
// plot_walk.py and for the numbers of docs/perception.md.
//
//   stride-perception-walk [--scenario deploy/scenarios/wave_field_22.yaml]
//                          [--config deploy/config/perception.yaml] [--model plane|quadratic|cubic]
//                          [--x-start 0] [--x-end 3.5] [--dropout P] [--out DIR]
//   /usr/bin/python3 services/perception/tools/plot_walk.py DIR walk.png
//
// DIR/planes.csv: per scan and region: t, role, foot, centre, the estimate's height and normal,
// the plain least-squares plane's (uniform weights over the 7 x 7 foot grid's ±0.12 m square),
// the terrain's, the fit's RMS, support, outliers and normal_std. DIR/map.csv: the fused map at
// the end (known cells). DIR/profile.csv: the terrain under the right foot's line.
// Exit status 2 on bad input, naming it.
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "stride/app/cli.hpp"
#include "stride/app/exit_codes.hpp"
#include "stride/perception/settings.hpp"
#include "stride/plant/scenario.hpp"
#include "walk_scan.hpp"

int main(int argc, char** argv) {
  using namespace stride;
  using namespace stride::perception;
  app::CommandLine cli("stride-perception-walk",
                       "[--scenario FILE] [--config FILE] [--model plane|quadratic|cubic]\n"
                       "                              [--x-start M] [--x-end M] [--dropout P] "
                       "[--out DIR]");
  cli.option("scenario").option("config").option("model").option("x-start").option("x-end");
  cli.option("dropout").option("out");
  if (!cli.parse(argc, argv)) return cli.exitCode();
  const std::string src = STRIDE_SOURCE_DIR;
  const std::string out = cli.value("out", "perception_walk");
  plant::Scenario scenario;
  PerceptionSettings settings;
  walk::WalkSettings w;
  try {
    scenario =
        plant::loadScenario(cli.value("scenario", src + "/deploy/scenarios/wave_field_22.yaml"));
    settings = loadPerceptionSettings(cli.value("config", defaultSettingsPath()));
    if (cli.has("model")) settings.estimator.fit.model = fitModelFromString(*cli.value("model"));
    w.x_start = cli.number("x-start", 0.0);
    w.x_end = cli.number("x-end", 3.5);
    w.scan = scenario.height_scan;
    w.scan.dropout = cli.number("dropout", w.scan.dropout);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stride-perception-walk: %s\n", e.what());
    return app::kExitBadInput;
  }
  std::filesystem::create_directories(out);
  const plant::Terrain terrain(scenario.terrain);
  walk::WalkingScanner scanner(walk::robotModel(), terrain, w);
  TerrainEstimator estimator(settings.estimator);
  // the plain plane of the issue: uniform weights, no robust rejection, the foot grid's square
  EstimatorSettings plain = settings.estimator;
  plain.fit.model = FitModel::kPlane;
  plain.fit.radius = 0.12 * std::sqrt(2.0);
  plain.fit.kernel_sigma = 0.0;
  plain.fit.sigma_model = 0.09;
  plain.fit.misfit_at_radius = 0.0;
  TerrainEstimator plain_estimator(plain);

  std::ofstream planes(std::filesystem::path(out) / "planes.csv");
  planes << "t,role,foot,cx,cy,h,nx,ny,nz,h_plain,nx_plain,ny_plain,nz_plain,h_true,nx_true,"
            "ny_true,nz_true,rms,support,outliers,normal_std,model\n";
  int scans = 0;
  while (scanner.advance()) {
    ++scans;
    const Eigen::Vector2d center =
        scanner.basePosition().head<2>() + Eigen::Vector2d(settings.map_center_ahead, 0.0);
    estimator.fuse(scanner.scan(), center);
    plain_estimator.fuse(scanner.scan(), center);
    const std::int64_t t = scanner.scan().sim_time_ns;
    const int st = scanner.stanceFoot(), sw = scanner.swingFoot();
    for (const Region& r :
         {Region{st, RegionRole::kStance, RegionSource::kKinematics, scanner.soleXY(st)},
          Region{sw, RegionRole::kLanding, RegionSource::kPlan, scanner.nextFoothold()}}) {
      const RegionPlane p = estimator.fitRegion(r, t, settings.estimator.fit.model);
      const RegionPlane q = plain_estimator.fitRegion(r, t, FitModel::kPlane);
      if (!p.fit.valid || !q.fit.valid) continue;
      const Eigen::Vector3d n_true = terrain.normal(r.center.x(), r.center.y());
      char line[512];
      std::snprintf(line, sizeof(line),
                    "%.3f,%s,%d,%.4f,%.4f,%.5f,%.6f,%.6f,%.6f,%.5f,%.6f,%.6f,%.6f,%.5f,%.6f,%.6f,"
                    "%.6f,%.5f,%d,%d,%.5f,%s\n",
                    1e-9 * static_cast<double>(t), toString(r.role), r.foot, r.center.x(),
                    r.center.y(), p.fit.height, p.fit.normal.x(), p.fit.normal.y(),
                    p.fit.normal.z(), q.fit.height, q.fit.normal.x(), q.fit.normal.y(),
                    q.fit.normal.z(), terrain.height(r.center.x(), r.center.y()), n_true.x(),
                    n_true.y(), n_true.z(), p.fit.rms, p.fit.support, p.fit.outliers,
                    p.fit.normal_std, toString(p.fit.model));
      planes << line;
    }
  }
  std::ofstream map_csv(std::filesystem::path(out) / "map.csv");
  map_csv << "x,y,h,sigma,samples,h_true\n";
  const ElevationMap& map = estimator.map();
  for (int ix = map.originX(); ix < map.originX() + map.size(); ++ix)
    for (int iy = map.originY(); iy < map.originY() + map.size(); ++iy) {
      const MapCell& c = map.cell(ix, iy);
      if (!c.known) continue;
      map_csv << c.x << "," << c.y << "," << c.height << "," << std::sqrt(c.variance) << ","
              << c.samples << "," << terrain.height(c.x, c.y) << "\n";
    }
  std::ofstream profile(std::filesystem::path(out) / "profile.csv");
  profile << "x,h\n";
  const double y = scanner.foothold(0).y();
  for (double x = w.x_start - 0.5; x <= w.x_end + 1.0; x += 0.005)
    profile << x << "," << terrain.height(x, y) << "\n";
  std::cerr << "stride-perception-walk: " << scans << " scans over " << scenario.name << ", "
            << toString(settings.estimator.fit.model) << " fit; " << out << "/planes.csv, map.csv, "
            << "profile.csv\n";
  return 0;
}
