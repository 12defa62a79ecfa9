#include "mesoscan/recovery/normals.h"

#include "mesoscan/util/check.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan {

Plane<Eigen::Vector3f> ComputeSurfacePoints(const Setup& setup) {
  Plane<Eigen::Vector3f> points = ComputeRayMap(setup.camera);
  const Eigen::Vector3f n = setup.sample.normal.cast<float>();
  const float d = static_cast<float>(setup.sample.normal.dot(setup.sample.point));
  ParallelFor(0, points.height(), [&](long y0, long y1) {
    for (long y = y0; y < y1; ++y) {
      Eigen::Vector3f* row = points.Row(static_cast<int>(y));
      for (int x = 0; x < points.width(); ++x) {
        const float denom = n.dot(row[x]);
        const float t = denom != 0 ? d / denom : -1.f;
        row[x] = t > 0 ? Eigen::Vector3f(t * row[x]) : NoNormal();
      }
    }
  });
  return points;
}

namespace {

Eigen::Vector3f NormalFrom(const Eigen::Vector3f& light_position, const Eigen::Vector3f& p) {
  const Eigen::Vector3f to_light = (light_position - p).normalized();  // eq. 5.4
  const Eigen::Vector3f to_camera = (-p).normalized();                 // eq. 5.5
  return (to_light + to_camera).normalized();                          // eq. 5.6
}

}  // namespace

NormalMap NormalsFromLights(const LightGrid& grid, const Plane<Eigen::Vector3f>& points,
                            const LightMap& map) {
  NormalMap normals = NormalsFromLights(grid, points, map.light.View());
  for (const LightMap::Refined& r : map.refined) {
    if (map.light.data()[r.pixel] < 0 || !points.data()[r.pixel].allFinite()) continue;
    Eigen::Vector3d position;
    normals.data()[r.pixel] = grid.PositionAt(r.column, r.row, &position)
                                  ? NormalFrom(position.cast<float>(), points.data()[r.pixel])
                                  : NoNormal();
  }
  return normals;
}

NormalMap NormalsFromLights(const LightGrid& grid,
                            const Plane<Eigen::Vector3f>& points,
                            PlaneView<const int32_t> light) {
  MESO_CHECK(light.width == points.width() && light.height == points.height());
  std::vector<Eigen::Vector3f> positions(grid.num_lights());
  for (int l = 0; l < grid.num_lights(); ++l) positions[l] = grid.Position(l).cast<float>();
  NormalMap normals(light.width, light.height);
  ParallelFor(0, light.height, [&](long y0, long y1) {
    for (long y = y0; y < y1; ++y) {
      const int32_t* l = light.Row(static_cast<int>(y));
      const Eigen::Vector3f* p = points.Row(static_cast<int>(y));
      Eigen::Vector3f* out = normals.Row(static_cast<int>(y));
      for (int x = 0; x < light.width; ++x) {
        if (l[x] < 0 || !p[x].allFinite()) {
          out[x] = NoNormal();
          continue;
        }
        MESO_CHECK(l[x] < grid.num_lights());
        out[x] = NormalFrom(positions[l[x]], p[x]);
      }
    }
  });
  return normals;
}

}  // namespace mesoscan
