// Normal-map recovery from single-source images (thesis 5.8), streamed: one
// image at a time, so memory does not grow with the number of lights. Also
// the decoded variant (5.6): single-source estimates i = T a, one light at a
// time, from the pattern images.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "mesoscan/decoding/light_map.h"
#include "mesoscan/decoding/threshold.h"
#include "mesoscan/util/image.h"

namespace mesoscan {

class SingleSourceAccumulator {
 public:
  SingleSourceAccumulator(int width, int height,
                          const ThresholdOptions& options);

  // Thresholds the image of `light` (fractions of full scale) and keeps, per
  // pixel, the light with the highest thresholded intensity.
  void Add(int light, PlaneView<const float> intensity);
  // The same for a 16-bit-scale capture.
  void Add(int light, PlaneView<const uint16_t> intensity);

  const LightMap& result() const { return map_; }
  LightMap TakeResult() { return std::move(map_); }

 private:
  ThresholdOptions options_;
  LightMap map_;
  Plane<float> scratch_;
};

// Decodes every single-source estimate (eq. 4.26) from the pattern images and
// feeds it to a SingleSourceAccumulator. `demultiplex` is lights x patterns.
LightMap RecoverDecoded(const Eigen::MatrixXf& demultiplex,
                        const std::vector<PlaneView<const uint16_t>>& patterns,
                        const ThresholdOptions& options);

}  // namespace mesoscan
