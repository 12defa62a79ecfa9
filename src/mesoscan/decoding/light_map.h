// What decoding produces: per pixel, the light whose highlight it saw.
#pragma once

#include <cstdint>
#include <vector>

#include "mesoscan/util/image.h"

namespace mesoscan {

struct LightMap {
  Plane<int32_t> light;   // light index, -1 where no highlight was found
  Plane<float> strength;  // that highlight's intensity (fraction of full scale)
  // Pixels that a decoder placed between lights: a continuous light-grid
  // position (column, row). Few pixels have one, so they are listed.
  struct Refined {
    int64_t pixel;  // y * width + x
    float column, row;
  };
  std::vector<Refined> refined;

  LightMap() = default;
  LightMap(int width, int height)
      : light(width, height, -1), strength(width, height, 0.f) {}
};

}  // namespace mesoscan
