#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <thread>

#include "mesoscan/acquisition/display_check.h"
#include "mesoscan/acquisition/rig.h"
#include "mesoscan/cli/command.h"
#include "mesoscan/cli/options.h"
#include "mesoscan/illumination/model_io.h"
#include "mesoscan/illumination/patterns.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/util/error.h"

namespace mesoscan {

int RunDisplay(int argc, char** argv) {
  CLI::App app(
      "Show a test chart or one pattern full screen on the setup's "
      "monitors (check the 1:1 mapping, aim the camera, focus), or list "
      "the monitors. Escape or q closes.",
      "mesoscan display");
  std::string setup_path, chart = "ids", model_path, image_path, screen_name;
  int pattern = -1;
  double seconds = 0;
  bool list = false;
  RigOptions rig_options;
  RigFlags rig_flags;
  app.add_flag("--list", list, "list the monitors SDL sees and exit");
  app.add_option("--setup", setup_path, "setup.json");
  app.add_option("--chart", chart,
                 "ids | checker | ramp | white | black | grey:V")
      ->capture_default_str();
  app.add_option("--model", model_path, "model XML (with --pattern)");
  app.add_option("--pattern", pattern, "show this pattern of --model");
  app.add_option("--image", image_path,
                 "show this image (e.g. calibrate screen-pattern's "
                 "screen-board.png), of the screen's exact size");
  app.add_option("--screen", screen_name,
                 "with --image: the screen to show it on (others black; "
                 "default: every screen)");
  app.add_option("--seconds", seconds, "close after this long (0: on a key)")
      ->capture_default_str();
  AddRigOptions(&app, &rig_options, &rig_flags, false);
  return RunParsed("display", &app, argc, argv, [&] {
    if (list) {
      for (const MonitorInfo& m : ListMonitors())
        std::printf("monitor %d: %dx%d at (%d,%d) %s\n", m.index, m.width,
                    m.height, m.x, m.y, m.name.c_str());
      return 0;
    }
    Require(!setup_path.empty(), "--setup", "is required (or --list)");
    Require(seconds >= 0, "--seconds", "must be >= 0");
    Require((pattern >= 0) == !model_path.empty(), "--pattern",
            "give both --model and --pattern, or neither");
    Require(image_path.empty() || pattern < 0, "--image",
            "give --image or --pattern, not both");
    Require(screen_name.empty() || !image_path.empty(), "--screen",
            "only goes with --image");
    FinishRigOptions(rig_flags, &rig_options);
    const Setup setup = ReadSetup(setup_path);
    std::vector<Plane<uint8_t>> images;
    if (pattern >= 0) {
      const Model model = ReadModel(model_path);
      Require(pattern < model.num_patterns(), "--pattern",
              std::to_string(pattern) + " is not below the model's " +
                  std::to_string(model.num_patterns()) + " patterns");
      const std::optional<LightGrid> grid = LightGridOf(model, setup);
      images =
          RenderPatternScreens(model, grid ? &*grid : nullptr, setup, pattern);
    } else if (!image_path.empty()) {
      const Plane<uint8_t> image = ReadGray8(image_path);
      bool found = screen_name.empty();
      for (const Screen& sc : setup.screens) {
        const bool here = screen_name.empty() || sc.name == screen_name;
        found = found || here;
        if (here)
          Require(
              image.width() == sc.width_px && image.height() == sc.height_px,
              image_path,
              "is " + std::to_string(image.width()) + "x" +
                  std::to_string(image.height()) + " but screen '" + sc.name +
                  "' is " + std::to_string(sc.width_px) + "x" +
                  std::to_string(sc.height_px) + " (shown 1:1, never scaled)");
        images.push_back(here ? image.Clone()
                              : Plane<uint8_t>(sc.width_px, sc.height_px, 0));
      }
      Require(found, "--screen", "'" + screen_name + "' is not in the setup");
    } else {
      images = TestChart(setup, chart);
    }
    SdlDisplay display(setup, rig_options.sdl);
    display.Show(images);
    std::printf("%s\n", display.Describe().c_str());
    const auto until = std::chrono::steady_clock::now() +
                       std::chrono::duration<double>(seconds);
    while (!display.StopRequested() &&
           (seconds == 0 || std::chrono::steady_clock::now() < until))
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    return 0;
  });
}

int RunMeasureDisplay(int argc, char** argv) {
  CLI::App app(
      "Measure the display through the camera, with a mirror (or the "
      "sample) reflecting the screens: the settle time after a pattern "
      "change, and the response curve (black level, gamma) into "
      "display.json, for `capture --display-profile` and `model create "
      "--display-profile`.",
      "mesoscan measure-display");
  std::string setup_path, out = "display.json";
  DisplayCheckOptions options;
  RigOptions rig_options;
  RigFlags rig_flags;
  app.add_option("--setup", setup_path, "setup.json")->required();
  app.add_option("--out", out, "display profile")->capture_default_str();
  bool save_response = false;
  app.add_flag("--save-response", save_response,
               "also store the response in setup.json (display_response), "
               "for models made with `model create --linear`");
  app.add_option("--levels", options.levels, "grey levels measured")
      ->capture_default_str();
  app.add_option("--average", options.average, "photos per level")
      ->capture_default_str();
  AddRigOptions(&app, &rig_options, &rig_flags, true);
  return RunParsed("measure-display", &app, argc, argv, [&] {
    options.Check();
    FinishRigOptions(rig_flags, &rig_options);
    const Setup setup = ReadSetup(setup_path);
    Rig rig(setup, rig_options);
    const std::chrono::milliseconds settle =
        MeasureSettle(rig.display(), rig.camera(), setup, options);
    DisplayProfile profile =
        MeasureResponse(rig.display(), rig.camera(), setup, settle, options);
    profile.settle_ms = static_cast<int>(settle.count());
    WriteDisplayProfile(out, profile);
    if (save_response) {
      Setup with = setup;
      with.response.values.assign(profile.levels.begin(), profile.levels.end());
      with.response.light = profile.response;
      with.response.Check("measure-display: the measured response");
      WriteSetup(setup_path, with);
      std::printf("stored the response in %s\n", setup_path.c_str());
    }
    std::printf(
        "settle %d ms, gamma %.3f, black/white %.4f over %ld camera pixels "
        "-> %s\n",
        profile.settle_ms, profile.gamma, profile.black_to_white,
        profile.pixels, out.c_str());
    return 0;
  });
}

}  // namespace mesoscan
