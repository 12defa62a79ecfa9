// Pattern images (thesis 5.4): row j of S drawn on each screen at its native
// resolution, one 8-bit grey image per screen, value 255 * weight.
#pragma once

#include <cstdint>
#include <filesystem>

#include "mesoscan/geometry/light_grid.h"
#include "mesoscan/illumination/model.h"
#include "mesoscan/util/image.h"

namespace mesoscan {

Plane<uint8_t> RenderPatternImage(const Model& model, const LightGrid& grid,
                                  const Setup& setup, int pattern, int screen);

// Writes DIR/pattern_<jjj>_<screen>.png for every pattern (MSB first) and
// screen, and DIR/manifest.json listing them in display order.
void WritePatterns(const std::filesystem::path& dir, const Model& model,
                   const Setup& setup);

}  // namespace mesoscan
