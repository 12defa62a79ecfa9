// Pictures of results: angular-error maps and relit normal maps.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "mesoscan/io/normal_map_io.h"

namespace mesoscan {

// RGB8 (width*height*3): angular error from 0 (blue) to max_deg (red) and
// beyond (white); black where either map has no normal.
std::vector<uint8_t> ErrorMapRgb(const NormalMap& recovered,
                                 const NormalMap& truth, double max_deg);

// Grey8: the normal map lit by a distant light along `to_light` (camera
// frame), Lambertian plus a little ambient, as the thesis's bump-mapped
// figures; black where there is no normal.
std::vector<uint8_t> ShadeGray(const NormalMap& normals,
                               const Eigen::Vector3f& to_light);

}  // namespace mesoscan
