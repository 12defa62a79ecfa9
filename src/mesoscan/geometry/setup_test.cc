#include "mesoscan/geometry/setup.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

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

// A screen bent toward its centre by `bulge_mm`, as a shape grid.
ScreenShape BentShape(const Screen& s, double bulge_mm, int n) {
  ScreenShape shape;
  shape.nx = shape.ny = n;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double fx = double(i) / (n - 1), fy = double(j) / (n - 1);
      shape.points.emplace_back(
          fx * s.width_px * s.pixel_pitch_mm.x(),
          fy * s.height_px * s.pixel_pitch_mm.y(),
          -bulge_mm * std::sin(M_PI * fx) * std::sin(M_PI * fy));
    }
  return shape;
}

TEST(SetupTest, ShapedScreensTraceBackToTheirPoints) {
  mesoscan::Setup s = MakeTwoScreenSetup({});
  const Screen flat = s.screens[1];
  // A flat grid is the flat screen: the same points and hits.
  s.screens[1].shape = BentShape(flat, 0, 5);
  EXPECT_TRUE(s.screens[1]
                  .PointInCamera(333.3, 777.7)
                  .isApprox(flat.PointInCamera(333.3, 777.7), 1e-12));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(1, flat.width_px - 1),
      uy(1, flat.height_px - 1), jitter(-20, 20);
  for (double bulge : {0.0, 15.0}) {
    s.screens[1].shape = BentShape(flat, bulge, 9);
    for (int trial = 0; trial < 200; ++trial) {
      const double sx = ux(rng), sy = uy(rng);
      const Eigen::Vector3d target = s.screens[1].PointInCamera(sx, sy);
      const Eigen::Vector3d from(jitter(rng), jitter(rng), 250);
      double t = 0;
      const auto hit = s.screens[1].Trace(from, target - from, &t);
      ASSERT_TRUE(hit.has_value()) << bulge;
      EXPECT_NEAR(hit->x(), sx, 1e-6);
      EXPECT_NEAR(hit->y(), sy, 1e-6);
      EXPECT_NEAR(t, 1, 1e-9);
      // From behind (the unlit side) there is no hit.
      EXPECT_FALSE(s.screens[1].Trace(target + (target - from), from - target));
    }
  }
  // A bent screen is hit where its surface is, not where the flat one is.
  s.screens[1].shape = BentShape(flat, 15, 9);
  const Eigen::Vector3d centre = s.screens[1].PointInCamera(960, 540);
  EXPECT_GT((centre - flat.PointInCamera(960, 540)).norm(), 14.9);
}

TEST(SetupTest, ShapesAndResponsesRoundTripThroughJson) {
  const auto dir = FreshTempDir("setup_shape");
  mesoscan::Setup s = MakeTwoScreenSetup({});
  s.screens[0].shape = BentShape(s.screens[0], 7, 4);
  s.response.values = {0, 64, 128, 255};
  s.response.light = {0.01, 0.05, 0.22, 1};
  WriteSetup(dir / "setup.json", s);
  const mesoscan::Setup back = ReadSetup(dir / "setup.json");
  ASSERT_TRUE(back.screens[0].HasShape());
  EXPECT_FALSE(back.screens[1].HasShape());
  EXPECT_EQ(back.screens[0].shape.nx, 4);
  for (std::size_t i = 0; i < s.screens[0].shape.points.size(); ++i)
    EXPECT_TRUE(
        back.screens[0].shape.points[i].isApprox(s.screens[0].shape.points[i]));
  EXPECT_EQ(back.response.values, s.response.values);
  EXPECT_EQ(back.response.light, s.response.light);
}

TEST(DisplayResponseTest, ShareAndValueAreInverse) {
  DisplayResponse r;
  for (int v = 0; v <= 255; v += 15) {
    r.values.push_back(v);
    r.light.push_back(0.002 + std::pow(v / 255.0, 2.2));
  }
  r.Check("test");
  EXPECT_DOUBLE_EQ(r.ShareOfValue(0), 0);
  EXPECT_DOUBLE_EQ(r.ShareOfValue(255), 1);
  for (double v = 0; v <= 255; v += 3.7)
    EXPECT_NEAR(r.ValueOfShare(r.ShareOfValue(v)), v, 1e-9);
  // Between entries the response is linear: half way in light, half way in
  // value.
  EXPECT_NEAR(r.ShareOfValue(7.5), 0.5 * r.ShareOfValue(15), 1e-12);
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
  // Sizes no int holds, or not whole (a cast would be undefined).
  j = Good();
  j["camera"]["height"] = 1e300;
  ExpectRejected(j, "at most 2^30");
  j = Good();
  j["screens"][0]["width_px"] = 1920.5;
  ExpectRejected(j, "whole number");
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

TEST_F(BadSetupTest, ShapeAndResponse) {
  auto j = Good();
  j["screens"][0]["shape"] = {{"nx", 3}, {"ny", 3}, {"points_mm", {{0, 0, 0}}}};
  ExpectRejected(j, "nx x ny");
  j = Good();
  j["display_response"] = {{"values", {0, 128, 255}}, {"light", {0, 0.5}}};
  ExpectRejected(j, "differ in length");
  j = Good();
  j["display_response"] = {{"values", {0, 128, 255}}, {"light", {0, 0.6, 0.5}}};
  ExpectRejected(j, "not monotonic");
  j = Good();
  j["display_response"] = {{"values", {0, 300}}, {"light", {0, 1}}};
  ExpectRejected(j, "[0, 255]");
}

TEST_F(BadSetupTest, SampleBehindCamera) {
  auto j = Good();
  j["sample"]["point"][2] = -100.0;
  ExpectRejected(j, "front of the camera");
}

}  // namespace
}  // namespace mesoscan
