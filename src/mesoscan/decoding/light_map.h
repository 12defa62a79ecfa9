// What decoding produces: per pixel, the light whose highlight it saw.
#pragma once

#include <cstdint>

#include "mesoscan/util/image.h"

namespace mesoscan {

struct LightMap {
  Plane<int32_t> light;   // light index, -1 where no highlight was found
  Plane<float> strength;  // that highlight's intensity (fraction of full scale)

  LightMap() = default;
  LightMap(int width, int height)
      : light(width, height, -1), strength(width, height, 0.f) {}
};

}  // namespace mesoscan
