#include "mesoscan/calibration/ball_calibration.h"

#include <gtest/gtest.h>

#include <cmath>

#include "mesoscan/calibration/synthetic_photos.h"
#include "mesoscan/util/error.h"

namespace mesoscan {
namespace {

const Eigen::Vector3d kPlaces[] = {
    {30, -10, 250}, {-25, 25, 280}, {10, 35, 230}, {-30, -30, 260}};

std::vector<BallCapture> RenderPlaces(const MirrorRig& rig, int count,
                                      double radius, double noise) {
  const std::vector<Plane<uint8_t>> patterns = ScreenCodePatterns(rig.screen);
  std::vector<BallCapture> places;
  for (int i = 0; i < count; ++i) {
    BallScene scene;
    scene.centre_in_camera = kPlaces[i];
    scene.radius_mm = radius;
    scene.screen = rig.screen;
    PhotoRenderOptions o;
    o.noise_sigma = noise;
    o.seed = 100 + i;
    places.push_back({"ball" + std::to_string(i),
                      RenderBallPhotos(rig.camera, scene, patterns, o)});
  }
  return places;
}

// Three places of an 80 mm ball, noise 1 level, 640x480 camera. Measured:
// centres within 0.03 mm, screen pose 0.08-0.1 deg and about 1 mm; the
// bounds allow twice that. The screen pose is limited by the ball centre
// (an error d turns the normals by d / R, the reflected rays by twice that).
TEST(BallCalibrationTest, RecoversTheScreenPose) {
  const MirrorRig rig = MakeMirrorRig(1, false);
  BallCalibrationOptions o;
  o.radius_mm = 40;
  const BallCalibration c = CalibrateScreenWithBall(
      rig.camera, rig.screen, RenderPlaces(rig, 3, o.radius_mm, 1.0), o);
  ASSERT_EQ(c.places.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT((c.places[i].fit.centre_in_camera - kPlaces[i]).norm(), 0.1);
    EXPECT_GT(c.places[i].rays, 500);
  }
  EXPECT_LT(RotationDifferenceDeg(c.camera_from_screen,
                                  rig.screen.camera_from_screen),
            0.25);
  EXPECT_LT(TranslationDifference(c.camera_from_screen,
                                  rig.screen.camera_from_screen),
            2.5);
  EXPECT_LT(c.rms_mm, 4.0);
}

// The code seen pixel for pixel (camera pixel = screen pixel) decodes every
// pixel to its own centre with an interval of one pixel.
TEST(ScreenCodeTest, DecodesEveryPixelExactly) {
  Screen s;
  s.width_px = 300;  // not powers of two
  s.height_px = 70;
  const ScreenPositionMap map =
      DecodeScreenCode(ScreenCodePatterns(s), s, ScreenCodeOptions());
  for (int y = 0; y < s.height_px; ++y)
    for (int x = 0; x < s.width_px; ++x) {
      ASSERT_FLOAT_EQ(map.sx(x, y), x + 0.5f);
      ASSERT_FLOAT_EQ(map.sy(x, y), y + 0.5f);
      ASSERT_FLOAT_EQ(map.width_x(x, y), 1.0f);
    }
  // A grey (unlit) pixel decodes to nothing; too few photos is an error.
  std::vector<Plane<uint8_t>> patterns = ScreenCodePatterns(s);
  for (Plane<uint8_t>& p : patterns) p(5, 5) = 128;
  EXPECT_TRUE(
      std::isnan(DecodeScreenCode(patterns, s, ScreenCodeOptions()).sx(5, 5)));
  patterns.pop_back();
  EXPECT_THROW(DecodeScreenCode(patterns, s, ScreenCodeOptions()), InputError);
}

TEST(BallCalibrationTest, BadInput) {
  const MirrorRig rig = MakeMirrorRig(1, false);
  BallCalibrationOptions o;
  o.radius_mm = 40;
  auto message = [&](const std::vector<BallCapture>& places) {
    try {
      CalibrateScreenWithBall(rig.camera, rig.screen, places, o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::size_t count = ScreenCodePatterns(rig.screen).size();
  std::vector<BallCapture> empty(1);
  empty[0].name = "place0";
  for (std::size_t i = 0; i < count; ++i)
    empty[0].photos.emplace_back(640, 480, 8);
  EXPECT_NE(message(empty).find("place0: no ball outline"), std::string::npos)
      << message(empty);
  empty[0].photos.pop_back();
  EXPECT_NE(message(empty).find("photos of the screen code"),
            std::string::npos);
  empty[0].photos.emplace_back(320, 240, 8);
  EXPECT_NE(message(empty).find("photo is 320x240"), std::string::npos);
  EXPECT_NE(message({}).find("no ball photos"), std::string::npos);
  o.radius_mm = -1;
  EXPECT_THROW(o.Check(), InputError);
}

}  // namespace
}  // namespace mesoscan
