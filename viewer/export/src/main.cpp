// stride-view-export: turns a run folder into the replay page's data (docs/viewer.md).
//
//   stride-view-export RUN_DIR [--out FILE] [--rate HZ] [--scenario FILE] [--model URDF]
//   stride-view-export --geometry [--model URDF] [--out FILE]
//
// FILE ending in .js is written as `window.STRIDE_RUN = {...};` (what the page loads over file://,
// where fetch() is not allowed); any other name gets the plain JSON; without --out, JSON on stdout.
// Exit status: 0 written, 2 bad input (the message names the file, the field and the value),
// 1 the output could not be written.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>

#include "stride/model/robot_model.hpp"
#include "stride/viewer/scene_export.hpp"

namespace {

void usage() {
  std::fprintf(stderr,
               "usage: stride-view-export RUN_DIR [--out FILE.js|FILE.json] [--rate HZ]\n"
               "                          [--scenario FILE] [--model URDF]\n"
               "       stride-view-export --geometry [--model URDF] [--out FILE]\n");
}

double parsePositive(const std::string& key, const std::string& text) {
  std::size_t used = 0;
  double x = 0.0;
  try {
    x = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !(x > 0.0) || x > 1e4)
    throw stride::viewer::InputError(key + " = '" + text + "': expected a number in (0, 1e4]");
  return x;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace stride;
  std::string run_dir, out, scenario, model_path;
  bool geometry_only = false;
  viewer::ExportSettings settings;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&](const char* key) -> std::string {
        if (i + 1 >= argc) throw viewer::InputError(std::string(key) + " needs a value");
        return argv[++i];
      };
      if (a == "--out")
        out = value("--out");
      else if (a == "--rate")
        settings.frame_rate_hz = parsePositive("--rate", value("--rate"));
      else if (a == "--scenario")
        scenario = value("--scenario");
      else if (a == "--model")
        model_path = value("--model");
      else if (a == "--geometry")
        geometry_only = true;
      else if (a == "-h" || a == "--help") {
        usage();
        return 0;
      } else if (!a.empty() && a[0] == '-') {
        throw viewer::InputError("unknown option '" + a + "'");
      } else if (run_dir.empty()) {
        run_dir = a;
      } else {
        throw viewer::InputError("unexpected argument '" + a + "' (one RUN_DIR only)");
      }
    }
    if (run_dir.empty() && !geometry_only) {
      usage();
      return 2;
    }
    const model::RobotModel model =
        model::loadRobotModel(model_path.empty() ? model::defaultModelPath() : model_path);
    nlohmann::json doc;
    if (geometry_only) {
      doc = viewer::exportGeometry(model, settings.foot_radius);
    } else {
      doc = viewer::exportRun(viewer::discoverRun(run_dir, scenario), model, settings);
    }
    const std::string text = doc.dump();
    if (out.empty()) {
      std::cout << text << "\n";
      return 0;
    }
    std::ofstream f(out);
    const bool js = out.size() > 3 && out.compare(out.size() - 3, 3, ".js") == 0;
    if (js)
      f << "window.STRIDE_RUN = " << text << ";\n";
    else
      f << text << "\n";
    f.close();
    if (!f) {
      std::fprintf(stderr, "stride-view-export: %s: cannot write the file\n", out.c_str());
      return 1;
    }
    if (!geometry_only)
      std::fprintf(stderr, "stride-view-export: %s: %zu frames at %g Hz from %s\n", out.c_str(),
                   static_cast<std::size_t>(doc["frames"]["count"]), settings.frame_rate_hz,
                   doc["run"]["csv"].get<std::string>().c_str());
    return 0;
  } catch (const viewer::InputError& e) {
    std::fprintf(stderr, "stride-view-export: %s\n", e.what());
    return 2;
  } catch (const model::ModelError& e) {
    std::fprintf(stderr, "stride-view-export: %s\n", e.what());
    return 2;
  }
}
