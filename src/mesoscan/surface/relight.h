// Relighting a recovered normal map under a virtual light (the thesis's
// bump-mapped figures 6.11c, 6.13c): Lambert plus Blinn-Phong, viewer along
// the sample's z.
#pragma once

#include <Eigen/Core>

#include "mesoscan/io/normal_map_io.h"
#include "mesoscan/util/image.h"

namespace mesoscan {

struct RelightOptions {
  Eigen::Vector3d light{-1, 1, 1.5};  // direction to the light, sample frame
                                      // (default: from the upper left)
  double ambient = 0.08;
  double diffuse = 0.75;
  double specular = 0.35;
  double shininess = 60;  // Blinn-Phong exponent
  void Check() const;     // throws InputError
};

// 8-bit grey image; 0 where there is no normal. Normals in the sample frame.
Plane<uint8_t> Relight(const NormalMap& normals_in_sample,
                       const RelightOptions& options);

}  // namespace mesoscan
