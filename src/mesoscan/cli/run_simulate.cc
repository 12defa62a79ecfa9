#include <CLI/CLI.hpp>
#include <cstdio>

#include "mesoscan/cli/command.h"
#include "mesoscan/cli/options.h"
#include "mesoscan/illumination/model_io.h"
#include "mesoscan/simulation/simulated_capture.h"
#include "mesoscan/util/error.h"

namespace mesoscan {

int RunSimulate(int argc, char** argv) {
  CLI::App app(
      "Render a capture folder (manifest.json, images in pattern order, "
      "black/white "
      "frames, ground truth) of a sample lit by a model's patterns.",
      "mesoscan simulate");
  std::string setup_path, model_path, out, sample = "coin", normal_map,
                                           height_map;
  double mm_per_pixel = 0.05, mm_per_unit = 1.0;
  SimulateOptions options;
  bool no_black_white = false;
  app.add_option("--setup", setup_path, "setup.json")->required();
  app.add_option("--model", model_path, "model XML")->required();
  app.add_option("--out", out, "capture folder to write")->required();
  app.add_option("--sample", sample, "built-in sample: wall, bumps, coin, flat")
      ->capture_default_str();
  app.add_option("--normal-map", normal_map,
                 "sample from a normal-map PNG (eq. 5.11)");
  app.add_option("--height-map", height_map,
                 "sample from a height map (.npy or 16-bit PNG)");
  app.add_option("--mm-per-pixel", mm_per_pixel,
                 "map pixel size on the sample plane")
      ->capture_default_str();
  app.add_option("--mm-per-unit", mm_per_unit, "height map: mm per stored unit")
      ->capture_default_str();
  app.add_flag("--single", options.single_sources,
               "one image per light (the original technique)");
  app.add_flag("--screen-images", options.screen_images,
               "render the pattern images as the screens show them (area "
               "emitter); always for PHASESHIFT models");
  app.add_flag("--no-black-white", no_black_white,
               "skip black.png and white.png");
  AddRenderOptions(&app, &options.render);
  return RunParsed("simulate", &app, argc, argv, [&] {
    options.black_white = !no_black_white;
    Require(normal_map.empty() || height_map.empty(),
            "--normal-map/--height-map", "give one, not both");
    const Setup setup = ReadSetup(setup_path);
    const Model model = ReadModel(model_path);
    std::unique_ptr<Sample> s;
    if (!normal_map.empty())
      s = LoadNormalMapSample(normal_map, mm_per_pixel);
    else if (!height_map.empty())
      s = LoadHeightMapSample(height_map, mm_per_pixel, mm_per_unit);
    else
      s = MakeBuiltInSample(sample);
    const int images = WriteSimulatedCapture(out, setup, model, *s, options);
    std::printf("wrote %d images of %dx%d to %s\n", images, setup.camera.width,
                setup.camera.height, out.c_str());
    return 0;
  });
}

}  // namespace mesoscan
