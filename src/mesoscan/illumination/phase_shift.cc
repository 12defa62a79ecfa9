#include "mesoscan/illumination/phase_shift.h"

#include <algorithm>
#include <cmath>

#include "mesoscan/util/check.h"

namespace mesoscan {

PhasePattern PhasePatternOf(const Model& model, int pattern) {
  MESO_CHECK(model.IsPhaseShift() && pattern >= 0 &&
             pattern < model.num_patterns());
  const int steps = model.phase.steps;
  const int periods = static_cast<int>(model.phase.periods.size());
  PhasePattern p;
  p.step = pattern % steps;
  p.period = (pattern / steps) % periods;
  p.axis = pattern / (steps * periods);
  return p;
}

double PhaseWeight(const Model& model, int pattern, double u) {
  const PhasePattern p = PhasePatternOf(model, pattern);
  const double period = model.phase.periods[p.period];
  return 0.5 +
         0.5 * std::cos(2 * M_PI *
                        (u / period - double(p.step) / model.phase.steps));
}

uint8_t DisplayValue(double weight, double gamma) {
  const double w = std::clamp(weight, 0.0, 1.0);
  return static_cast<uint8_t>(std::lround(255.0 * std::pow(w, 1.0 / gamma)));
}

}  // namespace mesoscan
