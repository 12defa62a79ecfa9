// One axis of the phase decoder: from every period's wrapped position and
// contrast at a pixel to its desktop position, lobe width and the periods
// used (DecodeAxis), and the same for a whole row at once where the
// coarsest period spans the desktop (DecodeAxisRow: the common case, in
// vectorised float arithmetic, leaving the pixels it cannot settle to
// DecodeAxis).
#pragma once

#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "mesoscan/decoding/phase_shift_decode.h"
#include "mesoscan/illumination/phase_shift.h"

namespace mesoscan {

constexpr int kMaxPhasePeriods = 16;  // per axis (the model's limit)

struct AxisResult {
  double position = std::numeric_limits<double>::quiet_NaN();  // pixels
  double modulation = 0;  // finest used, relative
  double blur = std::numeric_limits<double>::quiet_NaN();  // lobe sigma, px
  uint32_t used = 0;                 // bit f: period f placed the pixel
  bool low_coarse_contrast = false;  // refused by min_coarse_contrast
};

// What decoding one axis shares between pixels: the periods (desktop
// pixels, model order), their order from coarse to fine, the extent, and
// the fades a Gaussian lobe gives each period relative to each coarser one.
struct AxisPlan {
  std::vector<double> periods;
  std::vector<double> inv_periods;  // 1 / periods
  std::vector<int> coarse_to_fine;
  double extent = 0;
  // fade[c * n + f] = GaussianFade(P_c, P_f).
  std::vector<double> fade;
  explicit AxisPlan(const PhaseAxisOnDesktop& axis);
  // True when DecodeAxisRow applies: at most 8 periods, strictly decreasing
  // from coarse to fine, the coarsest spanning the desktop.
  bool RowDecodable() const;
};

// What one pixel's axis needs besides its fits: the amplitude level its
// contrasts are relative to, the capture's amplitude floor and noise.
struct PixelLevels {
  double level = 0;            // full-swing amplitude level
  double min_amplitude = 0;    // the capture's amplitude floor
  double amplitude_noise = 0;  // the capture's amplitude noise
};

// One axis of one pixel: wrapped positions w[f] and relative contrasts r[f]
// of every period (model order). `consistent` is per-thread scratch.
AxisResult DecodeAxis(const AxisPlan& plan, const double* w, const double* r,
                      const PixelLevels& levels,
                      const PhaseDecodeOptions& options,
                      std::vector<std::pair<double, double>>* consistent);

// A row of n pixels for a plan that is RowDecodable: `wrapped[f]` and
// `amplitude[f]` the period f's rows (model order; amplitudes in the units
// of `to_relative`'s inverse), `to_relative[x]` what turns pixel x's
// amplitudes into contrasts (1 / half its full-swing level). Where every
// period has contrast, agrees and fits one lobe, writes the position,
// modulation and blur DecodeAxis gives (to float precision) and ok[x] = 1;
// elsewhere ok[x] = 0 and the pixel needs DecodeAxis, which decides it
// (which also counts a refusal by min_coarse_contrast).
void DecodeAxisRow(const AxisPlan& plan, const float* const* wrapped,
                   const float* const* amplitude, const float* to_relative,
                   float min_amplitude, const PhaseDecodeOptions& options,
                   int n, float* position, float* modulation, float* blur,
                   uint8_t* ok);

}  // namespace mesoscan
