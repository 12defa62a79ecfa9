// Rejection of glossy spill: a pixel whose mirror reflection falls off the
// screens (into the gap between them, past an edge) still catches the tail
// of its glossy lobe from the nearest lit lights, and decodes to a light at
// the screen's edge with a wrong normal. Its white level (all lights on minus
// all off) is then below half of what the whole lobe would give. The full
// lobe's level is the density of lights per steradian at the decoded light
// (d^2 / (block area * cos of the emission angle)) times one constant for the
// sample, estimated from pixels decoded to lights away from every screen edge,
// times cos^k of the emission angle: the LCD's angular falloff (thesis fig.
// 4.1), with k fitted on those same pixels.
// Only pixels decoded to lights near a screen's edge can be spill, so only
// they are tested. Assumes one material (gloss) over the sample.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "mesoscan/decoding/light_map.h"
#include "mesoscan/geometry/light_grid.h"
#include "mesoscan/recovery/normals.h"
#include "mesoscan/util/image.h"

namespace mesoscan {

struct SpillOptions {
  double min_lobe_fraction = 0.5;  // reject below this share of the full lobe;
                                   // 0.5 keeps exactly the reflections that
                                   // land on a screen; 0 turns rejection off
  double edge_margin = 0.15;       // share of a screen's lights, from each
                                   // edge, whose pixels are tested; the
                                   // others give the full-lobe reference
  int min_reference_pixels = 20;   // fewer interior pixels: rejection skipped
  double max_reference_spread = 0.15;  // interquartile range / median of the
                                       // interior levels above which the lobe
                                       // is narrower than the lights: skipped
  void Check() const;                  // throws InputError
};

// `white` is the white level per pixel (fraction of full scale); pixels of
// `map` that fail get light -1. Returns the number of pixels rejected.
long RejectSpill(const LightGrid& grid, const Setup& setup,
                 const SurfacePoints& points, PlaneView<const float> white,
                 const SpillOptions& options, LightMap* map);

}  // namespace mesoscan
