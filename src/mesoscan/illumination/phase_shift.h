// Phase-shift patterns (PHASESHIFT models): which axis, period and shift a
// pattern is, the model's periods and phase origin on a setup's desktop, and
// a pattern's weight at a desktop position.
#pragma once

#include <cstdint>
#include <vector>

#include "mesoscan/geometry/setup.h"
#include "mesoscan/illumination/model.h"

namespace mesoscan {

struct PhasePattern {
  int axis = 0;    // 0: x across the screens (desktop columns), 1: y (rows)
  int period = 0;  // index into Model::phase.Periods(axis)
  int step = 0;    // shift 2 pi step / steps
};

// Patterns are ordered axis, period, step (x before y, periods in the
// model's order).
PhasePattern PhasePatternOf(const Model& model, int pattern);
inline int PhasePatternIndex(const Model& model, int axis, int period,
                             int step) {
  return ((axis == 0 ? 0 : model.phase.NumPeriods(0)) + period) *
             model.phase.steps +
         step;
}

// One axis of a PHASESHIFT model laid on a setup's desktop, in pixels.
struct PhaseAxisOnDesktop {
  std::vector<double> periods;  // desktop pixels, in the model's order
  double origin = 0;            // where the phase is 0 (desktop pixels)
  int direction = 1;            // +1: phase grows with u; -1: falls
  double extent = 0;            // desktop width (x) or height (y)
  // The desktop position, modulo period f, that shows phase `phase`
  // (radians): in [0, P). It is FoldedOrigin(f) + PixelsPerRadian(f) * phase
  // folded into [0, P) (the decoder's row kernels fold that sum themselves).
  double Wrapped(int f, double phase) const;
  // Where period f's phase is 0, folded into [0, P).
  double FoldedOrigin(int f) const;
  // Desktop pixels per radian of period f's phase, signed by the direction.
  double PixelsPerRadian(int f) const;
};

// Throws InputError naming the model when a period is 2 pixels or less on
// this desktop (periods in cycles).
PhaseAxisOnDesktop PhaseAxisOf(const Model& model, const Setup& setup,
                               int axis);

// Linear weight in [0, 1] of `pattern` at desktop position u (pixels, along
// the pattern's axis; pixel centres are at c + 1/2).
double PhaseWeight(const PhaseAxisOnDesktop& axis, const Model& model,
                   int pattern, double u);

// The 8-bit value shown for a linear weight: 255 Light(w)^(1/gamma), so
// that a display of that gamma emits light linear in w over the model's
// value range.
uint8_t DisplayValue(const PhaseShiftCode& code, double weight);

}  // namespace mesoscan
