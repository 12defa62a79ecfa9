#include "mesoscan/recovery/normals.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/util/error.h"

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

namespace mesoscan {
namespace {

TEST(RejectIsolatedNormalsTest, ChanceAgreementsAreRemovedAndSurfacesKept) {
  // A smooth field (normals tilting by 0.5 degree per pixel), seeded random
  // pixels replaced by normals 30-60 degrees off, and a few pixels left alone
  // in a hole: those two kinds go, every other normal stays.
  const int w = 40, h = 30;
  NormalMap normals(w, h);
  auto smooth = [](int x, int y) {
    const double a = 0.5 * M_PI / 180 * x, b = 0.3 * M_PI / 180 * y;
    return Eigen::Vector3f(std::sin(a), std::sin(b), -1).normalized();
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) normals(x, y) = smooth(x, y);
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> px(2, 27), py(2, h - 3);  // off the hole
  std::uniform_real_distribution<double> tilt(30, 60);
  Plane<uint8_t> planted(w, h, 0);
  for (int k = 0; k < 12; ++k) {
    const int x = px(rng), y = py(rng);
    bool near = false;  // planted pixels apart: a pair could agree
    for (int v = y - 1; v <= y + 1; ++v)
      for (int u = x - 1; u <= x + 1; ++u) near = near || planted(u, v);
    if (near) continue;
    const double t = tilt(rng) * M_PI / 180;
    normals(x, y) = Eigen::Vector3f(std::sin(t), 0, -std::cos(t));
    planted(x, y) = 1;
  }
  // A hole of 5 x 5 with its centre kept: no neighbours at all.
  for (int y = 20; y < 25; ++y)
    for (int x = 30; x < 35; ++x)
      if (x != 32 || y != 22) normals(x, y) = NoNormal();
  NormalMap filtered = normals.Clone();
  const long rejected = RejectIsolatedNormals(NeighbourOptions(), &filtered);
  long planted_count = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      planted_count += planted(x, y);
      const bool in_hole = x >= 29 && x <= 35 && y >= 19 && y <= 25;
      if (planted(x, y) || (x == 32 && y == 22)) {
        EXPECT_FALSE(HasNormal(filtered(x, y))) << x << " " << y;
      } else if (!in_hole && HasNormal(normals(x, y))) {
        // A smooth pixel next to two planted ones still has 6 neighbours.
        EXPECT_TRUE(HasNormal(filtered(x, y))) << x << " " << y;
      }
    }
  EXPECT_GE(rejected, planted_count + 1);
  NeighbourOptions off;
  off.min_neighbours = 0;
  NormalMap same = normals.Clone();
  EXPECT_EQ(RejectIsolatedNormals(off, &same), 0);
  NeighbourOptions bad;
  bad.min_neighbours = 9;
  EXPECT_THROW(RejectIsolatedNormals(bad, &same), InputError);
  bad = NeighbourOptions();
  bad.max_degrees = 0;
  EXPECT_THROW(RejectIsolatedNormals(bad, &same), InputError);
}

}  // namespace
}  // namespace mesoscan

namespace mesoscan {
namespace {

// Random desktop positions: their screen points are the setup's, the
// normals reflect the view onto them (at the plane, and at a height along
// each ray), and only pixels with a normal keep their points.
TEST(ScreenPointNormalsTest, PositionsGivePointsAndNormalsReflectingOntoThem) {
  TwoScreenOptions o;
  o.camera_width = 32;
  o.camera_height = 24;
  const mesoscan::Setup setup = MakeTwoScreenSetup(o);
  const SurfacePoints points(setup);
  PhaseMap map(32, 24);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> ux(-10, setup.DesktopWidth() + 10),
      uy(0, setup.DesktopHeight() - 1);
  for (std::size_t i = 0; i < map.x.size(); ++i) {
    map.x.data()[i] = i % 5 == 0 ? NAN : static_cast<float>(ux(rng));
    map.y.data()[i] = static_cast<float>(uy(rng));
  }
  ScreenPointMap screen_points = ScreenPointsFromPositions(setup, map);
  Plane<float> height(32, 24, 2.5f);
  height(3, 3) = NAN;  // on the plane
  const float c =
      static_cast<float>(setup.sample.point.dot(setup.sample.normal));
  for (const Plane<float>* h : {static_cast<const Plane<float>*>(nullptr),
                                static_cast<const Plane<float>*>(&height)}) {
    const NormalMap normals =
        NormalsFromScreenPoints(setup, points, screen_points, h);
    for (int y = 0; y < 24; ++y)
      for (int x = 0; x < 32; ++x) {
        Eigen::Vector3d q;
        const int s =
            std::isfinite(map.x(x, y))
                ? DesktopPointInCamera(setup, map.x(x, y), map.y(x, y), &q)
                : -1;
        ASSERT_EQ(screen_points.screen(x, y), s + 1);
        if (s < 0) {
          EXPECT_FALSE(HasNormal(normals(x, y)));
          continue;
        }
        EXPECT_LT((screen_points.point(x, y).cast<double>() - q).norm(), 1e-3);
        Eigen::Vector3d p = points(x, y).cast<double>();
        if (h && std::isfinite((*h)(x, y))) p *= ((*h)(x, y) + c) / c;
        const Eigen::Vector3d n = normals(x, y).cast<double>(),
                              v = -p.normalized();
        const Eigen::Vector3d r = 2 * n.dot(v) * n - v;  // eq. 3.1
        EXPECT_LT((r - (q - p).normalized()).norm(), 1e-5);
      }
  }
  NormalMap normals = NormalsFromScreenPoints(setup, points, screen_points);
  // The one-pass form gives the same points and normals.
  NormalMap one_pass;
  const ScreenPointMap same =
      ScreenPointsFromPositions(setup, map, &points, &one_pass);
  for (std::size_t i = 0; i < normals.size(); ++i) {
    ASSERT_EQ(same.screen.data()[i], screen_points.screen.data()[i]);
    ASSERT_EQ(HasNormal(one_pass.data()[i]), HasNormal(normals.data()[i]));
    if (HasNormal(normals.data()[i]))
      EXPECT_EQ(one_pass.data()[i], normals.data()[i]);
  }
  normals(7, 7) = NoNormal();
  KeepScreenPointsWithNormals(normals, &screen_points);
  EXPECT_EQ(screen_points.screen(7, 7), 0);
  EXPECT_FALSE(screen_points.point(7, 7).allFinite());
  long kept = 0;
  for (std::size_t i = 0; i < normals.size(); ++i) {
    EXPECT_EQ(HasNormal(normals.data()[i]), screen_points.screen.data()[i] > 0);
    kept += screen_points.screen.data()[i] > 0;
  }
  EXPECT_GT(kept, 500);  // most of the 768 pixels see a screen
}

}  // namespace
}  // namespace mesoscan
