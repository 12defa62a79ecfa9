#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "mesoscan/calibration/ball_calibration.h"
#include "mesoscan/calibration/camera_calibration.h"
#include "mesoscan/calibration/mirror_calibration.h"
#include "mesoscan/calibration/screen_code.h"
#include "mesoscan/calibration/tclcalib.h"
#include "mesoscan/cli/command.h"
#include "mesoscan/cli/options.h"
#include "mesoscan/geometry/setup.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"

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

int FindScreen(const Setup& setup, const std::string& name,
               const std::string& where) {
  for (std::size_t i = 0; i < setup.screens.size(); ++i)
    if (setup.screens[i].name == name) return static_cast<int>(i);
  std::string names;
  for (const Screen& s : setup.screens) names += " " + s.name;
  throw InputError(where + ": no screen named '" + name + "' (it has:" + names +
                   ")");
}

void PrintPose(const char* what, const Eigen::Isometry3d& pose) {
  const Eigen::AngleAxisd aa(pose.linear());
  std::printf(
      "%s: translation [%.3f, %.3f, %.3f] mm, rotation %.4f deg about "
      "[%.4f, %.4f, %.4f]\n",
      what, pose.translation().x(), pose.translation().y(),
      pose.translation().z(), aa.angle() * 180 / M_PI, aa.axis().x(),
      aa.axis().y(), aa.axis().z());
}

// Checks and writes the updated setup over `path` (atomically) and says so.
void WriteMergedSetup(const std::string& path, const Setup& setup) {
  setup.Check(path);
  WriteSetup(path, setup);
  std::printf("merged into %s\n", path.c_str());
}

// --setup and --screen of the screen calibrations.
void AddScreenOptions(CLI::App* app, std::string* setup, std::string* screen) {
  app->add_option("--setup", *setup, "setup.json to update")->required();
  app->add_option("--screen", *screen, "screen name")->required();
}

std::vector<std::filesystem::path> SortedImages(
    const std::filesystem::path& dir) {
  Require(std::filesystem::is_directory(dir), dir.string(),
          "not a folder of photos");
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    if (e.is_regular_file() &&
        (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".tif" ||
         ext == ".tiff"))
      files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

int RunCalibrate(int argc, char** argv) {
  return Guarded("calibrate", [&] {
    CLI::App app(
        "Calibrate the camera, the sample plane and the screens; results "
        "merge into setup.json.",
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
                     "chessboard, circles, asymmetric-circles or charuco "
                     "(DICT_5X5_1000, squares as columns x rows)")
        ->capture_default_str();
    camera
        ->add_option("--marker-ratio", options.target.marker_ratio,
                     "ChArUco marker side / square side")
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
    CLI::App* tcl = app.add_subcommand(
        "import-tclcalib",
        "take K, distortion (and the target's pose) from a tclcalib result "
        "file (thesis fig. 5.4)");
    std::string tcl_file, tcl_setup;
    bool tcl_radians = false, tcl_sample = false;
    double tcl_thickness = 0;
    tcl->add_option("--file", tcl_file, "tclcalib result file")->required();
    tcl->add_option("--setup", tcl_setup, "setup.json to update")->required();
    tcl->add_flag("--radians", tcl_radians,
                  "Rx Ry Rz are radians (default: degrees, as in fig. 5.4)");
    tcl->add_flag("--sample-from-pose", tcl_sample,
                  "the file's target lay where the sample goes: set the base "
                  "plane from its pose");
    tcl->add_option("--thickness-mm", tcl_thickness,
                    "target thickness above the base plane")
        ->capture_default_str();

    CLI::App* pattern = app.add_subcommand(
        "screen-pattern",
        "write what screen calibration shows and prints: the screen's "
        "ChArUco board, the mirror's board and the ball's Gray codes");
    std::string pattern_setup, pattern_screen, pattern_out;
    double print_dpi = 600;
    pattern->add_option("--setup", pattern_setup, "setup.json")->required();
    pattern->add_option("--screen", pattern_screen, "screen name")->required();
    pattern->add_option("--out", pattern_out, "output folder")->required();
    pattern
        ->add_option("--print-dpi", print_dpi,
                     "resolution of the printable mirror board")
        ->capture_default_str();

    CLI::App* mirror = app.add_subcommand(
        "screen-mirror",
        "the screen's pose from photos of a planar mirror reflecting the "
        "screen board (thesis 2.2.1)");
    std::vector<std::string> mirror_photos;
    std::string mirror_setup, mirror_screen;
    MirrorCalibrationOptions mirror_options;
    bool bare = false;
    mirror->add_option("photos", mirror_photos, "mirror photos")->required();
    AddScreenOptions(mirror, &mirror_setup, &mirror_screen);
    mirror->add_flag("--bare-mirror", bare,
                     "no board on the mirror (3 or more tilts needed)");
    mirror
        ->add_option("--mirror-offset-mm", mirror_options.mirror_offset_mm,
                     "reflecting plane behind the mirror's board (glass)")
        ->capture_default_str();

    CLI::App* ball = app.add_subcommand(
        "screen-ball",
        "the screen's pose from a chrome ball at several places, each a "
        "folder of the Gray-code photos (thesis 2.2.2)");
    std::vector<std::string> ball_dirs;
    std::string ball_setup, ball_screen;
    BallCalibrationOptions ball_options;
    ball->add_option("places", ball_dirs, "one folder of photos per place")
        ->required();
    AddScreenOptions(ball, &ball_setup, &ball_screen);
    ball->add_option("--radius-mm", ball_options.radius_mm, "ball radius")
        ->required();

    if (const int rc = ParseArgs(app, argc, argv); rc >= 0) return rc;
    if (*tcl) {
      TclcalibOptions to;
      to.angles_in_degrees = !tcl_radians;
      Require(tcl_thickness >= 0, "--thickness-mm", "must be >= 0");
      const TclcalibCalibration c = ReadTclcalib(tcl_file, to);
      Setup s = ReadSetup(tcl_setup);
      s.camera = c.camera;
      PrintCamera(c.camera);
      PrintPose("target pose (camera_from_target)", c.camera_from_target);
      if (tcl_sample)
        s.sample =
            SamplePlaneFromTargetPose(c.camera_from_target, tcl_thickness);
      WriteMergedSetup(tcl_setup, s);
      return 0;
    }
    if (*pattern) {
      const Setup s = ReadSetup(pattern_setup);
      const Screen& screen =
          s.screens[FindScreen(s, pattern_screen, pattern_setup)];
      Require(print_dpi >= 72, "--print-dpi", "must be >= 72");
      const std::filesystem::path out = pattern_out;
      EnsureDirectory(out);
      WriteGray8(out / "screen-board.png",
                 DrawScreenBoard(screen, MakeScreenBoard(screen)));
      const TargetOptions mirror_board = DefaultMirrorTarget();
      WriteGray8(out / "mirror-board.png",
                 DrawTarget(mirror_board, print_dpi / 25.4));
      const std::vector<Plane<uint8_t>> code = ScreenCodePatterns(screen);
      for (std::size_t i = 0; i < code.size(); ++i) {
        char name[32];
        std::snprintf(name, sizeof(name), "code-%02zu.png", i);
        WriteGray8(out / name, code[i]);
      }
      std::printf(
          "wrote %s/screen-board.png (show full screen on '%s'), "
          "mirror-board.png (print at %.0f dpi, 100 %%: %d x %d squares of "
          "%.0f mm) and %zu code-NN.png (show in order for the ball)\n",
          out.string().c_str(), screen.name.c_str(), print_dpi,
          mirror_board.columns, mirror_board.rows, mirror_board.spacing_mm,
          code.size());
      return 0;
    }
    if (*mirror) {
      Setup s = ReadSetup(mirror_setup);
      const int index = FindScreen(s, mirror_screen, mirror_setup);
      Screen& screen = s.screens[index];
      mirror_options.mirror_target = !bare;
      std::vector<Plane<uint8_t>> images;
      std::vector<std::filesystem::path> names;
      for (const std::string& p : mirror_photos) {
        images.push_back(ReadGray8(p));
        names.push_back(p);
      }
      const MirrorCalibration c =
          CalibrateScreenWithMirror(s.camera, screen, MakeScreenBoard(screen),
                                    images, names, mirror_options);
      for (const MirrorPhotoResult& p : c.photos)
        std::printf(
            "  %-40s %3d screen + %3d mirror corners, rms %.3f px, mirror "
            "normal [%.4f, %.4f, %.4f] at %.2f mm\n",
            p.path.string().c_str(), p.screen_points, p.mirror_points, p.rms_px,
            p.mirror_normal.x(), p.mirror_normal.y(), p.mirror_normal.z(),
            p.mirror_distance_mm);
      std::printf(
          "%zu photos, rms %.3f px, spread between poses %.3f deg / "
          "%.2f mm\n",
          c.photos.size(), c.rms_px, c.spread_deg, c.spread_mm);
      PrintPose("camera_from_screen", c.camera_from_screen);
      screen.camera_from_screen = c.camera_from_screen;
      WriteMergedSetup(mirror_setup, s);
      return 0;
    }
    if (*ball) {
      Setup s = ReadSetup(ball_setup);
      const int index = FindScreen(s, ball_screen, ball_setup);
      Screen& screen = s.screens[index];
      std::vector<BallCapture> places;
      for (const std::string& dir : ball_dirs) {
        BallCapture place;
        place.name = dir;
        for (const auto& f : SortedImages(dir))
          place.photos.push_back(ReadGray8(f));
        places.push_back(std::move(place));
      }
      const BallCalibration c =
          CalibrateScreenWithBall(s.camera, screen, places, ball_options);
      for (const BallPlaceResult& p : c.places)
        std::printf(
            "  %-30s ball at [%.2f, %.2f, %.2f] mm, outline %d/%d edge "
            "points, %d rays, rms %.2f mm\n",
            p.name.c_str(), p.fit.centre_in_camera.x(),
            p.fit.centre_in_camera.y(), p.fit.centre_in_camera.z(),
            p.fit.inliers, p.fit.edge_points, p.rays, p.rms_mm);
      std::printf("%zu places, rms %.2f mm (%.3f deg)\n", c.places.size(),
                  c.rms_mm, c.rms_deg);
      PrintPose("camera_from_screen", c.camera_from_screen);
      screen.camera_from_screen = c.camera_from_screen;
      WriteMergedSetup(ball_setup, s);
      return 0;
    }
    if (*sample) {
      sample_options.type = ParseTargetType(sample_target);
      Setup s = ReadSetup(sample_setup);
      const SamplePoseResult r = EstimateSamplePlane(s.camera, sample_photo,
                                                     sample_options, thickness);
      s.sample.point = r.point;
      s.sample.normal = r.normal;
      std::printf(
          "base plane: point [%.3f, %.3f, %.3f] mm, normal [%.5f, %.5f, %.5f], "
          "rms %.3f px\n",
          r.point.x(), r.point.y(), r.point.z(), r.normal.x(), r.normal.y(),
          r.normal.z(), r.rms_px);
      WriteMergedSetup(sample_setup, s);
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
