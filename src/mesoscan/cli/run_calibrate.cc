#include <CLI/CLI.hpp>
#include <cstdio>

#include "mesoscan/calibration/camera_calibration.h"
#include "mesoscan/cli/command.h"
#include "mesoscan/cli/options.h"
#include "mesoscan/geometry/setup.h"
#include "mesoscan/util/error.h"

namespace mesoscan {
namespace {

void PrintCamera(const Camera& c) {
  std::printf(
      "camera %dx%d\n  K = [[%.3f, %.3f, %.3f], [0, %.3f, %.3f], [0, 0, 1]]\n",
      c.width, c.height, c.K(0, 0), c.K(0, 1), c.K(0, 2), c.K(1, 1), c.K(1, 2));
  std::printf("  distortion (k1 k2 p1 p2 k3) = %.6f %.6f %.6f %.6f %.6f\n",
              c.distortion[0], c.distortion[1], c.distortion[2],
              c.distortion[3], c.distortion[4]);
}

}  // namespace

int RunCalibrate(int argc, char** argv) {
  return Guarded("calibrate", [&] {
    CLI::App app("Calibrate the camera; results merge into setup.json.",
                 "mesoscan calibrate");
    app.require_subcommand(1);
    CLI::App* camera = app.add_subcommand(
        "camera",
        "intrinsics and distortion from photos of a chessboard or circle grid");
    std::vector<std::string> photos;
    std::string target = "asymmetric-circles", setup;
    CameraCalibrationOptions options;
    bool k3 = false;
    camera->add_option("photos", photos, "photos of the target")->required();
    camera
        ->add_option("--target", target,
                     "chessboard, circles or asymmetric-circles")
        ->capture_default_str();
    camera
        ->add_option("--columns", options.target.columns,
                     "points per row (inner corners or circles)")
        ->capture_default_str();
    camera->add_option("--rows", options.target.rows, "points per column")
        ->capture_default_str();
    camera
        ->add_option("--spacing-mm", options.target.spacing_mm,
                     "square size / circle spacing (OpenCV's square_size)")
        ->capture_default_str();
    camera->add_flag("--k3", k3, "also estimate k3");
    camera->add_option("--setup", setup, "setup.json whose camera is replaced");
    CLI::App* import = app.add_subcommand(
        "import-opencv",
        "take K and distortion from an OpenCV calibration file (XML/YAML)");
    std::string file, import_setup;
    import
        ->add_option("--file", file, "FileStorage file with camera_matrix etc.")
        ->required();
    import
        ->add_option("--setup", import_setup,
                     "setup.json whose camera is replaced")
        ->required();
    CLI::App* sample =
        app.add_subcommand("sample",
                           "the sample's base plane from a photo of a target "
                           "laid where the sample goes");
    std::string sample_photo, sample_setup, sample_target = "chessboard";
    TargetOptions sample_options;
    sample_options.type = TargetType::kChessboard;
    sample_options.columns = 9;
    sample_options.rows = 6;
    sample_options.spacing_mm = 10;
    double thickness = 0;
    sample
        ->add_option("--photo", sample_photo,
                     "photo of the target on the sample area")
        ->required();
    sample
        ->add_option("--setup", sample_setup,
                     "setup.json (calibrated camera) to update")
        ->required();
    sample
        ->add_option("--target", sample_target,
                     "chessboard, circles or asymmetric-circles")
        ->capture_default_str();
    sample->add_option("--columns", sample_options.columns, "points per row")
        ->capture_default_str();
    sample->add_option("--rows", sample_options.rows, "points per column")
        ->capture_default_str();
    sample
        ->add_option("--spacing-mm", sample_options.spacing_mm,
                     "square size / circle spacing")
        ->capture_default_str();
    sample
        ->add_option("--thickness-mm", thickness,
                     "target thickness above the base plane")
        ->capture_default_str();
    if (const int rc = ParseArgs(app, argc, argv); rc >= 0) return rc;
    if (*sample) {
      sample_options.type = ParseTargetType(sample_target);
      Setup s = ReadSetup(sample_setup);
      const SamplePoseResult r = EstimateSamplePlane(s.camera, sample_photo,
                                                     sample_options, thickness);
      s.sample.point = r.point;
      s.sample.normal = r.normal;
      WriteSetup(sample_setup, s);
      std::printf(
          "base plane: point [%.3f, %.3f, %.3f] mm, normal [%.5f, %.5f, %.5f], "
          "rms %.3f px\n",
          r.point.x(), r.point.y(), r.point.z(), r.normal.x(), r.normal.y(),
          r.normal.z(), r.rms_px);
      std::printf("merged into %s\n", sample_setup.c_str());
      return 0;
    }
    if (*import) {
      const Camera c = ReadOpenCvCalibration(file);
      PrintCamera(c);
      MergeCameraIntoSetup(import_setup, c);
      std::printf("merged into %s\n", import_setup.c_str());
      return 0;
    }
    options.target.type = ParseTargetType(target);
    options.fix_k3 = !k3;
    std::vector<std::filesystem::path> paths(photos.begin(), photos.end());
    const CameraCalibration c = CalibrateCamera(paths, options);
    int found = 0;
    for (const CalibrationImage& image : c.images) {
      found += image.found;
      if (image.found)
        std::printf("  %-40s rms %.3f px\n", image.path.string().c_str(),
                    image.rms_px);
      else
        std::printf("  %-40s target not found, skipped\n",
                    image.path.string().c_str());
    }
    std::printf("%d of %zu photos used, rms %.3f px\n", found, c.images.size(),
                c.rms_px);
    PrintCamera(c.camera);
    if (!setup.empty()) {
      MergeCameraIntoSetup(setup, c.camera);
      std::printf("merged into %s\n", setup.c_str());
    }
    return 0;
  });
}

}  // namespace mesoscan
