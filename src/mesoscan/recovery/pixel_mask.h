// Which pixels may get a normal: those the screens light (the white frame
// stands out of the capture's dark mode), optionally only the largest such
// region, and within a mask the user gives.
#pragma once

#include <cstdint>
#include <string>

#include "mesoscan/util/image.h"

namespace mesoscan {

enum class MaskMode {
  kLit,      // every lit pixel
  kLargest,  // the largest 8-connected lit region with its holes (SOFAST's
             // rule for one facet; a relief's highlights are many regions)
  kAll,      // no test
};
std::string MaskModeName(MaskMode mode);
MaskMode ParseMaskMode(const std::string& name);  // throws InputError

// The level above which a pixel of `level` (white - black, any scale) is
// lit: Otsu's split of its histogram into a dark and a lit class; where the
// dark class's mean is at most a quarter of the lit one's (a dark
// background: stray light on a wall, the gap between screens), 4 of its
// standard deviations above its mean (at most Otsu's split); otherwise below
// every pixel (a sample lit all over).
double LitThreshold(PlaneView<const float> level);

// 255 where a pixel may get a normal, else 0. `level` is white - black.
Plane<uint8_t> PixelMask(PlaneView<const float> level, MaskMode mode);

}  // namespace mesoscan
