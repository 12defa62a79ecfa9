// Diffuse fallback (thesis ch. 8): pixels without a highlight get a
// photometric-stereo normal (Woodham 1980) from their diffuse response to
// the patterns. Each pattern lights the screens' cells differently, so a
// Lambertian point of normal N and albedo a answers I_j - black = a N . D_j
// (D_j from illumination/screen_light.h); least squares over the patterns
// gives g = a N.
#pragma once

#include <cstdint>
#include <vector>

#include "mesoscan/geometry/setup.h"
#include "mesoscan/illumination/model.h"
#include "mesoscan/io/normal_map_io.h"
#include "mesoscan/util/image.h"

namespace mesoscan {

struct DiffuseFallbackOptions {
  double min_level = 0.003;  // brightest response - black below this
                             // (fraction of full scale): too dark
  double max_misfit = 0.15;  // RMS misfit / brightest response above this:
                             // not Lambertian (a highlight, a shadow)
  int cell_px = 32;          // screen cells (pixels a side)
  int step = 8;              // camera-pixel spacing of the D_j grid
  double lcd_falloff = 0.0;  // the display's cos^k, if measured
  void Check() const;        // throws InputError
};

// Fills pixels of `normals` that have none; sets `diffuse` to 255 there (it
// is resized to the image). `patterns` in the model's order (16-bit scale);
// `black` may be empty. Returns the number of pixels filled.
long DiffuseFallback(const Model& model, const Setup& setup,
                     const std::vector<PlaneView<const uint16_t>>& patterns,
                     PlaneView<const uint16_t> black,
                     const DiffuseFallbackOptions& options, NormalMap* normals,
                     Plane<uint8_t>* diffuse);

}  // namespace mesoscan
