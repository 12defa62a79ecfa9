#include "mesoscan/geometry/camera.h"

#include <gtest/gtest.h>

#include <random>

namespace mesoscan {
namespace {

Camera TestCamera(bool distorted) {
  Camera c;
  c.width = 64;
  c.height = 48;
  c.K << 80, 0, 31.5, 0, 82, 23.5, 0, 0, 1;
  if (distorted) c.distortion = {-0.2, 0.05, 0.001, -0.002, 0.0};
  return c;
}

TEST(CameraTest, ProjectInvertsPixelRaySeededRandom) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 63), v(0, 47);
  for (bool distorted : {false, true}) {
    const Camera c = TestCamera(distorted);
    for (int i = 0; i < 50; ++i) {
      const Eigen::Vector2d px(u(rng), v(rng));
      const Eigen::Vector3d ray = c.PixelRay(px.x(), px.y());
      EXPECT_NEAR(ray.norm(), 1.0, 1e-12);
      // undistortPoints iterates; 1e-3 px is far below any decoding error.
      EXPECT_LT((c.Project(ray * 300.0) - px).norm(), 1e-3);
    }
  }
}

TEST(CameraTest, RayMapMatchesPixelRay) {
  for (bool distorted : {false, true}) {
    const Camera c = TestCamera(distorted);
    const auto rays = ComputeRayMap(c);
    for (int y = 0; y < c.height; y += 7)
      for (int x = 0; x < c.width; x += 5)
        EXPECT_LT((rays(x, y).cast<double>() - c.PixelRay(x, y)).norm(), 1e-6);
  }
}

TEST(CameraTest, PrincipalPointLooksForward) {
  const Camera c = TestCamera(false);
  EXPECT_LT((c.PixelRay(31.5, 23.5) - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
}

}  // namespace
}  // namespace mesoscan
