#include "mesoscan/calibration/mirror_calibration.h"

#include <gtest/gtest.h>

#include <cmath>

#include "mesoscan/calibration/synthetic_photos.h"
#include "mesoscan/util/error.h"

namespace mesoscan {
namespace {
namespace fs = std::filesystem;

std::vector<fs::path> Names(std::size_t n) {
  std::vector<fs::path> names;
  for (std::size_t i = 0; i < n; ++i)
    names.push_back("mirror" + std::to_string(i) + ".png");
  return names;
}

std::vector<Plane<uint8_t>> RenderRig(const MirrorRig& rig, double noise) {
  std::vector<Plane<uint8_t>> photos;
  for (std::size_t i = 0; i < rig.scenes.size(); ++i) {
    PhotoRenderOptions o;
    o.noise_sigma = noise;
    o.seed = 10 + i;
    photos.push_back(RenderMirrorPhoto(rig.camera, rig.scenes[i], o));
  }
  return photos;
}

double RotationError(const MirrorCalibration& c, const MirrorRig& rig) {
  return RotationDifferenceDeg(c.camera_from_screen,
                               rig.screen.camera_from_screen);
}
double TranslationError(const MirrorCalibration& c, const MirrorRig& rig) {
  return TranslationDifference(c.camera_from_screen,
                               rig.screen.camera_from_screen);
}

// Exact corners: both solutions are exact (the algebra of eq. 2.15, the
// left-handed flip and the bare-mirror closed form), to solver precision.
TEST(MirrorCalibrationTest, ExactCornersGiveTheExactPose) {
  for (bool board : {true, false}) {
    const int poses = board ? 1 : 3;
    const MirrorRig rig = MakeMirrorRig(poses, board);
    MirrorCalibrationOptions o;
    o.mirror_target = board;
    const MirrorCalibration c = SolveScreenFromMirror(
        rig.camera, rig.screen, rig.board,
        SimulateMirrorObservations(rig, 0.0, 1), Names(poses), o);
    EXPECT_LT(RotationError(c, rig), 1e-4) << "board " << board;
    EXPECT_LT(TranslationError(c, rig), 1e-3) << "board " << board;
    EXPECT_LT(c.rms_px, 1e-3);
    for (std::size_t i = 0; i < rig.scenes.size(); ++i) {
      const Eigen::Vector3d n =
          rig.scenes[i].camera_from_mirror.linear().col(2);
      EXPECT_GT(c.photos[i].mirror_normal.dot(n), std::cos(1e-5));
    }
  }
}

// Rendered photos, detection included (ChArUco corners ~0.17 px RMS here).
// Measured: board 3 poses 0.05 deg / 0.61 mm, bare 3 poses 0.09 / 0.93;
// bounds at about twice that, within the aim (0.2 deg, 1 mm) for three poses at
// the board mode.
TEST(MirrorCalibrationTest, RenderedPhotos) {
  for (bool board : {true, false}) {
    const MirrorRig rig = MakeMirrorRig(3, board);
    MirrorCalibrationOptions o;
    o.mirror_target = board;
    const MirrorCalibration c = CalibrateScreenWithMirror(
        rig.camera, rig.screen, rig.board, RenderRig(rig, 2.0), Names(3), o);
    EXPECT_LT(RotationError(c, rig), board ? 0.15 : 0.2) << "board " << board;
    EXPECT_LT(TranslationError(c, rig), board ? 1.2 : 2.0) << "board " << board;
    EXPECT_LT(c.rms_px, 0.3);
    EXPECT_GT(c.photos[0].screen_points, 30);
    if (board) {
      EXPECT_EQ(c.photos[0].mirror_points, 24);
      EXPECT_GT(c.spread_deg, 0);  // single photos differ from the joint pose
    }
  }
}

TEST(MirrorCalibrationTest, BadInput) {
  const MirrorRig rig = MakeMirrorRig(3, true);
  MirrorCalibrationOptions o;
  auto message = [&](const std::vector<Plane<uint8_t>>& p,
                     const MirrorCalibrationOptions& options) {
    try {
      CalibrateScreenWithMirror(rig.camera, rig.screen, rig.board, p,
                                Names(p.size()), options);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  // No screen board in the mirror (a blank photo).
  std::vector<Plane<uint8_t>> blank = RenderRig(rig, 1.0);
  blank[1] = Plane<uint8_t>(640, 480, 90);
  EXPECT_NE(message(blank, o).find("mirror1.png: the screen's board was not"),
            std::string::npos)
      << message(blank, o);
  // A bare mirror where a board is expected.
  const MirrorRig bare = MakeMirrorRig(3, false);
  const std::vector<Plane<uint8_t>> bare_photos = RenderRig(bare, 1.0);
  EXPECT_NE(message(bare_photos, o).find("mirror0.png: the mirror's board"),
            std::string::npos);
  // Too few bare-mirror photos.
  MirrorCalibrationOptions bare_options;
  bare_options.mirror_target = false;
  std::vector<Plane<uint8_t>> two;
  two.push_back(bare_photos[0].Clone());
  two.push_back(bare_photos[1].Clone());
  EXPECT_NE(message(two, bare_options).find("3 or more photos"),
            std::string::npos);
  // A photo of another size.
  std::vector<Plane<uint8_t>> small = RenderRig(rig, 1.0);
  small[2] = Plane<uint8_t>(320, 240, 90);
  EXPECT_NE(message(small, o).find("mirror2.png: photo is 320x240"),
            std::string::npos);
  EXPECT_NE(message({}, o).find("no photos"), std::string::npos);
}

// Mirror tilted about one axis only: the normals lie in one plane and the
// bare-mirror solution is not determined.
TEST(MirrorCalibrationTest, DegenerateTiltsAreRejected) {
  MirrorRig rig = MakeMirrorRig(3, false);
  const Eigen::Isometry3d base = rig.scenes[0].camera_from_mirror;
  const Eigen::Vector3d centre = base * Eigen::Vector3d(125, 90, 0);
  for (int i = 0; i < 3; ++i) {
    Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
    turn.linear() = Eigen::AngleAxisd(0.06 * i, Eigen::Vector3d::UnitY())
                        .toRotationMatrix();
    turn.translation() = centre - turn.linear() * centre;
    rig.scenes[i].camera_from_mirror = turn * base;
  }
  MirrorCalibrationOptions o;
  o.mirror_target = false;
  try {
    SolveScreenFromMirror(rig.camera, rig.screen, rig.board,
                          SimulateMirrorObservations(rig, 0.1, 1), Names(3), o);
    FAIL() << "degenerate tilts accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("degenerate"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace mesoscan
