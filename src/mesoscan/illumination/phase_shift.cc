#include "mesoscan/illumination/phase_shift.h"

#include <algorithm>
#include <cmath>

#include "mesoscan/util/check.h"
#include "mesoscan/util/error.h"

namespace mesoscan {

PhasePattern PhasePatternOf(const Model& model, int pattern) {
  MESO_CHECK(model.IsPhaseShift() && pattern >= 0 &&
             pattern < model.num_patterns());
  const int steps = model.phase.steps;
  const int nx = model.phase.NumPeriods(0);
  PhasePattern p;
  p.step = pattern % steps;
  const int row = pattern / steps;
  p.axis = row < nx ? 0 : 1;
  p.period = row < nx ? row : row - nx;
  return p;
}

double PhaseAxisOnDesktop::Wrapped(int f, double phase) const {
  const double p = periods[f];
  const double u = FoldedOrigin(f) + PixelsPerRadian(f) * phase;
  const double w = u - std::floor(u / p) * p;
  return w < p ? w : 0.0;  // u / p rounding up to an integer
}

double PhaseAxisOnDesktop::FoldedOrigin(int f) const {
  const double p = periods[f];
  return origin - std::floor(origin / p) * p;
}

double PhaseAxisOnDesktop::PixelsPerRadian(int f) const {
  return direction * periods[f] / (2 * M_PI);
}

PhaseAxisOnDesktop PhaseAxisOf(const Model& model, const Setup& setup,
                               int axis) {
  MESO_CHECK(model.IsPhaseShift() && (axis == 0 || axis == 1));
  PhaseAxisOnDesktop out;
  out.extent = axis == 0 ? setup.DesktopWidth() : setup.DesktopHeight();
  out.origin = model.phase.origin[axis] * out.extent;
  out.direction = model.phase.direction[axis];
  for (double p : model.phase.Periods(axis)) {
    const double px = model.phase.cycles ? out.extent / p : p;
    Require(px > 2, "model '" + model.name + "'",
            "a period of " + std::to_string(p) +
                " cycles is 2 pixels or less on this setup's desktop");
    out.periods.push_back(px);
  }
  return out;
}

double PhaseWeight(const PhaseAxisOnDesktop& axis, const Model& model,
                   int pattern, double u) {
  const PhasePattern p = PhasePatternOf(model, pattern);
  const double period = axis.periods[p.period];
  return 0.5 + 0.5 * std::cos(2 * M_PI *
                              (axis.direction * (u - axis.origin) / period -
                               double(p.step) / model.phase.steps));
}

uint8_t DisplayValue(const PhaseShiftCode& code, double weight) {
  return static_cast<uint8_t>(
      std::lround(255.0 * std::pow(code.Light(weight), 1.0 / code.gamma)));
}

}  // namespace mesoscan
