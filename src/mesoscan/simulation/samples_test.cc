#include "mesoscan/simulation/samples.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mesoscan/io/normal_map_io.h"
#include "mesoscan/io/npy.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/test_util.h"

namespace mesoscan {
namespace {

TEST(SamplesTest, BuiltInsGiveUnitNormalsFacingUp) {
  for (const std::string& name : BuiltInSampleNames()) {
    const auto sample = MakeBuiltInSample(name);
    for (double u = -20; u <= 20; u += 0.37)
      for (double v = -15; v <= 15; v += 0.41) {
        const Eigen::Vector3d n = sample->NormalAt(u, v);
        ASSERT_NEAR(n.norm(), 1.0, 1e-9) << name;
        ASSERT_GT(n.z(), 0.2) << name;
      }
  }
  EXPECT_THROW(MakeBuiltInSample("teapot"), InputError);
}

TEST(SamplesTest, BumpNormalsMatchTheAnalyticGradient) {
  // Bumps every 8 mm: h = sum exp(-r^2 / 2 s^2), dh/du = sum -du/s^2 h_k.
  const auto sample = MakeBuiltInSample("bumps");
  const double s = 1.8, u = 0.9, v = -0.4;
  double hu = 0, hv = 0;
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j) {
      const double du = u - 8 * i, dv = v - 8 * j;
      const double h = std::exp(-(du * du + dv * dv) / (2 * s * s));
      hu += -du / (s * s) * h;
      hv += -dv / (s * s) * h;
    }
  // Central differences with a 1e-4 mm step: error ~1e-8 in slope.
  const Eigen::Vector3d expected = Eigen::Vector3d(-hu, -hv, 1).normalized();
  EXPECT_LT((sample->NormalAt(u, v) - expected).norm(), 1e-6);
}

TEST(SamplesTest, HeightMapPlaneGivesItsSlope) {
  const auto dir = FreshTempDir("heightmap");
  const int w = 20, h = 10;
  std::vector<float> values(w * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) values[y * w + x] = 0.5f * x - 0.25f * y;
  WriteNpy(dir / "h.npy", {size_t(h), size_t(w)}, values.data());
  // 0.5 units per pixel along u at 0.1 mm/unit and 0.2 mm/pixel: slope 0.25;
  // rows go down, v goes up: slope along v is +0.125.
  const auto sample = LoadHeightMapSample(dir / "h.npy", 0.2, 0.1);
  const Eigen::Vector3d expected =
      Eigen::Vector3d(-0.25, -0.125, 1).normalized();
  EXPECT_LT((sample->NormalAt(0.3, -0.2) - expected).norm(), 1e-6);
  EXPECT_THROW(LoadHeightMapSample(dir / "h.npy", 0.0, 0.1), InputError);
  EXPECT_THROW(LoadHeightMapSample(dir / "h.npy", 0.2, -1), InputError);
  values[5] = std::numeric_limits<float>::quiet_NaN();
  WriteNpy(dir / "nan.npy", {size_t(h), size_t(w)}, values.data());
  EXPECT_THROW(LoadHeightMapSample(dir / "nan.npy", 0.2, 0.1), InputError);
}

// A built-in relief written as a height map and loaded back is the same
// relief: at every grid point away from the border the loaded normal
// (central differences of the grid) matches the analytic one (measured max
// 0.006 degrees on the bumps, 0.041 on the coin at 0.05 mm); a flipped row
// order or axis would cost degrees.
TEST(SamplesTest, BuiltInHeightMapLoadsBackAsTheSameRelief) {
  const std::filesystem::path dir = FreshTempDir("height_map_round_trip");
  const int w = 120, h = 90;
  const double pitch = 0.05;
  for (const std::string name : {"bumps", "coin"}) {
    const Plane<float> map = BuiltInHeightMap(name, w, h, pitch);
    const std::filesystem::path path = dir / (name + ".npy");
    WriteNpy(path, {std::size_t(h), std::size_t(w)}, map.data());
    const std::unique_ptr<Sample> loaded = LoadHeightMapSample(path, pitch, 1);
    const std::unique_ptr<Sample> truth = MakeBuiltInSample(name);
    double worst = 0, sum = 0;
    long count = 0;
    for (int y = 1; y + 1 < h; ++y)
      for (int x = 1; x + 1 < w; ++x) {
        const double u = (x - (w - 1) / 2.0) * pitch;
        const double v = -(y - (h - 1) / 2.0) * pitch;
        const double deg =
            std::acos(std::clamp(
                loaded->NormalAt(u, v).dot(truth->NormalAt(u, v)), -1.0, 1.0)) *
            180 / M_PI;
        worst = std::max(worst, deg);
        sum += deg;
        ++count;
      }
    EXPECT_LT(worst, 0.5) << name;
    EXPECT_LT(sum / count, 0.1) << name;
  }
  const Plane<float> flat = BuiltInHeightMap("flat", 4, 3, 0.1);
  for (std::size_t i = 0; i < flat.size(); ++i) EXPECT_EQ(flat.data()[i], 0.f);
  EXPECT_THROW(BuiltInHeightMap("nope", 4, 3, 0.1), InputError);
  EXPECT_THROW(BuiltInHeightMap("wall", 1, 3, 0.1), InputError);
  EXPECT_THROW(BuiltInHeightMap("wall", 4, 3, 0), InputError);
}

TEST(SamplesTest, NormalMapPngIsSampledAtItsPixels) {
  const auto dir = FreshTempDir("normalmap");
  NormalMap map(5, 3);
  for (std::size_t i = 0; i < map.size(); ++i)
    map.data()[i] = Eigen::Vector3f(0.1f * (i % 5), 0.2f, 1).normalized();
  WriteNormalsPng(dir / "n.png", map, Eigen::Matrix3f::Identity());
  const auto sample = LoadNormalMapSample(dir / "n.png", 1.0);
  // Pixel (3, 1) sits at u = 3 - 2 = 1, v = -(1 - 1) = 0.
  EXPECT_LT((sample->NormalAt(1, 0) - map(3, 1).cast<double>()).norm(), 1e-4);
}

}  // namespace
}  // namespace mesoscan
