#include "mesoscan/evaluation/metrics.h"

#include <gtest/gtest.h>

#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/util/error.h"

namespace mesoscan {
namespace {

TEST(MetricsTest, KnownAnglesAndThesisMeasures) {
  NormalMap truth(4, 1, Eigen::Vector3f(0, 0, -1));
  NormalMap rec(4, 1);
  const double a1 = 1.0 * M_PI / 180, a10 = 10.0 * M_PI / 180;
  rec(0, 0) = Eigen::Vector3f(0, 0, -1);
  rec(1, 0) = Eigen::Vector3f(std::sin(a1), 0, -std::cos(a1));
  rec(2, 0) = Eigen::Vector3f(0, std::sin(a10), -std::cos(a10));
  rec(3, 0) = NoNormal();
  Plane<uint8_t> sees(4, 1, 255);
  const Metrics m = Evaluate(rec, truth, sees);
  EXPECT_EQ(m.recovered, 3);
  EXPECT_DOUBLE_EQ(m.black_percent, 25.0);
  EXPECT_NEAR(m.mean_deg, 11.0 / 3, 1e-4);
  EXPECT_NEAR(m.median_deg, 1.0, 1e-4);
  EXPECT_NEAR(m.max_deg, 10.0, 1e-4);
  EXPECT_NEAR(m.max_distance, 2 * std::sin(a10 / 2), 1e-6);  // chord of 10 deg
  EXPECT_NEAR(m.within_1deg_percent, 200.0 / 3,
              1e-3);  // 1.0 deg counts as within
  EXPECT_EQ(m.wrong, 1);
  EXPECT_DOUBLE_EQ(m.coverage_percent, 75.0);
}

TEST(MetricsTest, AngleBetweenIsExactForTinyAnglesAndIgnoresLength) {
  // 1e-4 degree: acos of a float dot would round it to 0 or to 0.02 deg.
  const double tiny = 1e-4 * M_PI / 180;
  const Eigen::Vector3f n(0, 0, -1);
  const Eigen::Vector3f m(std::sin(tiny), 0, -std::cos(tiny));
  EXPECT_NEAR(AngleBetweenDeg(n, m), 1e-4, 1e-7);
  EXPECT_NEAR(AngleBetweenDeg(3 * n, 0.5f * m), 1e-4, 1e-7);
  EXPECT_NEAR(AngleBetweenDeg(n, -n), 180.0, 1e-9);
  EXPECT_NEAR(
      AngleBetweenDeg(Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(1, 1, 0)), 45.0,
      1e-5);
}

TEST(MetricsTest, SizeMismatchIsAnError) {
  NormalMap a(4, 2), b(3, 2);
  EXPECT_THROW(Evaluate(a, b, {}), InputError);
}

// Pixel i is (i + 0.5) / 20 degrees off with confidence 255 - 2 i: the
// bins at or above each threshold hold the first pixels, 20 of them within
// 1 degree; pixels without a recovered or true normal count nowhere.
TEST(MetricsTest, ErrorsByConfidenceCountsThePixelsAtOrAboveEachThreshold) {
  const int n = 100;
  NormalMap truth(n + 2, 1, Eigen::Vector3f(0, 0, -1));
  NormalMap rec(n + 2, 1);
  Plane<uint8_t> confidence(n + 2, 1, 255);
  for (int i = 0; i < n; ++i) {
    const double a = (i + 0.5) / 20 * M_PI / 180;
    rec(i, 0) = Eigen::Vector3f(std::sin(a), 0, -std::cos(a));
    confidence(i, 0) = static_cast<uint8_t>(255 - 2 * i);
  }
  rec(n, 0) = NoNormal();
  rec(n + 1, 0) = Eigen::Vector3f(0, 0, -1);
  truth(n + 1, 0) = NoNormal();
  const std::vector<ConfidenceBin> bins =
      ErrorsByConfidence(rec, truth, confidence, {0, 128, 200, 255, 256});
  ASSERT_EQ(bins.size(), 5u);
  const long pixels[4] = {100, 64, 28, 1};  // i <= (255 - t) / 2
  for (int b = 0; b < 4; ++b) {
    EXPECT_EQ(bins[b].pixels, pixels[b]);
    EXPECT_NEAR(bins[b].within_1deg_percent,
                100.0 * std::min(20L, pixels[b]) / pixels[b], 1e-9);
    // Mean of (i + 0.5) / 20 over i < pixels.
    EXPECT_NEAR(bins[b].mean_deg, pixels[b] / 40.0, 1e-6);
    // Mean of (255 - 2 i) / 255 over i < pixels.
    EXPECT_NEAR(bins[b].stated_percent, 100.0 * (255 - (pixels[b] - 1)) / 255,
                1e-9);
  }
  EXPECT_EQ(bins[4].pixels, 0);
  EXPECT_TRUE(std::isnan(bins[4].within_1deg_percent));
  EXPECT_NE(
      ConfidenceTable(bins).find("| 128 | 64 | 75.3 % | 31.2 % | 1.600 deg |"),
      std::string::npos);
  EXPECT_THROW(ErrorsByConfidence(rec, truth, Plane<uint8_t>(3, 1), {0}),
               InputError);
}

TEST(MetricsTest, FloorShrinksWithTheLightGrid) {
  TwoScreenOptions o;
  o.camera_width = 40;
  o.camera_height = 30;
  const mesoscan::Setup setup = MakeTwoScreenSetup(o);
  // Normals tilted so every reflection lands on the right screen.
  NormalMap truth(40, 30);
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x)
      truth(x, y) = Eigen::Vector3f(-0.3f + 0.003f * x, 0.1f - 0.006f * y, -1)
                        .normalized();
  double previous = 1e9;
  for (int g : {4, 16, 64}) {
    const LightGrid grid(setup, g, g);
    const Metrics m = Evaluate(LightGridFloor(setup, grid, truth), truth, {});
    EXPECT_EQ(m.recovered, 1200);
    EXPECT_LT(m.mean_deg, previous * 0.6);
    previous = m.mean_deg;
  }
  EXPECT_LT(previous, 0.5);
}

}  // namespace
}  // namespace mesoscan
