#include "mesoscan/decoding/threshold.h"

#include <algorithm>
#include <cmath>

#include "mesoscan/util/error.h"

namespace mesoscan {

void ThresholdOptions::Check() const {
  Require(threshold >= 0 && threshold <= 1, "threshold",
          "t must be in [0, 1] (a fraction of full scale)");
  Require(range > 0 && range <= 1, "range", "r must be in (0, 1]");
}

float ImageMax(PlaneView<const float> image) {
  float h = 0;
  for (int y = 0; y < image.height; ++y) {
    const float* row = image.Row(y);
    for (int x = 0; x < image.width; ++x)
      if (std::isfinite(row[x])) h = std::max(h, row[x]);
  }
  return h;
}

Plane<float> SpecularityField(PlaneView<const float> intensity,
                              const ThresholdOptions& options) {
  options.Check();
  const float low =
      std::max(static_cast<float>(options.threshold),
               ImageMax(intensity) - static_cast<float>(options.range));
  Plane<float> field(intensity.width, intensity.height, 0.f);
  for (int y = 0; y < intensity.height; ++y) {
    const float* in = intensity.Row(y);
    float* out = field.Row(y);
    for (int x = 0; x < intensity.width; ++x)
      if (in[x] >= low && in[x] > 0) out[x] = in[x];
  }
  return field;
}

}  // namespace mesoscan
