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

TEST(MetricsTest, SizeMismatchIsAnError) {
  NormalMap a(4, 2), b(3, 2);
  EXPECT_THROW(Evaluate(a, b, {}), InputError);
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
