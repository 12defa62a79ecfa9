// Normals from decoded lights (thesis eq. 5.4-5.6): the surface point of a
// pixel is its ray's hit on the base plane, L points to the light's block
// centre, V to the camera centre, N = (L + V) / |L + V|.
#pragma once

#include <cstdint>

#include "mesoscan/decoding/light_map.h"
#include "mesoscan/geometry/light_grid.h"
#include "mesoscan/geometry/setup.h"
#include "mesoscan/io/normal_map_io.h"
#include "mesoscan/util/image.h"

namespace mesoscan {

// Per pixel: the base-plane point in the camera frame (NaN where the ray
// misses the plane), computed once per setup.
Plane<Eigen::Vector3f> ComputeSurfacePoints(const Setup& setup);

// `light` holds light indices, -1 for none; `points` from ComputeSurfacePoints.
NormalMap NormalsFromLights(const LightGrid& grid,
                            const Plane<Eigen::Vector3f>& points,
                            PlaneView<const int32_t> light);
// The same, using the map's continuous positions where it has them.
NormalMap NormalsFromLights(const LightGrid& grid,
                            const Plane<Eigen::Vector3f>& points, const LightMap& map);

}  // namespace mesoscan
