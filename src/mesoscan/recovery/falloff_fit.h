// The display's angular falloff (LCD panels dim as cos^k of the emission
// angle, thesis fig. 4.1), fitted to white levels by the glossy-spill test
// and the lobe fit alike.
#pragma once

#include <vector>

namespace mesoscan {

// k of level ~ cos^k by least squares on logarithms (0 to 20; 0 when the
// cosines do not vary); `explained` (optional) gets the share of the levels'
// variance that k explains.
double FitCosineExponent(const std::vector<double>& log_cos,
                         const std::vector<double>& log_level,
                         double* explained = nullptr);

// The spacing of the lattice of pixels a falloff fit samples: about
// kFalloffSamples of them, plenty for a two-parameter fit and cheap beside
// the recovery.
constexpr double kFalloffSamples = 250000;
int FalloffLatticeStep(int width, int height);

}  // namespace mesoscan
