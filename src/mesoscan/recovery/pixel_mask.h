// Which pixels may get a normal: those the screens light beyond the camera's
// noise, optionally only the largest such region, and within a mask the user
// gives.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "mesoscan/util/image.h"

namespace mesoscan {

enum class MaskMode {
  kLit,      // every lit pixel
  kLargest,  // the largest 8-connected lit region, holes excepted (SOFAST's
             // rule for one facet; a relief's highlights are many regions)
  kAll,      // no test
};
std::string MaskModeName(MaskMode mode);
MaskMode ParseMaskMode(const std::string& name);  // throws InputError

// The camera's noise in one frame (counts, 16-bit scale), from `frame` (the
// black frame): 1.4826 MAD of the differences of horizontal neighbours, over
// sqrt 2. Scene structure barely reaches a black frame's neighbours.
double FrameNoise(PlaneView<const uint16_t> frame);

// 255 where a pixel may get a normal, else 0. `level` is white - black
// (counts); a pixel is lit when its level exceeds kLitSigmas noise sigmas of
// the difference of two frames (sqrt 2 `noise`), and at least one count.
constexpr double kLitSigmas = 4;
Plane<uint8_t> PixelMask(PlaneView<const float> level, double noise,
                         MaskMode mode);

// 255 where a pixel centre (x, y) of a width x height image lies inside
// `polygon` (image pixels, any winding; even-odd rule), else 0.
Plane<uint8_t> PolygonMask(const std::vector<Eigen::Vector2d>& polygon,
                           int width, int height);

// Clears every nonzero pixel of `mask` outside its largest region (holes in
// it stay as they are).
void KeepLargestRegion(Plane<uint8_t>* mask);

}  // namespace mesoscan
