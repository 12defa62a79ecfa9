#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <utility>
#include <vector>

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

// `calibrate camera`: intrinsics and distortion from target photos.
struct CameraFlags {
  std::vector<std::string> photos;
  std::string target = "asymmetric-circles", setup;
  CameraCalibrationOptions options;
  bool k3 = false;
  void Add(CLI::App* app) {
    app->add_option("photos", photos, "photos of the target")->required();
    app->add_option("--target", target,
                    "chessboard, circles, asymmetric-circles or charuco "
                    "(DICT_5X5_1000, squares as columns x rows)")
        ->capture_default_str();
    app->add_option("--marker-ratio", options.target.marker_ratio,
                    "ChArUco marker side / square side")
        ->capture_default_str();
    app->add_option("--columns", options.target.columns,
                    "points per row (inner corners or circles)")
        ->capture_default_str();
    app->add_option("--rows", options.target.rows, "points per column")
        ->capture_default_str();
    app->add_option("--spacing-mm", options.target.spacing_mm,
                    "square size / circle spacing (OpenCV's square_size)")
        ->capture_default_str();
    app->add_flag("--k3", k3, "also estimate k3");
    app->add_option("--setup", setup, "setup.json whose camera is replaced");
  }
};

int RunCalibrateCamera(CameraFlags f) {
  f.options.target.type = ParseTargetType(f.target);
  f.options.fix_k3 = !f.k3;
  const std::vector<std::filesystem::path> paths(f.photos.begin(),
                                                 f.photos.end());
  const CameraCalibration c = CalibrateCamera(paths, f.options);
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
  if (!f.setup.empty()) {
    MergeCameraIntoSetup(f.setup, c.camera);
    std::printf("merged into %s\n", f.setup.c_str());
  }
  return 0;
}

// `calibrate import-opencv`: K and distortion from a FileStorage file.
struct ImportOpenCvFlags {
  std::string file, setup;
  void Add(CLI::App* app) {
    app->add_option("--file", file, "FileStorage file with camera_matrix etc.")
        ->required();
    app->add_option("--setup", setup, "setup.json whose camera is replaced")
        ->required();
  }
};

int RunCalibrateImportOpenCv(const ImportOpenCvFlags& f) {
  const Camera c = ReadOpenCvCalibration(f.file);
  PrintCamera(c);
  MergeCameraIntoSetup(f.setup, c);
  std::printf("merged into %s\n", f.setup.c_str());
  return 0;
}

// `calibrate sample`: the base plane from a target photographed in place.
struct SampleFlags {
  std::string photo, setup, target = "chessboard";
  TargetOptions options;
  double thickness = 0;
  SampleFlags() {
    options.type = TargetType::kChessboard;
    options.columns = 9;
    options.rows = 6;
    options.spacing_mm = 10;
  }
  void Add(CLI::App* app) {
    app->add_option("--photo", photo, "photo of the target on the sample area")
        ->required();
    app->add_option("--setup", setup,
                    "setup.json (calibrated camera) to update")
        ->required();
    app->add_option("--target", target,
                    "chessboard, circles or asymmetric-circles")
        ->capture_default_str();
    app->add_option("--columns", options.columns, "points per row")
        ->capture_default_str();
    app->add_option("--rows", options.rows, "points per column")
        ->capture_default_str();
    app->add_option("--spacing-mm", options.spacing_mm,
                    "square size / circle spacing")
        ->capture_default_str();
    app->add_option("--thickness-mm", thickness,
                    "target thickness above the base plane")
        ->capture_default_str();
  }
};

int RunCalibrateSample(SampleFlags f) {
  f.options.type = ParseTargetType(f.target);
  Setup s = ReadSetup(f.setup);
  const SamplePoseResult r =
      EstimateSamplePlane(s.camera, f.photo, f.options, f.thickness);
  s.sample.point = r.point;
  s.sample.normal = r.normal;
  std::printf(
      "base plane: point [%.3f, %.3f, %.3f] mm, normal [%.5f, %.5f, %.5f], "
      "rms %.3f px\n",
      r.point.x(), r.point.y(), r.point.z(), r.normal.x(), r.normal.y(),
      r.normal.z(), r.rms_px);
  WriteMergedSetup(f.setup, s);
  return 0;
}

// `calibrate import-tclcalib`: a tclcalib result file (thesis fig. 5.4).
struct TclcalibFlags {
  std::string file, setup;
  bool radians = false, sample_from_pose = false;
  double thickness = 0;
  void Add(CLI::App* app) {
    app->add_option("--file", file, "tclcalib result file")->required();
    app->add_option("--setup", setup, "setup.json to update")->required();
    app->add_flag("--radians", radians,
                  "Rx Ry Rz are radians (default: degrees, as in fig. 5.4)");
    app->add_flag("--sample-from-pose", sample_from_pose,
                  "the file's target lay where the sample goes: set the base "
                  "plane from its pose");
    app->add_option("--thickness-mm", thickness,
                    "target thickness above the base plane")
        ->capture_default_str();
  }
};

int RunCalibrateImportTclcalib(const TclcalibFlags& f) {
  TclcalibOptions to;
  to.angles_in_degrees = !f.radians;
  Require(f.thickness >= 0, "--thickness-mm", "must be >= 0");
  const TclcalibCalibration c = ReadTclcalib(f.file, to);
  Setup s = ReadSetup(f.setup);
  s.camera = c.camera;
  PrintCamera(c.camera);
  PrintPose("target pose (camera_from_target)", c.camera_from_target);
  if (f.sample_from_pose)
    s.sample = SamplePlaneFromTargetPose(c.camera_from_target, f.thickness);
  WriteMergedSetup(f.setup, s);
  return 0;
}

// `calibrate screen-pattern`: what screen calibration shows and prints.
struct ScreenPatternFlags {
  std::string setup, screen, out;
  double print_dpi = 600;
  void Add(CLI::App* app) {
    app->add_option("--setup", setup, "setup.json")->required();
    app->add_option("--screen", screen, "screen name")->required();
    app->add_option("--out", out, "output folder")->required();
    app->add_option("--print-dpi", print_dpi,
                    "resolution of the printable mirror board")
        ->capture_default_str();
  }
};

int RunCalibrateScreenPattern(const ScreenPatternFlags& f) {
  const Setup s = ReadSetup(f.setup);
  const Screen& screen = s.screens[FindScreen(s, f.screen, f.setup)];
  Require(f.print_dpi >= 72, "--print-dpi", "must be >= 72");
  const std::filesystem::path out = f.out;
  EnsureDirectory(out);
  WriteGray8(out / "screen-board.png",
             DrawScreenBoard(screen, MakeScreenBoard(screen)));
  const TargetOptions mirror_board = DefaultMirrorTarget();
  WriteGray8(out / "mirror-board.png",
             DrawTarget(mirror_board, f.print_dpi / 25.4));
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
      out.string().c_str(), screen.name.c_str(), f.print_dpi,
      mirror_board.columns, mirror_board.rows, mirror_board.spacing_mm,
      code.size());
  return 0;
}

// `calibrate screen-mirror`: the screen's pose through a planar mirror.
struct ScreenMirrorFlags {
  std::vector<std::string> photos;
  std::string setup, screen;
  MirrorCalibrationOptions options;
  bool bare = false;
  void Add(CLI::App* app) {
    app->add_option("photos", photos, "mirror photos")->required();
    AddScreenOptions(app, &setup, &screen);
    app->add_flag("--bare-mirror", bare,
                  "no board on the mirror (3 or more tilts needed)");
    app->add_option("--mirror-offset-mm", options.mirror_offset_mm,
                    "reflecting plane behind the mirror's board (glass)")
        ->capture_default_str();
  }
};

int RunCalibrateScreenMirror(ScreenMirrorFlags f) {
  Setup s = ReadSetup(f.setup);
  Screen& screen = s.screens[FindScreen(s, f.screen, f.setup)];
  f.options.mirror_target = !f.bare;
  std::vector<Plane<uint8_t>> images;
  std::vector<std::filesystem::path> names;
  for (const std::string& p : f.photos) {
    images.push_back(ReadGray8(p));
    names.push_back(p);
  }
  const MirrorCalibration c = CalibrateScreenWithMirror(
      s.camera, screen, MakeScreenBoard(screen), images, names, f.options);
  for (const MirrorPhotoResult& p : c.photos)
    std::printf(
        "  %-40s %3d screen + %3d mirror corners, rms %.3f px, mirror "
        "normal [%.4f, %.4f, %.4f] at %.2f mm\n",
        p.path.string().c_str(), p.screen_points, p.mirror_points, p.rms_px,
        p.mirror_normal.x(), p.mirror_normal.y(), p.mirror_normal.z(),
        p.mirror_distance_mm);
  std::printf(
      "%zu photos, rms %.3f px, spread between poses %.3f deg / %.2f mm\n",
      c.photos.size(), c.rms_px, c.spread_deg, c.spread_mm);
  PrintPose("camera_from_screen", c.camera_from_screen);
  screen.camera_from_screen = c.camera_from_screen;
  WriteMergedSetup(f.setup, s);
  return 0;
}

// `calibrate screen-ball`: the screen's pose from a chrome ball's places.
struct ScreenBallFlags {
  std::vector<std::string> places;
  std::string setup, screen;
  BallCalibrationOptions options;
  void Add(CLI::App* app) {
    app->add_option("places", places, "one folder of photos per place")
        ->required();
    AddScreenOptions(app, &setup, &screen);
    app->add_option("--radius-mm", options.radius_mm, "ball radius")
        ->required();
  }
};

int RunCalibrateScreenBall(const ScreenBallFlags& f) {
  Setup s = ReadSetup(f.setup);
  Screen& screen = s.screens[FindScreen(s, f.screen, f.setup)];
  std::vector<BallCapture> places;
  for (const std::string& dir : f.places) {
    BallCapture place;
    place.name = dir;
    for (const auto& file : SortedImages(dir))
      place.photos.push_back(ReadGray8(file));
    places.push_back(std::move(place));
  }
  const BallCalibration c =
      CalibrateScreenWithBall(s.camera, screen, places, f.options);
  for (const BallPlaceResult& p : c.places)
    std::printf(
        "  %-30s ball at [%.2f, %.2f, %.2f] mm, outline %d/%d edge "
        "points, %d rays, rms %.2f mm\n",
        p.name.c_str(), p.fit.centre_in_camera.x(), p.fit.centre_in_camera.y(),
        p.fit.centre_in_camera.z(), p.fit.inliers, p.fit.edge_points, p.rays,
        p.rms_mm);
  std::printf("%zu places, rms %.2f mm (%.3f deg)\n", c.places.size(), c.rms_mm,
              c.rms_deg);
  PrintPose("camera_from_screen", c.camera_from_screen);
  screen.camera_from_screen = c.camera_from_screen;
  WriteMergedSetup(f.setup, s);
  return 0;
}

}  // namespace

int RunCalibrate(int argc, char** argv) {
  CLI::App app(
      "Calibrate the camera, the sample plane and the screens; results "
      "merge into setup.json.",
      "mesoscan calibrate");
  app.require_subcommand(1);
  CameraFlags camera;
  ImportOpenCvFlags opencv;
  SampleFlags sample;
  TclcalibFlags tclcalib;
  ScreenPatternFlags pattern;
  ScreenMirrorFlags mirror;
  ScreenBallFlags ball;
  // Each subcommand with its flags and what runs it.
  const std::vector<std::pair<CLI::App*, std::function<int()>>> subcommands = {
      {AddSubcommand(&app, "camera",
                     "intrinsics and distortion from photos of a chessboard "
                     "or circle grid",
                     &camera),
       [&] { return RunCalibrateCamera(camera); }},
      {AddSubcommand(&app, "import-opencv",
                     "take K and distortion from an OpenCV calibration file "
                     "(XML/YAML)",
                     &opencv),
       [&] { return RunCalibrateImportOpenCv(opencv); }},
      {AddSubcommand(&app, "sample",
                     "the sample's base plane from a photo of a target laid "
                     "where the sample goes",
                     &sample),
       [&] { return RunCalibrateSample(sample); }},
      {AddSubcommand(&app, "import-tclcalib",
                     "take K, distortion (and the target's pose) from a "
                     "tclcalib result file (thesis fig. 5.4)",
                     &tclcalib),
       [&] { return RunCalibrateImportTclcalib(tclcalib); }},
      {AddSubcommand(&app, "screen-pattern",
                     "write what screen calibration shows and prints: the "
                     "screen's ChArUco board, the mirror's board and the "
                     "ball's Gray codes",
                     &pattern),
       [&] { return RunCalibrateScreenPattern(pattern); }},
      {AddSubcommand(&app, "screen-mirror",
                     "the screen's pose from photos of a planar mirror "
                     "reflecting the screen board (thesis 2.2.1)",
                     &mirror),
       [&] { return RunCalibrateScreenMirror(mirror); }},
      {AddSubcommand(&app, "screen-ball",
                     "the screen's pose from a chrome ball at several places, "
                     "each a folder of the Gray-code photos (thesis 2.2.2)",
                     &ball),
       [&] { return RunCalibrateScreenBall(ball); }},
  };
  return RunParsed("calibrate", &app, argc, argv, [&] {
    for (const auto& [sub, run] : subcommands)
      if (*sub) return run();
    return 2;  // require_subcommand(1) leaves no other case
  });
}

}  // namespace mesoscan
