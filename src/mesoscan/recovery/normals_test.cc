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
  const Plane<Eigen::Vector3f> points = ComputeSurfacePoints(setup);
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> light(0, 63);
  Plane<int32_t> lights(32, 24);
  for (std::size_t i = 0; i < lights.size(); ++i) lights.data()[i] = i % 7 == 0 ? -1 : light(rng);
  const NormalMap normals = NormalsFromLights(grid, points, lights.View());
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 32; ++x) {
      if (lights(x, y) < 0) {
        EXPECT_FALSE(HasNormal(normals(x, y)));
        continue;
      }
      const Eigen::Vector3d p = points(x, y).cast<double>();
      EXPECT_NEAR(setup.sample.normal.dot(p - setup.sample.point), 0.0, 1e-3);  // on the plane
      const Eigen::Vector3d n = normals(x, y).cast<double>(), v = -p.normalized();
      const Eigen::Vector3d r = 2 * n.dot(v) * n - v;  // eq. 3.1
      const Eigen::Vector3d l = (grid.Position(lights(x, y)) - p).normalized();
      EXPECT_LT((r - l).norm(), 1e-5);
    }
}

}  // namespace
}  // namespace mesoscan
