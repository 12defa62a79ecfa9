#include "mesoscan/decoding/codify.h"

#include <algorithm>
#include <cmath>

#include "mesoscan/util/check.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan {

void CodifyOptions::Check() const {
  Require(threshold >= 0 && threshold <= 1, "threshold",
          "t must be in [0, 1] (a fraction of full scale)");
  Require(range > 0 && range <= 1, "range", "r must be in (0, 1]");
  Require(min_bit_contrast >= 0 && min_bit_contrast < 1, "min bit contrast",
          "must be in [0, 1)");
}

LightMap Codify(const Model& model,
                const std::vector<PlaneView<const uint16_t>>& patterns,
                PlaneView<const uint16_t> black, const CodifyOptions& options) {
  options.Check();
  MESO_CHECK(model.IsCoded());
  MESO_CHECK(static_cast<int>(patterns.size()) == model.num_patterns());
  const bool complements = model.HasComplements();
  Require(!(complements && options.rule == CodifyOptions::Rule::kThesis), "codify",
          "the thesis rule is defined for models without complements");
  const int k = model.num_code_bits();
  int on_row = -1;
  for (int j = 0; j < k && on_row < 0; ++j)
    if (model.multiplex.row(j).isOnes()) on_row = j;
  MESO_CHECK(on_row >= 0);
  const CodeBook book(model);
  const int w = patterns[0].width, h = patterns[0].height;
  for (const auto& p : patterns) MESO_CHECK(p.width == w && p.height == h);
  const bool has_black = !black.empty();
  if (has_black) MESO_CHECK(black.width == w && black.height == h);
  const int t16 = static_cast<int>(std::lround(options.threshold * 65535));
  const int r16 = static_cast<int>(std::lround(options.range * 65535));
  const float contrast = static_cast<float>(options.min_bit_contrast);
  const bool thesis = options.rule == CodifyOptions::Rule::kThesis;
  LightMap map(w, h);
  ParallelFor(0, h, [&](long y0, long y1) {
    std::vector<uint64_t> code(w);
    std::vector<int32_t> limit(w), span(w);
    std::vector<uint8_t> valid(w);
    for (long yl = y0; yl < y1; ++yl) {
      const int y = static_cast<int>(yl);
      const uint16_t* on = patterns[on_row].Row(y);
      const uint16_t* off = complements ? patterns[on_row + k].Row(y)
                                        : (has_black ? black.Row(y) : nullptr);
      std::fill(code.begin(), code.end(), 0);
      if (thesis) {
        std::fill(limit.begin(), limit.end(), 0);
        for (int j = 0; j < k; ++j) {
          const uint16_t* a = patterns[j].Row(y);
          for (int x = 0; x < w; ++x) limit[x] = std::max<int32_t>(limit[x], a[x]);
        }
        for (int x = 0; x < w; ++x) {
          span[x] = limit[x];
          limit[x] = std::max(t16, limit[x] - r16);
          valid[x] = span[x] >= t16;
        }
        for (int j = 0; j < k; ++j) {
          const uint16_t* a = patterns[j].Row(y);
          for (int x = 0; x < w; ++x)
            code[x] = (code[x] << 1) | static_cast<uint64_t>(a[x] >= limit[x]);
        }
      } else {
        for (int x = 0; x < w; ++x) {
          const int32_t b = off ? off[x] : 0;
          span[x] = on[x] - b;
          limit[x] = on[x] + b;  // compare 2a >= on + black
          valid[x] = span[x] >= t16 && span[x] > 0;
        }
        for (int j = 0; j < k; ++j) {
          const uint16_t* a = patterns[j].Row(y);
          if (complements) {
            const uint16_t* c = patterns[j + k].Row(y);
            for (int x = 0; x < w; ++x)
              code[x] = (code[x] << 1) | static_cast<uint64_t>(a[x] > c[x]);
            if (contrast > 0)
              for (int x = 0; x < w; ++x)
                if (std::abs(int32_t(a[x]) - int32_t(c[x])) < contrast * span[x]) valid[x] = 0;
          } else {
            for (int x = 0; x < w; ++x)
              code[x] = (code[x] << 1) | static_cast<uint64_t>(2 * int32_t(a[x]) >= limit[x]);
          }
        }
      }
      int32_t* light = map.light.Row(y);
      float* strength = map.strength.Row(y);
      for (int x = 0; x < w; ++x) {
        light[x] = valid[x] ? book.Lookup(code[x]) : -1;
        strength[x] = light[x] >= 0 ? span[x] * (1.f / 65535.f) : 0.f;
      }
    }
  });
  return map;
}

}  // namespace mesoscan
