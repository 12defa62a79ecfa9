// Photos of patterns shown without pre-compensation map back to the value
// each pixel saw through the display's measured response: per pixel, the
// share of the way from its black to its white level -> shown value / 255.
#pragma once

#include <cstdint>
#include <vector>

#include "mesoscan/geometry/setup.h"

namespace mesoscan {

class PhotoLinearisation {
 public:
  explicit PhotoLinearisation(const DisplayResponse& response);

  // The per-pixel constants of LineariseRow from its black and white levels
  // (camera values); a pixel whose white is not above its black maps to 0.
  static void PixelConstants(uint16_t black, uint16_t white, float* offset,
                             float* scale);
  // The same for a row of n pixels.
  static void RowConstants(const uint16_t* black, const uint16_t* white, int n,
                           float* offset, float* scale);
  // out[x] = shown value / 255 of photo row `row` (n pixels), from the
  // nearest of the table's steps.
  void LineariseRow(const uint16_t* row, const float* offset,
                    const float* scale, int n, float* out) const;
  // The same for one sample.
  float Linearise(uint16_t value, float offset, float scale) const;

 private:
  // Table steps over black .. white: finer than half a camera count for any
  // 16-bit range, so the nearest step costs no resolution (and one load).
  static constexpr int kSteps = 65536;
  std::vector<float> table_;           // kSteps + 1 shown value shares
};

}  // namespace mesoscan
