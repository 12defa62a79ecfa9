// Gray codes of screen columns and rows (with complements), shown so that a
// photo tells, per camera pixel, which screen pixel it sees: the many
// screen-camera correspondences of the chrome-ball calibration. Pixels whose
// footprint covers many screen pixels lose the finest bits (pattern and
// complement agree); they keep the interval their confident bits give.
#pragma once

#include <cstdint>
#include <vector>

#include "mesoscan/geometry/setup.h"
#include "mesoscan/util/image.h"

namespace mesoscan {

// Bits per axis: ceil(log2(size)).
int ScreenCodeBits(int size);

// Full-screen images in capture order: for x then y, from the most
// significant bit, each pattern followed by its complement (255 = on).
std::vector<Plane<uint8_t>> ScreenCodePatterns(const Screen& screen);

struct ScreenCodeOptions {
  int min_contrast = 10;  // |pattern - complement| for a bit, levels
  double min_relative_contrast = 0.5;  // and at least this share of the
                                       // pixel's strongest bit: a footprint
                                       // straddling a stripe stops the bits
  int max_uncertainty_px = 64;         // wider intervals are not decoded
  void Check() const;
};

// Per camera pixel the decoded screen position (pixel units, the centre of
// the interval its confident bits allow) and the interval's width; NaN
// where the pixel does not see the screen or is too uncertain.
struct ScreenPositionMap {
  Plane<float> sx, sy;
  Plane<float> width_x, width_y;
};

ScreenPositionMap DecodeScreenCode(const std::vector<Plane<uint8_t>>& photos,
                                   const Screen& screen,
                                   const ScreenCodeOptions& options);

}  // namespace mesoscan
