// Decoding of phase-shift captures (PHASESHIFT models): per pixel and axis,
// the phase and amplitude of every period (N-step least squares), unwrapped
// from coarse to fine for each candidate position the coarsest period
// allows; exactly one candidate must be consistent with every period. The
// result is a sub-pixel desktop position, the centroid of what the pixel's
// lobe saw, and how much each period's contrast faded (the lobe's width).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "mesoscan/geometry/setup.h"
#include "mesoscan/illumination/model.h"
#include "mesoscan/util/image.h"

namespace mesoscan {

struct PhaseDecodeOptions {
  double min_white = 0.01;      // white - black below this (fraction of full
                                // scale): no highlight
  double min_modulation = 0.2;  // a period counts when its contrast is at
                                // least this share of the best period's
  double noise_factor = 4;  // ... and its amplitude at least this many times
                            // the capture's amplitude noise (estimated from
                            // the fits' residuals; pure noise exceeds 4 sigma
                            // in 3e-4 of the fits); 0: off
  // A period of at least half the desktop needs this share of the best
  // contrast the capture shows under such periods (its 95th percentile over
  // the lit pixels, at most a full swing): below it, diffuse light from the
  // lit half of the screen (a dielectric) is mixed in and has shifted the
  // phase.
  double min_coarse_contrast = 0.85;  // 0: off
  double trusted_modulation = 0.5;    // a period this contrasty (share of
                                      // the best period's) that
                                      // disagrees rejects the position; a
                                      // fainter one is only left out (with
                                      // finer ones), unless that would leave
                                      // the coarsest period alone
  double max_disagreement = 0.15;     // every used period must place the pixel
                                      // within this many of its periods of the
                                      // joint position, and no other candidate
                                      // may agree nearly as well
  double search_disagreement = 0.03;  // ... in a search over candidates (no
                                      // period covers the desktop): this,
                                      // or the pixel's phase noise times
                                      // noise_factor, if larger
  // Every period's relative contrast must lie within this of what one
  // Gaussian lobe (fitted to the coarsest and finest) predicts; else the
  // footprint saw two places (a crease, an edge): rejected.
  double lobe_tolerance = 0.35;  // share of the best contrast; 1: off
  // ... except that, with a screen-wide period and four or more used
  // periods, a middle period may fade more than that lobe, down to the next
  // finer period's contrast: the highlight of a footprint whose normals vary
  // (a curved facet at a coarse pixel density) is a mixture of lobes, whose
  // contrast falls fastest under the coarser periods. Diffuse light left in
  // the photos fades them the same way, so this is for photos with it
  // removed: `recover` sets it exactly where the diffuse removal ran.
  bool lobe_mixtures = false;
  double edge_margin = 1.0;  // positions closer to a screen edge than
                             // 1/2 pixel + this many lobe sigmas may have a
                             // lobe cut by the edge (a biased centroid) ...
  double edge_white_ratio = 0.97;  // ... and are kept only when their white
                                   // level is at least this share of the
                                   // brightest interior neighbour's (an uncut
                                   // lobe); above 1: always rejected
  int edge_window = 4;  // neighbours within this many pixels (x and y)
  // Any position needs a white level of at least this share of the brightest
  // decoded interior white in the 3x3 blocks (of 1/16 of the image side)
  // around it (see below): a footprint that mostly reflects no screen (a facet
  // tilted away) decodes the facet that does, maybe not its centre's.
  double min_white_share = 0.7;  // 0: off
  // ... the brightest being this quantile of each block's decoded interior
  // whites: a camera's noise lifts a block's brightest pixel above what a
  // whole footprint shows (after the diffuse removal, on path-traced plastic
  // through a camera of 3000 electrons of white, by about 20 %, so that half
  // the pixels fail), its upper quartile far less. 1: the brightest.
  double white_reference_quantile = 0.75;
  // The photos are of patterns shown without pre-compensation: map each
  // sample through the setup's display response between the pixel's black
  // and white levels (both needed) before fitting.
  bool linearise = false;
  void Check() const;  // throws InputError
};

struct PhaseMap {
  Plane<float> x, y;        // desktop position (pixels; NaN: none)
  Plane<float> modulation;  // finest used amplitude / ((white - black) / 2)
  Plane<float> blur;        // lobe sigma on the screen (pixels), from how the
                            // contrast fades from the coarsest to the finest
                            // used period (LobeSigma); the larger axis's
  Plane<float> blur_min;    // ... and the smaller axis's
  Plane<float> white;       // white - black (fraction of full scale)
  Plane<uint32_t> used;     // bit f (x axis) and 16 + f (y): the periods
                            // that placed the pixel
  long lit = 0;             // pixels with white - black >= min_white
  long low_coarse_contrast = 0;  // ... refused by min_coarse_contrast
  // The capture's best contrast under screen-wide periods, which
  // min_coarse_contrast counts against (1 without a white frame).
  double coarse_contrast_reference = 1;
  PhaseMap() = default;
  PhaseMap(int width, int height);  // no positions anywhere
  enum Uninitialised { kUninitialised };
  PhaseMap(int width, int height, Uninitialised);  // the caller writes all
};

// `patterns` in the model's order (16-bit scale). `black` and `white` may be
// empty views: then 0 and the level the coarsest x period's mean implies.
// Pixels where `mask` (optional) is 0 are not decoded nor counted as lit.
PhaseMap DecodePhaseShift(
    const Model& model, const Setup& setup,
    const std::vector<PlaneView<const uint16_t>>& patterns,
    PlaneView<const uint16_t> black, PlaneView<const uint16_t> white,
    const PhaseDecodeOptions& options,
    PlaneView<const uint8_t> mask = PlaneView<const uint8_t>());

// Empty, or a one-line warning when a quarter of the lit pixels or more
// were refused by the coarse-contrast test: diffuse light (a dielectric) or a
// camera or display response the patterns were not made for; says what to do
// about each.
std::string CoarseContrastWarning(const PhaseMap& map,
                                  const PhaseDecodeOptions& options);

// The decoder's coarse-to-fine unwrapping (shared with the lobe fit, which
// must decode as the decoder does): a period's wrapped position moved to the
// place nearest the running estimate x, and the weight it gets in that
// estimate, its precision (contrast / period)^2.
// `periods_away` = (x - wrapped) / period, rounded to the nearest whole
// number half away from zero (std::round is a library call on baseline
// x86-64), in double or in float (the row kernel's lanes: a 32-bit integer).
// It is clamped to 1e6 periods either way (NaN to -1e6) first, so that the
// conversion is defined; a place that far off fails every later test.
template <typename T>
inline T UnwrapBy(T wrapped, T period, T periods_away) {
  using Whole = std::conditional_t<sizeof(T) == 4, int32_t, int64_t>;
  const T away = std::min(T(1e6), std::max(T(-1e6), periods_away));
  return wrapped + static_cast<T>(static_cast<Whole>(
                       away + (away >= 0 ? T(0.5) : T(-0.5)))) *
                       period;
}
inline double UnwrapNear(double wrapped, double period, double x) {
  return UnwrapBy(wrapped, period, (x - wrapped) / period);
}
inline double UnwrapWeight(double contrast, double period) {
  return (contrast / period) * (contrast / period);
}
// The same two with the period's reciprocal given: products in place of
// divisions, for loops that unwrap many pixels against the same periods.
inline double UnwrapNear(double wrapped, double period, double inv_period,
                         double x) {
  return UnwrapBy(wrapped, period, (x - wrapped) * inv_period);
}
inline double UnwrapWeightOfReciprocal(double contrast, double inv_period) {
  return contrast * contrast * (inv_period * inv_period);
}

// How much more a Gaussian lobe of sigma pixels fades the fine period's
// contrast than the coarse one's: r_fine / r_coarse = exp(-sigma^2 fade),
// fade = 2 pi^2 (1 / P_fine^2 - 1 / P_coarse^2).
inline double GaussianFade(double coarse_period, double fine_period) {
  return 2 * M_PI * M_PI *
         (1 / (fine_period * fine_period) -
          1 / (coarse_period * coarse_period));
}

// Sigma (pixels) of the Gaussian lobe whose contrast fades from the coarse
// to the fine period as measured (contrasts relative to a full swing); with
// one period (fine_period >= coarse_period), from how far the coarse
// contrast falls short of 1.
double LobeSigma(double coarse_period, double coarse_contrast,
                 double fine_period, double fine_contrast);

}  // namespace mesoscan
