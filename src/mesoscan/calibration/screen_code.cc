#include "mesoscan/calibration/screen_code.h"

#include <cmath>
#include <limits>

#include "mesoscan/util/check.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan {

int ScreenCodeBits(int size) {
  int bits = 0;
  while ((1 << bits) < size) ++bits;
  return std::max(bits, 1);
}

std::vector<Plane<uint8_t>> ScreenCodePatterns(const Screen& screen) {
  std::vector<Plane<uint8_t>> patterns;
  for (int axis = 0; axis < 2; ++axis) {
    const int size = axis == 0 ? screen.width_px : screen.height_px;
    const int bits = ScreenCodeBits(size);
    for (int b = bits - 1; b >= 0; --b) {
      Plane<uint8_t> on(screen.width_px, screen.height_px),
          off(screen.width_px, screen.height_px);
      for (int y = 0; y < screen.height_px; ++y)
        for (int x = 0; x < screen.width_px; ++x) {
          const int v = axis == 0 ? x : y;
          const bool bit = ((v ^ (v >> 1)) >> b) & 1;
          on(x, y) = bit ? 255 : 0;
          off(x, y) = bit ? 0 : 255;
        }
      patterns.push_back(std::move(on));
      patterns.push_back(std::move(off));
    }
  }
  return patterns;
}

void ScreenCodeOptions::Check() const {
  Require(min_contrast >= 1 && max_uncertainty_px >= 1, "screen code",
          "min contrast and max uncertainty must be >= 1");
  Require(min_relative_contrast >= 0 && min_relative_contrast < 1,
          "screen code", "relative contrast must be in [0, 1)");
}

ScreenPositionMap DecodeScreenCode(const std::vector<Plane<uint8_t>>& photos,
                                   const Screen& screen,
                                   const ScreenCodeOptions& o) {
  o.Check();
  const int bits_x = ScreenCodeBits(screen.width_px),
            bits_y = ScreenCodeBits(screen.height_px);
  Require(static_cast<int>(photos.size()) == 2 * (bits_x + bits_y),
          "screen code",
          "expected " + std::to_string(2 * (bits_x + bits_y)) +
              " photos (Gray code of columns and rows with complements), got " +
              std::to_string(photos.size()));
  const int w = photos[0].width(), h = photos[0].height();
  for (const Plane<uint8_t>& p : photos)
    MESO_CHECK(p.width() == w && p.height() == h);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  ScreenPositionMap map{Plane<float>(w, h, nan), Plane<float>(w, h, nan),
                        Plane<float>(w, h, nan), Plane<float>(w, h, nan)};
  ParallelFor(0, h, [&](long y0, long y1) {
    for (long y = y0; y < y1; ++y)
      for (int x = 0; x < w; ++x) {
        float centre[2], width[2];
        bool ok = true;
        int first = 0;
        int strongest = 0;
        for (std::size_t i = 0; i < photos.size(); i += 2)
          strongest =
              std::max(strongest, std::abs(static_cast<int>(photos[i](x, y)) -
                                           photos[i + 1](x, y)));
        const double threshold = std::max<double>(
            o.min_contrast, o.min_relative_contrast * strongest);
        for (int axis = 0; axis < 2 && ok; ++axis) {
          const int bits = axis == 0 ? bits_x : bits_y;
          const int size = axis == 0 ? screen.width_px : screen.height_px;
          int binary = 0, known = 0, previous = 0;
          for (int b = 0; b < bits; ++b) {
            const int diff = static_cast<int>(photos[first + 2 * b](x, y)) -
                             photos[first + 2 * b + 1](x, y);
            if (std::abs(diff) < threshold) break;
            previous ^= diff > 0 ? 1 : 0;  // Gray to binary, bit by bit
            binary = (binary << 1) | previous;
            ++known;
          }
          first += 2 * bits;
          const int span = 1 << (bits - known);
          const int lo = binary << (bits - known);
          if (known == 0 || span > o.max_uncertainty_px || lo >= size) {
            ok = false;
            break;
          }
          const int hi = std::min(size, lo + span);
          centre[axis] = 0.5f * (lo + hi);
          width[axis] = static_cast<float>(hi - lo);
        }
        if (!ok) continue;
        map.sx(x, static_cast<int>(y)) = centre[0];
        map.sy(x, static_cast<int>(y)) = centre[1];
        map.width_x(x, static_cast<int>(y)) = width[0];
        map.width_y(x, static_cast<int>(y)) = width[1];
      }
  });
  return map;
}

}  // namespace mesoscan
