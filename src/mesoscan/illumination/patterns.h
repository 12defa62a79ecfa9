// Pattern images (thesis 5.4): row j of S drawn on each screen at its native
// resolution, one 8-bit grey image per screen, value 255 * weight; for
// PHASESHIFT models the sinusoid at each pixel centre, gamma pre-compensated.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

#include "mesoscan/geometry/light_grid.h"
#include "mesoscan/illumination/model.h"
#include "mesoscan/util/image.h"

namespace mesoscan {

// The model's light grid on the setup's screens; none for PHASESHIFT models,
// which have no lights.
std::optional<LightGrid> LightGridOf(const Model& model, const Setup& setup);

// `grid` is the model's light grid; null for PHASESHIFT models.
Plane<uint8_t> RenderPatternImage(const Model& model, const LightGrid* grid,
                                  const Setup& setup, int pattern, int screen);
// One pattern on every screen, in the setup's screen order.
std::vector<Plane<uint8_t>> RenderPatternScreens(const Model& model,
                                                 const LightGrid* grid,
                                                 const Setup& setup,
                                                 int pattern);
// Every pattern on every screen: [pattern][screen].
std::vector<std::vector<Plane<uint8_t>>> RenderPatternImages(
    const Model& model, const Setup& setup);

// Emitted light (share of full on) of each shown value, through the gamma
// the patterns were made for: 0/255 for codes, pre-compensated sinusoids.
std::array<float, 256> ShownLight(const Model& model);

// The mean emitted light (`lut` of the shown value) over each screen cell
// (`extents`: screen, x0, y0, x1, y1, as ScreenCells makes them) of every
// pattern and then the white frame: result[cell * (patterns + 1) + j],
// j = patterns for white. What CellEmission gives for the rendered
// pattern images, without rendering them (a cell spans few lights; a phase
// pattern varies along one axis).
std::vector<float> PatternCellEmission(
    const Model& model, const Setup& setup,
    const std::vector<std::array<int, 5>>& extents,
    const std::array<float, 256>& lut);

// Every screen all at `value` (0: the black frame, 255: the white frame).
std::vector<Plane<uint8_t>> UniformScreenImages(const Setup& setup,
                                                uint8_t value);

// Writes DIR/pattern_<jjj>_<screen>.png for every pattern (MSB first) and
// screen, and DIR/manifest.json listing them in display order.
void WritePatterns(const std::filesystem::path& dir, const Model& model,
                   const Setup& setup);

}  // namespace mesoscan
