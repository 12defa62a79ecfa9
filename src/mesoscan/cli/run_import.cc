#include <CLI/CLI.hpp>
#include <cstdio>

#include "mesoscan/cli/command.h"
#include "mesoscan/cli/options.h"
#include "mesoscan/interop/sofast_import.h"
#include "mesoscan/util/error.h"

namespace mesoscan {

int RunImport(int argc, char** argv) {
  CLI::App app(
      "Turn another system's measurement into a capture folder that "
      "`mesoscan recover` processes with its defaults.",
      "mesoscan import");
  app.require_subcommand(1);
  CLI::App* sofast = app.add_subcommand(
      "sofast",
      "an OpenCSP SOFAST fringe measurement (HDF5) with its calibrations");
  SofastFiles files;
  SofastImportOptions options;
  std::string out;
  bool no_facet_fit = false;
  sofast
      ->add_option("--measurement", files.measurement,
                   "MeasurementSofastFringe file (.h5)")
      ->required();
  sofast->add_option("--camera", files.camera, "Camera file (.h5)")->required();
  sofast
      ->add_option("--display", files.display,
                   "DisplayShape file (.h5): rectangular2D, distorted2D "
                   "or distorted3D")
      ->required();
  sofast
      ->add_option("--orientation", files.orientation,
                   "SpatialOrientation file (.h5)")
      ->required();
  sofast
      ->add_option("--calibration", files.calibration,
                   "ImageCalibration file (.h5): the display response")
      ->required();
  sofast->add_option("--facet", files.facet,
                     "facet definition (.json); without it the mirror is "
                     "undefined: its plane faces the screen-camera bisector");
  sofast->add_option("--out", out, "capture folder to write (new or empty)")
      ->required();
  sofast
      ->add_option("--pixel-mm", options.pixel_pitch_mm,
                   "virtual screen pixel size (mm)")
      ->capture_default_str();
  sofast
      ->add_option("--value-min", options.value_min,
                   "lowest display value the fringes showed; -1: "
                   "SOFAST's rule from the calibration")
      ->capture_default_str();
  sofast->add_flag("--no-facet-fit", no_facet_fit,
                   "keep the expected facet pose (no corner PnP)");
  return RunParsed("import", &app, argc, argv, [&] {
    options.fit_facet = !no_facet_fit;
    const SofastImport import = ImportSofast(files, options);
    WriteSofastCapture(out, import);
    const Eigen::Vector3d n = import.setup.sample.normal;
    std::printf(
        "import sofast: '%s', %zu fringe photos (%d x %d), values %.0f-%.0f, "
        "display %s; sample plane at (%.1f, %.1f, %.1f) mm, normal (%.4f, "
        "%.4f, %.4f)",
        import.name.c_str(), import.patterns.size(), import.setup.camera.width,
        import.setup.camera.height, import.model.phase.value_min,
        import.model.phase.value_max,
        import.setup.screens[0].HasShape() ? "shape measured" : "rectangular",
        import.setup.sample.point.x(), import.setup.sample.point.y(),
        import.setup.sample.point.z(), n.x(), n.y(), n.z());
    if (import.facet_fitted)
      std::printf(" from the facet's corners (%.2f px RMS)",
                  import.reprojection_px);
    std::printf("; wrote %s\n", out.c_str());
    return 0;
  });
}

}  // namespace mesoscan
