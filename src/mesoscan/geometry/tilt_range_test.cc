#include "mesoscan/geometry/tilt_range.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <random>

#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"
#include "mesoscan/util/test_util.h"

namespace mesoscan {
namespace {

TEST(TiltRangeTest, TiltsAndNormalsRoundTrip) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> tilt(-80, 80);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector2d t(tilt(rng), tilt(rng));
    EXPECT_TRUE(TiltOfNormal(NormalOfTilt(t)).isApprox(t, 1e-9));
  }
  EXPECT_TRUE(TiltOfNormal(Eigen::Vector3d::UnitZ()).isZero());
}

// Inside an outline (farther than 0.2 deg from its edge) exactly when the
// mirror ray traced from that normal meets a screen: random tilts at every
// report point of both setup forms.
TEST(TiltRangeTest, OutlinesAgreeWithTracedReflections) {
  CameraAboveScreenOptions above;
  above.camera_width = 64;
  above.camera_height = 48;
  for (const mesoscan::Setup& setup :
       {MakeTwoScreenSetup({}), MakeCameraAboveScreenSetup(above)}) {
    const TiltReport report = MeasurableTilts(setup, TiltRangeOptions());
    ASSERT_EQ(report.points.size(), 5u);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> tilt(-45, 45);
    int inside = 0, outside = 0;
    for (const TiltAtPoint& at : report.points)
      for (int k = 0; k < 400; ++k) {
        const Eigen::Vector2d t(tilt(rng), tilt(rng));
        bool in_any = false;
        double nearest = 1e9;
        for (const TiltRegion& r : at.screens) {
          in_any |= InsideTiltRegion(r, t);
          for (const Eigen::Vector2d& q : r.outline)
            nearest = std::min(nearest, (q - t).norm());
        }
        if (nearest < 0.5) continue;  // outline sampled every few pixels
        const bool traced =
            ReflectsAScreen(setup, at.point_in_camera, NormalOfTilt(t));
        EXPECT_EQ(traced, in_any) << at.where << " " << t.transpose();
        (traced ? inside : outside)++;
      }
    EXPECT_GT(inside, 50);
    EXPECT_GT(outside, 50);
  }
}

TEST(TiltRangeTest, TheThesisSetupsLeaveTheBasePlaneBlackAndSaySo) {
  // The two-screen setup's base plane reflects the gap between the screens:
  // outside both ranges at the centre, with a warning that says so.
  const TiltReport two = MeasurableTilts(MakeTwoScreenSetup({}), {});
  EXPECT_LT(two.points[0].base_margin_deg, 0);
  ASSERT_FALSE(two.warnings.empty());
  EXPECT_NE(two.warnings[0].find("reflects no screen"), std::string::npos);
  EXPECT_NE(FormatTiltReport(two).find("centre       screen left"),
            std::string::npos);
  // A base plane tilted toward the suggested tilt lands inside.
  mesoscan::Setup tilted = MakeTwoScreenSetup({});
  tilted.sample.normal = tilted.SampleFromCamera().transpose() *
                         NormalOfTilt(two.points[0].base_tilt_at_centre);
  const TiltReport after = MeasurableTilts(tilted, {});
  EXPECT_GT(after.points[0].base_margin_deg, 3);
}

TEST(TiltRangeTest, BadGeometryIsRefused) {
  mesoscan::Setup setup = MakeTwoScreenSetup({});
  // A sample plane seen edge-on: the image's top rays never meet it.
  setup.sample.normal = Eigen::Vector3d(0, 0.9999, -0.0141).normalized();
  EXPECT_THROW(MeasurableTilts(setup, {}), InputError);
  // A sample behind the screens' plane.
  mesoscan::Setup behind = MakeTwoScreenSetup({});
  behind.sample.point.z() = -50;
  behind.sample.normal = Eigen::Vector3d(0, 0, 1);
  EXPECT_THROW(MeasurableTilts(behind, {}), InputError);
  TiltRangeOptions o;
  o.edge_samples = 1;
  EXPECT_THROW(MeasurableTilts(MakeTwoScreenSetup({}), o), InputError);
}

TEST(TiltRangeTest, SetupJsonCarriesTheReportAndStillReads) {
  const auto dir = FreshTempDir("tilt_report");
  const mesoscan::Setup setup = MakeTwoScreenSetup({});
  const TiltReport report = MeasurableTilts(setup, {});
  WriteSetup(dir / "setup.json", setup, &report);
  const nlohmann::json j =
      nlohmann::json::parse(ReadTextFile(dir / "setup.json"));
  ASSERT_EQ(j["report"]["measurable_tilts"].size(), 5u);
  EXPECT_EQ(j["report"]["measurable_tilts"][0]["where"], "centre");
  EXPECT_DOUBLE_EQ(
      j["report"]["measurable_tilts"][0]["screens"][1]["tilt_x_deg"][0],
      report.points[0].screens[1].min.x());
  EXPECT_EQ(j["report"]["warnings"].size(), report.warnings.size());
  const mesoscan::Setup back = ReadSetup(dir / "setup.json");
  EXPECT_TRUE(back.sample.point.isApprox(setup.sample.point));
}

// The centring tilt puts the flat base's reflection, seen at the sample
// centre, on the screen's middle: well inside the measurable range, where
// the thesis's parallel sample is outside it.
TEST(TiltRangeTest, CentringTiltsPutTheBasePlaneOnAScreen) {
  TwoScreenOptions two;
  two.sample_tilt_deg = CentringSampleTilt(two);
  EXPECT_GT(two.sample_tilt_deg, 10);
  EXPECT_LT(two.sample_tilt_deg, 40);
  CameraAboveScreenOptions above;
  above.sample_tilt_deg = CentringSampleTilt(above);
  EXPECT_GT(above.sample_tilt_deg, 0);
  for (const mesoscan::Setup& setup :
       {MakeTwoScreenSetup(two), MakeCameraAboveScreenSetup(above)}) {
    const TiltReport report = MeasurableTilts(setup, {});
    EXPECT_GT(report.points[0].base_margin_deg, 5);
    EXPECT_TRUE(report.warnings.empty());
    // The base plane's reflection at the centre meets the first screen
    // within a tenth of its size of its middle.
    const Eigen::Vector3d& p = setup.sample.point;
    const Eigen::Vector3d v = p.normalized();
    const Eigen::Vector3d r =
        v - 2 * v.dot(setup.sample.normal) * setup.sample.normal;
    const std::optional<Eigen::Vector2d> hit = setup.screens[0].Trace(p, r);
    ASSERT_TRUE(hit.has_value());
    const Screen& s = setup.screens[0];
    const double off_x = std::abs(hit->x() / s.width_px - 0.5);
    const double off_y = std::abs(hit->y() / s.height_px - 0.5);
    EXPECT_LT(std::min(off_x, off_y), 0.01);  // the centred axis
    EXPECT_LT(std::max(off_x, off_y), 0.1);
  }
}

}  // namespace
}  // namespace mesoscan
