#include "mesoscan/geometry/setup.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"
#include "mesoscan/util/test_util.h"

namespace mesoscan {
namespace {

TEST(SetupTest, JsonRoundTrip) {
  const auto dir = FreshTempDir("setup");
  mesoscan::Setup s = MakeTwoScreenSetup({});
  s.camera.distortion = {0.1, -0.01, 0, 0, 0.002};
  WriteSetup(dir / "setup.json", s);
  const mesoscan::Setup back = ReadSetup(dir / "setup.json");
  EXPECT_EQ(back.camera.width, s.camera.width);
  EXPECT_TRUE(back.camera.K.isApprox(s.camera.K));
  EXPECT_EQ(back.camera.distortion, s.camera.distortion);
  ASSERT_EQ(back.screens.size(), 2u);
  EXPECT_EQ(back.screens[1].name, "right");
  EXPECT_TRUE(back.screens[0].camera_from_screen.matrix().isApprox(
      s.screens[0].camera_from_screen.matrix()));
  EXPECT_TRUE(back.sample.point.isApprox(s.sample.point));
}

TEST(SetupTest, TwoScreenGeometry) {
  const mesoscan::Setup s = MakeTwoScreenSetup({});
  // Left screen on the camera's +x side, both emitting toward the sample.
  EXPECT_GT(s.screens[0].PointInCamera(960, 540).x(), 0);
  EXPECT_LT(s.screens[1].PointInCamera(960, 540).x(), 0);
  EXPECT_TRUE(s.screens[0].EmitDirection().isApprox(Eigen::Vector3d::UnitZ()));
  // A ray from the sample toward a screen point hits that point.
  const Eigen::Vector3d from(3, -2, 250);
  const Eigen::Vector3d target = s.screens[1].PointInCamera(100.25, 700.5);
  const auto hit = s.TraceToScreens(from, (target - from).normalized());
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->screen, 1);
  EXPECT_NEAR(hit->sx, 100.25, 1e-9);
  EXPECT_NEAR(hit->sy, 700.5, 1e-9);
  // Straight back at the camera: the gap, no screen.
  EXPECT_FALSE(s.TraceToScreens(from, -from.normalized()).has_value());
}

TEST(SetupTest, CameraAboveScreenGeometry) {
  CameraAboveScreenOptions o;
  // A flat sample at the image centre reflects the camera's ray onto the
  // screen plane at twice the sample's drop: aim it at the screen's middle.
  const double screen_h = o.screen_height_px * o.pixel_pitch_mm;
  o.sample_below_mm = (o.screen_gap_mm + screen_h / 2) / 2;
  const mesoscan::Setup s = MakeCameraAboveScreenSetup(o);
  const Eigen::Vector3d centre_ray = s.camera.PixelRay(
      (o.camera_width - 1) / 2.0, (o.camera_height - 1) / 2.0);
  const Eigen::Vector3d p = *s.RayToSample(centre_ray) * centre_ray;
  EXPECT_LT((p - s.sample.point).norm(),
            1e-6);  // the camera looks at the sample centre
  const Eigen::Vector3d n = s.sample.normal, v = -centre_ray;
  const auto hit = s.TraceToScreens(p, 2 * n.dot(v) * n - v);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->sx, o.screen_width_px / 2.0, 1e-6);
  EXPECT_NEAR(hit->sy, o.screen_height_px / 2.0, 1e-6);
  EXPECT_TRUE(s.screens[0].EmitDirection().isApprox(-s.sample.normal));
  o.distance_mm = -1;
  EXPECT_THROW(MakeCameraAboveScreenSetup(o), InputError);
}

TEST(SetupTest, SampleFrameIsRightHandedWithZTowardCamera) {
  const mesoscan::Setup s = MakeTwoScreenSetup({});
  const Eigen::Matrix3d m = s.SampleFromCamera();
  EXPECT_NEAR(m.determinant(), 1.0, 1e-12);
  EXPECT_TRUE(
      (m * Eigen::Vector3d(0, 0, -1)).isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(
      (m * Eigen::Vector3d(0, -1, 0)).isApprox(Eigen::Vector3d::UnitY()));
}

class BadSetupTest : public ::testing::Test {
 protected:
  nlohmann::json Good() {
    const auto dir = FreshTempDir("setup_good");
    WriteSetup(dir / "s.json", MakeTwoScreenSetup({}));
    return nlohmann::json::parse(ReadTextFile(dir / "s.json"));
  }
  void ExpectRejected(const nlohmann::json& j, const std::string& fragment) {
    const auto dir = FreshTempDir("setup_bad");
    WriteTextFile(dir / "s.json", j.dump());
    try {
      ReadSetup(dir / "s.json");
      FAIL() << "accepted: " << fragment;
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("s.json"), std::string::npos) << msg;
      EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
    }
  }
};

TEST_F(BadSetupTest, RotationThatIsNotARotation) {
  auto j = Good();
  j["screens"][0]["camera_from_screen"][0][0] = 2.0;
  ExpectRejected(j, "not a rotation");
  j = Good();  // a reflection: orthogonal but det = -1
  j["screens"][0]["camera_from_screen"][0][0] = 1.0;
  ExpectRejected(j, "not a rotation");
}

TEST_F(BadSetupTest, ZeroOrNegativeSizes) {
  auto j = Good();
  j["camera"]["width"] = 0;
  ExpectRejected(j, "positive");
  j = Good();
  j["screens"][1]["height_px"] = -5;
  ExpectRejected(j, "positive");
  j = Good();
  j["screens"][1]["pixel_pitch_mm"][0] = 0;
  ExpectRejected(j, "positive");
}

TEST_F(BadSetupTest, MissingFieldsAndNaN) {
  auto j = Good();
  j.erase("sample");
  ExpectRejected(j, "sample");
  j = Good();
  j["camera"].erase("K");
  ExpectRejected(j, "K");
  const auto dir = FreshTempDir("setup_nan");
  std::string text = Good().dump();
  text.replace(text.find("\"width\":640"), 11, "\"width\":NaN");
  WriteTextFile(dir / "s.json", text);
  EXPECT_THROW(ReadSetup(dir / "s.json"), InputError);
}

TEST_F(BadSetupTest, SampleBehindCamera) {
  auto j = Good();
  j["sample"]["point"][2] = -100.0;
  ExpectRejected(j, "front of the camera");
}

}  // namespace
}  // namespace mesoscan
