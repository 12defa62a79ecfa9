// What decoding produces: per pixel, the light whose highlight it saw.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>

#include "mesoscan/util/image.h"

namespace mesoscan {

struct LightMap {
  Plane<int32_t> light;   // light index, -1 where no highlight was found
  Plane<float> strength;  // that highlight's intensity (fraction of full scale)
  // Continuous light-grid position (column, row), where a decoder knows the
  // highlight lies between lights; NaN where `light` alone holds the answer.
  Plane<Eigen::Vector2f> position;

  LightMap() = default;
  LightMap(int width, int height)
      : light(width, height, -1), strength(width, height, 0.f),
        position(width, height,
                 Eigen::Vector2f::Constant(std::numeric_limits<float>::quiet_NaN())) {}
};

}  // namespace mesoscan
