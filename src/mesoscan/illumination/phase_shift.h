// Phase-shift patterns (PHASESHIFT models): which axis, period and shift a
// pattern is, and its weight at a screen position.
#pragma once

#include <cstdint>

#include "mesoscan/illumination/model.h"

namespace mesoscan {

struct PhasePattern {
  int axis = 0;    // 0: x across the screens (desktop columns), 1: y (rows)
  int period = 0;  // index into Model::phase.periods
  int step = 0;    // shift 2 pi step / steps
};

// Patterns are ordered axis, period, step (x before y, coarse before fine).
PhasePattern PhasePatternOf(const Model& model, int pattern);
inline int PhasePatternIndex(const Model& model, int axis, int period,
                             int step) {
  return (axis * static_cast<int>(model.phase.periods.size()) + period) *
             model.phase.steps +
         step;
}

// Linear weight in [0, 1] of `pattern` at desktop position u (pixels, along
// the pattern's axis; pixel centres are at c + 1/2).
double PhaseWeight(const Model& model, int pattern, double u);

// The 8-bit value shown for a linear weight: 255 w^(1/gamma), so that a
// display of that gamma emits w.
uint8_t DisplayValue(double weight, double gamma);

}  // namespace mesoscan
