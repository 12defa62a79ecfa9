#include "mesoscan/decoding/codify.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include "mesoscan/util/check.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan {
namespace {

// Every light the ambiguous bits allow; their centroid when they are compact.
// Returns the candidate nearest the centroid, or -1.
int Resolve(const CodeBook& book, uint64_t code, uint64_t unsure, int lights_h,
            const CodifyOptions& options, Eigen::Vector2f* position) {
  if (std::popcount(unsure) > options.max_ambiguous_bits) return -1;
  const uint64_t fixed = code & ~unsure;
  double sum_c = 0, sum_r = 0;
  int count = 0;
  int cols[1 << 12], rows[1 << 12], lights[1 << 12];
  for (uint64_t s = unsure;; s = (s - 1) & unsure) {
    const int l = book.Lookup(fixed | s);
    if (l < 0) return -1;
    lights[count] = l;
    cols[count] = l % lights_h;
    rows[count] = l / lights_h;
    sum_c += cols[count];
    sum_r += rows[count];
    ++count;
    if (s == 0) break;
  }
  const double cc = sum_c / count, cr = sum_r / count;
  int best = 0;
  double best_d = 1e30;
  for (int i = 0; i < count; ++i) {
    const double dc = std::abs(cols[i] - cc), dr = std::abs(rows[i] - cr);
    if (std::max(dc, dr) > options.max_candidate_spread) return -1;
    if (dc + dr < best_d) {
      best_d = dc + dr;
      best = i;
    }
  }
  *position = Eigen::Vector2f(static_cast<float>(cc), static_cast<float>(cr));
  return lights[best];
}

}  // namespace

void CodifyOptions::Check() const {
  Require(threshold >= 0 && threshold <= 1, "threshold",
          "t must be in [0, 1] (a fraction of full scale)");
  Require(range > 0 && range <= 1, "range", "r must be in (0, 1]");
  Require(min_bit_contrast >= 0 && min_bit_contrast < 1, "min bit contrast",
          "must be in [0, 1)");
  Require(ambiguous_contrast >= 0 && ambiguous_contrast < 1, "ambiguous contrast",
          "must be in [0, 1)");
  Require(max_ambiguous_bits >= 0 && max_ambiguous_bits <= 12, "max ambiguous bits",
          "must be in [0, 12]");
  Require(max_candidate_spread >= 0, "max candidate spread", "must be >= 0");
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
  const float ambiguous = thesis ? 0.f : static_cast<float>(options.ambiguous_contrast);
  const int lights_h = model.horizontal_lights;
  ParallelFor(0, h, [&](long y0, long y1) {
    std::vector<uint64_t> code(w), unsure(w);
    std::vector<int32_t> limit(w), span(w);
    std::vector<uint8_t> valid(w);
    for (long yl = y0; yl < y1; ++yl) {
      const int y = static_cast<int>(yl);
      const uint16_t* on = patterns[on_row].Row(y);
      const uint16_t* off = complements ? patterns[on_row + k].Row(y)
                                        : (has_black ? black.Row(y) : nullptr);
      std::fill(code.begin(), code.end(), 0);
      std::fill(unsure.begin(), unsure.end(), 0);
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
            for (int x = 0; x < w; ++x) {
              const int32_t d = int32_t(a[x]) - int32_t(c[x]);
              code[x] = (code[x] << 1) | static_cast<uint64_t>(d > 0);
              unsure[x] = (unsure[x] << 1) | static_cast<uint64_t>(std::abs(d) < ambiguous * span[x]);
              if (std::abs(d) < contrast * span[x]) valid[x] = 0;
            }
          } else {
            for (int x = 0; x < w; ++x) {
              const int32_t d = 2 * int32_t(a[x]) - limit[x];
              code[x] = (code[x] << 1) | static_cast<uint64_t>(d >= 0);
              unsure[x] = (unsure[x] << 1) | static_cast<uint64_t>(std::abs(d) < ambiguous * span[x]);
            }
          }
        }
      }
      int32_t* light = map.light.Row(y);
      float* strength = map.strength.Row(y);
      Eigen::Vector2f* position = map.position.Row(y);
      for (int x = 0; x < w; ++x) {
        light[x] = valid[x] ? book.Lookup(code[x]) : -1;
        if (valid[x] && unsure[x]) light[x] = Resolve(book, code[x], unsure[x], lights_h, options, &position[x]);
        strength[x] = light[x] >= 0 ? span[x] * (1.f / 65535.f) : 0.f;
      }
    }
  });
  return map;
}

}  // namespace mesoscan
