#include "mesoscan/evaluation/calibration_experiments.h"

#include <algorithm>
#include <cstdio>

#include "mesoscan/calibration/ball_calibration.h"
#include "mesoscan/calibration/mirror_calibration.h"
#include "mesoscan/calibration/synthetic_photos.h"
#include "mesoscan/util/error.h"

namespace mesoscan {
namespace {

struct Errors {
  double sum_deg = 0, max_deg = 0, sum_mm = 0, max_mm = 0;
  int n = 0;
  void Add(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& truth) {
    const double deg = RotationDifferenceDeg(estimate, truth);
    const double mm = TranslationDifference(estimate, truth);
    sum_deg += deg;
    sum_mm += mm;
    max_deg = std::max(max_deg, deg);
    max_mm = std::max(max_mm, mm);
    ++n;
  }
  std::string Cells() const {
    char buffer[96];
    std::snprintf(buffer, sizeof(buffer), "%.3f | %.3f | %.2f | %.2f",
                  sum_deg / n, max_deg, sum_mm / n, max_mm);
    return buffer;
  }
};

}  // namespace

void CalibrationNoiseOptions::Check() const {
  Require(trials >= 1 && ball_trials >= 0 && ball_radius_mm > 0,
          "calibration experiments", "trials and radius must be positive");
  for (double v : corner_noise_px)
    Require(v >= 0, "calibration experiments", "noise must be >= 0");
}

std::string RunCalibrationNoiseExperiments(const CalibrationNoiseOptions& o) {
  o.Check();
  std::string out =
      "### Planar mirror: screen pose error against corner noise\n\n"
      "Rig of `MakeMirrorRig`: 640x480 camera (f = 600 px; 1920x1440 with "
      "f = 1800 px in the last rows), 24\" 1920x1080 "
      "screen beside it, mirror about 300 mm away (virtual screen about "
      "600 mm), tilts up to 7 deg about two axes; ChArUco 9x4 squares of "
      "14 mm on the mirror, 16x9 on the screen. " +
      std::to_string(o.trials) +
      " seeds per row; exact corner projections plus Gaussian noise.\n\n"
      "| mode | camera | poses | noise px | mean deg | max deg | mean mm | "
      "max mm |\n"
      "|---|---|---|---|---|---|---|---|\n";
  const struct {
    bool board;
    int poses;
    int scale;
  } configs[] = {{true, 1, 1},  {true, 3, 1}, {true, 5, 1}, {false, 3, 1},
                 {false, 5, 1}, {true, 3, 3}, {false, 3, 3}};
  for (const auto& c : configs) {
    const MirrorRig rig = MakeMirrorRig(c.poses, c.board, c.scale);
    MirrorCalibrationOptions mo;
    mo.mirror_target = c.board;
    std::vector<std::filesystem::path> names;
    for (int i = 0; i < c.poses; ++i)
      names.push_back("pose" + std::to_string(i));
    for (double noise : o.corner_noise_px) {
      Errors e;
      for (int t = 0; t < o.trials; ++t) {
        const MirrorCalibration r = SolveScreenFromMirror(
            rig.camera, rig.screen, rig.board,
            SimulateMirrorObservations(rig, noise, 1000 + t), names, mo);
        e.Add(r.camera_from_screen, rig.screen.camera_from_screen);
      }
      char row[96];
      std::snprintf(row, sizeof(row), "| %s | %s | %d | %.1f | ",
                    c.board ? "board on mirror" : "bare mirror",
                    c.scale == 1 ? "640x480" : "1920x1440", c.poses, noise);
      out += row + e.Cells() + " |\n";
    }
  }
  if (o.ball_trials > 0) {
    char head[256];
    std::snprintf(
        head, sizeof(head),
        "\n### Chrome ball: screen pose error against image noise\n\n"
        "Same camera and screen; a %.0f mm ball at 3 places 230-280 mm away, "
        "rendered photos of the 44 Gray-code patterns, %d seeds per row.\n\n",
        2 * o.ball_radius_mm, o.ball_trials);
    out += head;
    out +=
        "| noise (levels) | mean deg | max deg | mean mm | max mm | rms mm |\n"
        "|---|---|---|---|---|---|\n";
    const MirrorRig rig = MakeMirrorRig(1, false);
    const std::vector<Plane<uint8_t>> patterns = ScreenCodePatterns(rig.screen);
    const Eigen::Vector3d places[] = {
        {30, -10, 250}, {-25, 25, 280}, {10, 35, 230}};
    BallCalibrationOptions bo;
    bo.radius_mm = o.ball_radius_mm;
    for (double noise : o.image_noise) {
      Errors e;
      double rms = 0;
      for (int t = 0; t < o.ball_trials; ++t) {
        std::vector<BallCapture> captures;
        for (int p = 0; p < 3; ++p) {
          BallScene scene;
          scene.centre_in_camera = places[p];
          scene.radius_mm = o.ball_radius_mm;
          scene.screen = rig.screen;
          PhotoRenderOptions ro;
          ro.noise_sigma = noise;
          ro.seed = 500 + 10 * t + p;
          captures.push_back(
              {"place" + std::to_string(p),
               RenderBallPhotos(rig.camera, scene, patterns, ro)});
        }
        const BallCalibration r =
            CalibrateScreenWithBall(rig.camera, rig.screen, captures, bo);
        e.Add(r.camera_from_screen, rig.screen.camera_from_screen);
        rms += r.rms_mm / o.ball_trials;
      }
      char row[64];
      std::snprintf(row, sizeof(row), "| %.1f | ", noise);
      char tail[32];
      std::snprintf(tail, sizeof(tail), " | %.2f |\n", rms);
      out += row + e.Cells() + tail;
    }
  }
  return out;
}

}  // namespace mesoscan
