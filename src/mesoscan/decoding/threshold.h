// Thresholding of intensities into specularity fields (thesis 3.4.4, 5.7):
// a pixel holds a highlight when I >= t and I lies within [h - r, h], h the
// highest intensity of the image. Intensities are fractions of full scale.
#pragma once

#include "mesoscan/util/image.h"

namespace mesoscan {

struct ThresholdOptions {
  double threshold = 0.1;  // t: lowest intensity that counts as a highlight
  double range = 1.0;      // r: keep only intensities >= h - r (1 = no limit)
  void Check() const;      // throws InputError unless 0 <= t <= 1, 0 < r <= 1
};

// Highest finite value of the image (0 for an empty one).
float ImageMax(PlaneView<const float> image);

// The specularity field F_s (eq. 3.4) keeping the intensity where F_s = 1 and
// 0 elsewhere, as the thesis's implementation stores it.
Plane<float> SpecularityField(PlaneView<const float> intensity,
                              const ThresholdOptions& options);

}  // namespace mesoscan
