// Removal of the diffuse reflection of the lit screens before decoding. On a
// dielectric (plastic, paint, tape) most of the white level is the diffuse
// reflection of the whole lit screen, and it follows each pattern's lit
// area: it shifts the phase of screen-wide periods and decides the coarse
// bits of light-grid codes. The screens' emission under every pattern is
// known, so the diffuse part of each photo is predicted up to one scale per
// pixel (a Lambertian point on the base plane, illumination/screen_light.h);
// the scale is the white level minus the specular level that the patterns
// with no predicted diffuse contrast show. The photos minus the prediction
// are decoded as a specular capture.
#pragma once

#include <cstdint>
#include <vector>

#include "mesoscan/geometry/setup.h"
#include "mesoscan/illumination/model.h"
#include "mesoscan/util/image.h"

namespace mesoscan {

struct DiffuseRemovalOptions {
  bool enabled = true;
  int cell_px = 32;  // screen cells of the prediction (pixels a side)
  int grid = 64;     // prediction nodes along the image's longer side (the
                     // prediction varies slowly across the image)
  // A complement pair (or period) is quiet when the diffuse contrast it is
  // predicted to show is below this share of the diffuse white level: its
  // photos show the specular level alone. Fine stripes and periods are.
  double quiet = 0.05;
  // Light-grid codes, patterns linearised by the display's response, and a
  // phase pixel with one diffuse estimate only: the prediction (a
  // Lambertian base plane, a display without falloff) is good to about
  // this share of the diffuse level; a pixel whose specular level does not
  // clear it gets no normal: the prediction's error could decide its bits
  // or phases. A pre-compensated phase pixel's uncertainty is measured
  // instead: the disagreement of its two diffuse estimates (quiet periods
  // against the screen-wide ones or the fit, at least `consistent` of the
  // level), which must leave a highlight and must not move any period by a
  // quarter of the next finer one.
  double accuracy = 0.2;
  // The removal runs when the median pixel's diffuse share of the white
  // level, as the coarse patterns tell it, is at least this: a dielectric
  // (4 % Fresnel over any albedo of note: 0.5 and more). A mirror or a
  // metal shows about 0, a wide glossy lobe 0.1 or less; their fine
  // patterns' faded contrast is not diffuse light.
  double dielectric_share = 0.3;
  double lcd_falloff = 0;  // the display's emission falloff cos^k
  // Fit each pixel's albedo x normal to what it shows: complement codes to
  // their coarse bits, phase models to their periods' phasors at the screen
  // position they decode to (searched where the base plane's prediction
  // decodes none: a tilted facet; pre-compensated phase patterns only,
  // whose highlight is a sinusoid). Off: the base plane's prediction.
  bool fit_normal = true;
  // Phase models: the base plane's prediction stands where the screen-wide
  // periods' diffuse level and the quiet ones' agree to this share of the
  // white level (most pixels of a gently curved sample: the fit is costly);
  // elsewhere each pixel's own is fitted. Negative: fit every pixel.
  double consistent = 0.02;
  // ... and where the base plane's prediction, taken out, leaves periods
  // that disagree (by 0.15 of a period): with screens on two sides a tilt
  // moves diffuse light from one to the other, which shifts the screen-wide
  // phases and not the level. Where such a pixel's fit does not clear the
  // refusal, the base plane's prediction is tested instead.
  bool unwrap_test = true;
  void Check() const;  // throws InputError
};

struct DiffuseRemovalReport {
  bool applied = false;  // the capture looked dielectric and was changed
  long lit = 0;          // pixels changed or refused (the mask's, with a level)
  // Median over a lattice of pixels of the coarse patterns' diffuse level /
  // (white - black): about 0 for a mirror or a metal, 0.7-0.8 for plastic.
  double diffuse_share = 0;
  long refused = 0;  // pixels whose specular level does not clear their
                     // diffuse level's uncertainty: left without a level
  long fitted = 0;   // pixels whose own albedo x normal was fitted
};

// True for the models the removal handles: coded models with complements
// (an all-on pattern and its all-off complement give the level) and
// PHASESHIFT models (with a white frame).
bool RemovesDiffuse(const Model& model);

// Subtracts each pixel's predicted diffuse light from `patterns` (the
// model's order, camera values) and `white`, in place; refused pixels get
// a level of 0 (their all-on pattern, or white, set to the all-off
// pattern, or black). `black` may be empty; `mask` (optional, nonzero:
// may) limits the pixels; `emitted` maps a shown value to emitted light
// (share of full on). Returns what it did; leaves everything as it was when
// the model is not one it handles or the capture has no level to scale by.
DiffuseRemovalReport RemoveDiffuse(const Model& model, const Setup& setup,
                                   const std::array<float, 256>& emitted,
                                   const DiffuseRemovalOptions& options,
                                   std::vector<Plane<uint16_t>>* patterns,
                                   PlaneView<const uint16_t> black,
                                   Plane<uint16_t>* white,
                                   PlaneView<const uint8_t> mask);

}  // namespace mesoscan
