#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>

#include "mesoscan/cli/command.h"
#include "mesoscan/cli/options.h"
#include "mesoscan/evaluation/setup_figure.h"
#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/geometry/tilt_range.h"
#include "mesoscan/util/error.h"

namespace mesoscan {

int RunSetup(int argc, char** argv) {
  CLI::App app("Write setup.json for a measured setup.", "mesoscan setup");
  app.require_subcommand(1);
  CLI::App* two =
      app.add_subcommand("two-screen",
                         "two side-by-side screens facing the sample, camera "
                         "in the gap (thesis fig. 5.1b-c)");
  TwoScreenOptions o;
  std::string out, camera = "640x480", screen = "1920x1080";
  two->add_option("--out", out, "setup.json to write")->required();
  two->add_option("--camera-px", camera, "camera image size")
      ->capture_default_str();
  two->add_option("--fov-mm", o.field_of_view_mm,
                  "width of the sample area the camera sees")
      ->capture_default_str();
  two->add_option("--distance-mm", o.distance_mm,
                  "camera centre to sample plane")
      ->capture_default_str();
  two->add_option("--gap-mm", o.gap_mm, "between the screens' inner edges")
      ->capture_default_str();
  two->add_option("--screen-px", screen, "each screen's resolution")
      ->capture_default_str();
  two->add_option("--pitch-mm", o.pixel_pitch_mm, "screen pixel pitch")
      ->capture_default_str();
  two->add_option("--screen-offset-mm", o.screen_offset_mm,
                  "screen plane z (negative: behind the lens)")
      ->capture_default_str();
  std::string two_tilt = "auto";
  two->add_option("--sample-tilt-deg", two_tilt,
                  "the sample on a wedge, turned toward the left screen; "
                  "auto: the tilt that puts the flat base's reflection on "
                  "the left screen's middle; 0: the thesis's parallel sample")
      ->capture_default_str();
  two->add_option("--camera-pitch-deg", o.camera_pitch_deg,
                  "the camera turned toward the left screen")
      ->capture_default_str();
  CLI::App* above = app.add_subcommand(
      "camera-above-screen",
      "a webcam on top of one screen, sample in front (thesis fig. 5.1a)");
  CameraAboveScreenOptions a;
  std::string a_out, a_camera = "1280x720", a_screen = "1920x1080";
  above->add_option("--out", a_out, "setup.json to write")->required();
  above->add_option("--camera-px", a_camera, "camera image size")
      ->capture_default_str();
  above
      ->add_option("--fov-mm", a.field_of_view_mm,
                   "width of the sample area the camera sees")
      ->capture_default_str();
  above
      ->add_option("--distance-mm", a.distance_mm,
                   "screen plane to sample plane")
      ->capture_default_str();
  above
      ->add_option("--sample-below-mm", a.sample_below_mm,
                   "sample centre below the camera")
      ->capture_default_str();
  above
      ->add_option("--screen-gap-mm", a.screen_gap_mm,
                   "camera above the screen's top edge")
      ->capture_default_str();
  above->add_option("--screen-px", a_screen, "screen resolution")
      ->capture_default_str();
  above->add_option("--pitch-mm", a.pixel_pitch_mm, "screen pixel pitch")
      ->capture_default_str();
  std::string above_tilt = "auto";
  above
      ->add_option("--sample-tilt-deg", above_tilt,
                   "a laptop's screen leaning back over the sample on the "
                   "desk: the sample's tilt toward the screen; auto: the "
                   "tilt that puts the flat base's reflection on the "
                   "screen's middle; 0: the thesis's parallel sample")
      ->capture_default_str();
  above->add_option("--camera-pitch-deg", a.camera_pitch_deg,
                    "the camera's downward pitch (default: aimed at the "
                    "sample centre, --sample-below-mm)");
  return RunParsed("setup", &app, argc, argv, [&] {
    Setup setup;
    std::string path;
    if (*above) {
      ParseSize(a_camera, "--camera-px", &a.camera_width, &a.camera_height);
      ParseSize(a_screen, "--screen-px", &a.screen_width_px,
                &a.screen_height_px);
      a.sample_tilt_deg = SampleTiltOf(above_tilt, a);
      setup = MakeCameraAboveScreenSetup(a);
      path = a_out;
    } else {
      ParseSize(camera, "--camera-px", &o.camera_width, &o.camera_height);
      ParseSize(screen, "--screen-px", &o.screen_width_px, &o.screen_height_px);
      o.sample_tilt_deg = SampleTiltOf(two_tilt, o);
      setup = MakeTwoScreenSetup(o);
      path = out;
    }
    const TiltReport report = MeasurableTilts(setup, TiltRangeOptions(), path);
    WriteSetup(path, setup, &report);
    const std::filesystem::path picture =
        std::filesystem::path(path).replace_extension(".png");
    WriteSetupFigure(picture, setup, report);
    std::printf("%s", FormatTiltReport(report).c_str());
    for (const std::string& w : report.warnings)
      std::fprintf(stderr, "setup: warning: %s\n", w.c_str());
    std::printf("sample tilt %.1f deg; wrote %s and %s\n",
                *above ? a.sample_tilt_deg : o.sample_tilt_deg, path.c_str(),
                picture.string().c_str());
    return 0;
  });
}

}  // namespace mesoscan
