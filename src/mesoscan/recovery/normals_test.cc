#include "mesoscan/recovery/normals.h"

#include <gtest/gtest.h>

#include <random>

#include "mesoscan/geometry/default_setups.h"

namespace mesoscan {
namespace {

TEST(NormalsTest, RecoveredNormalReflectsTheViewOntoTheLight) {
  TwoScreenOptions o;
  o.camera_width = 32;
  o.camera_height = 24;
  const mesoscan::Setup setup = MakeTwoScreenSetup(o);
  const LightGrid grid(setup, 8, 8);
  const SurfacePoints points(setup);
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> light(0, 63);
  Plane<int32_t> lights(32, 24);
  for (std::size_t i = 0; i < lights.size(); ++i)
    lights.data()[i] = i % 7 == 0 ? -1 : light(rng);
  const NormalMap normals = NormalsFromLights(grid, points, lights.View());
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 32; ++x) {
      if (lights(x, y) < 0) {
        EXPECT_FALSE(HasNormal(normals(x, y)));
        continue;
      }
      const Eigen::Vector3d p = points(x, y).cast<double>();
      EXPECT_NEAR(setup.sample.normal.dot(p - setup.sample.point), 0.0,
                  1e-3);  // on the plane
      const Eigen::Vector3d n = normals(x, y).cast<double>(),
                            v = -p.normalized();
      const Eigen::Vector3d r = 2 * n.dot(v) * n - v;  // eq. 3.1
      const Eigen::Vector3d l = (grid.Position(lights(x, y)) - p).normalized();
      EXPECT_LT((r - l).norm(), 1e-5);
    }
}

}  // namespace
}  // namespace mesoscan

namespace mesoscan {
namespace {

TEST(SurfacePointsTest, MatchTheRayHitWithAndWithoutDistortion) {
  TwoScreenOptions o;
  o.camera_width = 40;
  o.camera_height = 30;
  mesoscan::Setup setup = MakeTwoScreenSetup(o);
  setup.sample.normal =
      Eigen::Vector3d(0.1, -0.05, -1).normalized();  // a tilted plane
  for (bool distorted : {false, true}) {
    if (distorted) setup.camera.distortion = {-0.15, 0.02, 0.001, 0.0005, 0};
    const SurfacePoints points(setup);
    for (int y = 0; y < 30; y += 3)
      for (int x = 0; x < 40; x += 3) {
        const Eigen::Vector3d ray = setup.camera.PixelRay(x, y);
        const Eigen::Vector3d expected = *setup.RayToSample(ray) * ray;
        EXPECT_LT((points(x, y).cast<double>() - expected).norm(), 1e-3)
            << distorted;
      }
  }
}

}  // namespace
}  // namespace mesoscan
