#include "mesoscan/recovery/normals.h"

#include "mesoscan/util/check.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan {

SurfacePoints::SurfacePoints(const Setup& setup)
    : width_(setup.camera.width), height_(setup.camera.height),
      cx_(static_cast<float>(setup.camera.K(0, 2))), cy_(static_cast<float>(setup.camera.K(1, 2))),
      inv_fx_(static_cast<float>(1 / setup.camera.K(0, 0))),
      inv_fy_(static_cast<float>(1 / setup.camera.K(1, 1))),
      skew_(static_cast<float>(setup.camera.K(0, 1) / setup.camera.K(1, 1))),
      normal_(setup.sample.normal.cast<float>()),
      offset_(static_cast<float>(setup.sample.normal.dot(setup.sample.point))) {
  if (setup.camera.HasDistortion()) rays_ = ComputeRayMap(setup.camera);
}

namespace {

Eigen::Vector3f NormalFrom(const Eigen::Vector3f& light_position, const Eigen::Vector3f& p) {
  const Eigen::Vector3f to_light = (light_position - p).normalized();  // eq. 5.4
  const Eigen::Vector3f to_camera = (-p).normalized();                 // eq. 5.5
  return (to_light + to_camera).normalized();                          // eq. 5.6
}

}  // namespace

NormalMap NormalsFromLights(const LightGrid& grid, const SurfacePoints& points,
                            const LightMap& map) {
  NormalMap normals = NormalsFromLights(grid, points, map.light.View());
  const int w = points.width();
  for (const LightMap::Refined& r : map.refined) {
    const int x = static_cast<int>(r.pixel % w), y = static_cast<int>(r.pixel / w);
    const Eigen::Vector3f p = points(x, y);
    if (map.light.data()[r.pixel] < 0 || !p.allFinite()) continue;
    Eigen::Vector3d position;
    normals.data()[r.pixel] =
        grid.PositionAt(r.column, r.row, &position) ? NormalFrom(position.cast<float>(), p) : NoNormal();
  }
  return normals;
}

NormalMap NormalsFromLights(const LightGrid& grid, const SurfacePoints& points,
                            PlaneView<const int32_t> light) {
  MESO_CHECK(light.width == points.width() && light.height == points.height());
  std::vector<Eigen::Vector3f> positions(grid.num_lights());
  for (int l = 0; l < grid.num_lights(); ++l) positions[l] = grid.Position(l).cast<float>();
  NormalMap normals(light.width, light.height);
  ParallelFor(0, light.height, [&](long y0, long y1) {
    for (long y = y0; y < y1; ++y) {
      const int32_t* l = light.Row(static_cast<int>(y));
      Eigen::Vector3f* out = normals.Row(static_cast<int>(y));
      for (int x = 0; x < light.width; ++x) {
        if (l[x] < 0) {
          out[x] = NoNormal();
          continue;
        }
        MESO_CHECK(l[x] < grid.num_lights());
        const Eigen::Vector3f p = points(x, static_cast<int>(y));
        out[x] = p.allFinite() ? NormalFrom(positions[l[x]], p) : NoNormal();
      }
    }
  });
  return normals;
}

}  // namespace mesoscan
