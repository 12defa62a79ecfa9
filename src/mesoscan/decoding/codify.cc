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
            const CodifyOptions& options, float* column, float* row) {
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
  *column = static_cast<float>(cc);
  *row = static_cast<float>(cr);
  return lights[best];
}

}  // namespace

void CodifyOptions::Check() const {
  Require(threshold >= 0 && threshold <= 1, "threshold",
          "t must be in [0, 1] (a fraction of full scale)");
  Require(range > 0 && range <= 1, "range", "r must be in (0, 1]");
  Require(min_bit_contrast >= 0 && min_bit_contrast < 1, "min bit contrast",
          "must be in [0, 1)");
  Require(ambiguous_contrast >= 0 && ambiguous_contrast < 1,
          "ambiguous contrast", "must be in [0, 1)");
  Require(min_strong_share >= 0 && min_strong_share <= 1, "min strong share",
          "must be in [0, 1]");
  Require(strong_contrast > 0 && strong_contrast <= 1, "strong contrast",
          "must be in (0, 1]");
  Require(max_ambiguous_bits >= 0 && max_ambiguous_bits <= 12,
          "max ambiguous bits", "must be in [0, 12]");
  Require(max_candidate_spread >= 0, "max candidate spread", "must be >= 0");
}

namespace {

// The per-pixel kernel: bits of one row, pattern by pattern, so that the
// inner loops run over contiguous pixels and vectorise.
constexpr int kTile = 2048;
struct RowScratch {
  explicit RowScratch(int w)
      : code(w),
        unsure(w),
        limit(w),
        span(w),
        amb(w),
        weak(w),
        strong(w),
        valid(w),
        code16(w),
        unsure16(w),
        half16(w),
        amb16(w),
        strong16(w),
        strong_count(w) {}
  std::vector<uint32_t> code, unsure;
  std::vector<int32_t> limit, span, amb, weak, strong;
  std::vector<uint8_t> valid;
  std::vector<uint16_t> code16, unsure16, half16, amb16, strong16;
  std::vector<uint16_t> strong_count;  // bits of at least strong contrast
};

// |a - b| of unsigned 16-bit values with saturating subtractions (one SIMD
// instruction each).
inline uint16_t AbsDiff(uint16_t a, uint16_t b) {
  const uint16_t ab = a > b ? uint16_t(a - b) : 0,
                 ba = b > a ? uint16_t(b - a) : 0;
  return ab | ba;
}

// What every tile of a row decides from: the photos, the row, the code
// length, the all-on row and its reference (the complement, the black frame
// or none), and the thresholds in 16-bit units (shares of the span in
// 1/65536).
struct TileInputs {
  const std::vector<PlaneView<const uint16_t>>& patterns;
  int y = 0, k = 0;
  bool complements = false;
  const uint16_t* on = nullptr;
  const uint16_t* off = nullptr;  // may be null: a reference of 0
  int t16 = 0, r16 = 0;
  uint32_t amb_q = 0, strong_q = 0, weak_q = 0;
};

// The whole decision for codes of up to 16 bits (the common case: 4096
// lights take 13), in 16-bit lanes from the white level to the code.
// Fills code16, unsure16, strong_count, valid and span of the tile.
// (Its inputs stay parameters: restrict-qualified, they keep the loops as
// fast as they are.)
void FastTile16(const std::vector<PlaneView<const uint16_t>>& patterns, int y,
                int k, bool complements, const uint16_t* __restrict on,
                const uint16_t* __restrict off, int t16, uint32_t amb_q,
                uint32_t strong_q, uint32_t weak_q, int x0, int x1,
                RowScratch* s) {
  uint16_t* __restrict code = s->code16.data();
  uint16_t* __restrict unsure = s->unsure16.data();
  uint16_t* __restrict half = s->half16.data();
  uint16_t* __restrict amb = s->amb16.data();
  uint16_t* __restrict strong = s->strong16.data();
  uint16_t* __restrict count = s->strong_count.data();
  int32_t* __restrict span = s->span.data();
  int32_t* __restrict weak = s->weak.data();
  uint8_t* __restrict valid = s->valid.data();
  const uint32_t amb_shift =
      complements ? 16 : 17;  // half the margin on 2a - on - b
  for (int x = x0; x < x1; ++x) {
    const uint32_t o = on[x], b = off ? off[x] : 0u;
    const uint32_t sp = o > b ? o - b : 0u;
    span[x] = static_cast<int32_t>(sp);
    valid[x] = static_cast<uint8_t>(static_cast<int>(sp) >= t16 && sp > 0);
    half[x] = static_cast<uint16_t>((o + b + 1) >> 1);
    amb[x] = static_cast<uint16_t>((sp * amb_q) >> amb_shift);
    strong[x] = static_cast<uint16_t>((sp * strong_q) >> amb_shift);
    weak[x] = static_cast<int32_t>((sp * weak_q) >> 16);
    code[x] = 0;
    unsure[x] = 0;
    count[x] = 0;
  }
  int j = 0;
  if (!complements) {
    // Two patterns per pass halve the traffic on code and unsure.
    for (; j + 1 < k; j += 2) {
      const uint16_t* __restrict a = patterns[j].Row(y);
      const uint16_t* __restrict b = patterns[j + 1].Row(y);
      for (int x = x0; x < x1; ++x) {
        code[x] = static_cast<uint16_t>(
            (code[x] << 2) | ((a[x] >= half[x]) << 1) | (b[x] >= half[x]));
        unsure[x] = static_cast<uint16_t>(
            (unsure[x] << 2) | ((AbsDiff(a[x], half[x]) < amb[x]) << 1) |
            (AbsDiff(b[x], half[x]) < amb[x]));
        count[x] = static_cast<uint16_t>(count[x] +
                                         (AbsDiff(a[x], half[x]) >= strong[x]) +
                                         (AbsDiff(b[x], half[x]) >= strong[x]));
      }
    }
  }
  for (; j < k; ++j) {
    const uint16_t* __restrict a = patterns[j].Row(y);
    if (complements) {
      const uint16_t* __restrict c = patterns[j + k].Row(y);
      for (int x = x0; x < x1; ++x) {
        code[x] = static_cast<uint16_t>((code[x] << 1) | (a[x] > c[x]));
        unsure[x] = static_cast<uint16_t>((unsure[x] << 1) |
                                          (AbsDiff(a[x], c[x]) < amb[x]));
        count[x] = static_cast<uint16_t>(count[x] +
                                         (AbsDiff(a[x], c[x]) >= strong[x]));
      }
      if (weak_q > 0)
        for (int x = x0; x < x1; ++x)
          if (AbsDiff(a[x], c[x]) < weak[x]) valid[x] = 0;
    } else {
      for (int x = x0; x < x1; ++x) {
        code[x] = static_cast<uint16_t>((code[x] << 1) | (a[x] >= half[x]));
        unsure[x] = static_cast<uint16_t>((unsure[x] << 1) |
                                          (AbsDiff(a[x], half[x]) < amb[x]));
        count[x] = static_cast<uint16_t>(count[x] +
                                         (AbsDiff(a[x], half[x]) >= strong[x]));
      }
    }
  }
}

// The thesis's rule (eq. 5.9), any code length: a bit is on when its pattern
// reaches the pixel's brightest response minus r, at least t. Fills code,
// valid and span of the tile (unsure stays 0: the rule has no margin).
// (Kept out of line: a cold path that would crowd the fast tile's registers.)
__attribute__((noinline)) void ThesisTile(const TileInputs& in, int x0, int x1,
                                          RowScratch* s) {
  const std::vector<PlaneView<const uint16_t>>& patterns = in.patterns;
  std::fill(s->code.begin() + x0, s->code.begin() + x1, 0u);
  std::fill(s->unsure.begin() + x0, s->unsure.begin() + x1, 0u);
  std::fill(s->limit.begin() + x0, s->limit.begin() + x1, 0);
  for (int j = 0; j < in.k; ++j) {
    const uint16_t* a = patterns[j].Row(in.y);
    for (int x = x0; x < x1; ++x)
      s->limit[x] = std::max<int32_t>(s->limit[x], a[x]);
  }
  for (int x = x0; x < x1; ++x) {
    s->span[x] = s->limit[x];
    s->limit[x] = std::max(in.t16, s->limit[x] - in.r16);
    s->valid[x] = s->span[x] >= in.t16;
  }
  for (int j = 0; j < in.k; ++j) {
    const uint16_t* a = patterns[j].Row(in.y);
    for (int x = x0; x < x1; ++x)
      s->code[x] =
          (s->code[x] << 1) | static_cast<uint32_t>(a[x] >= s->limit[x]);
  }
}

// The half-of-all-on rule for codes of 17 to 32 bits, in 32-bit lanes: a bit
// is on above half of on + reference (or above its complement). Fills code,
// unsure, strong_count, valid and span of the tile.
__attribute__((noinline)) void HalfRuleTile32(const TileInputs& in, int x0,
                                              int x1, RowScratch* s) {
  const std::vector<PlaneView<const uint16_t>>& patterns = in.patterns;
  const int y = in.y, k = in.k;
  std::fill(s->code.begin() + x0, s->code.begin() + x1, 0u);
  std::fill(s->unsure.begin() + x0, s->unsure.begin() + x1, 0u);
  for (int x = x0; x < x1; ++x) {
    const int32_t b = in.off ? in.off[x] : 0;
    const int32_t span = in.on[x] - b;
    s->span[x] = span;
    s->limit[x] = in.on[x] + b;  // compare 2a >= on + black
    s->valid[x] = span >= in.t16 && span > 0;
    const uint32_t positive = static_cast<uint32_t>(std::max(span, 0));
    // Complements compare a - c (range 2 span); without, 2a - on - b.
    s->amb[x] = static_cast<int32_t>((positive * in.amb_q) >> 16);
    s->strong[x] = static_cast<int32_t>((positive * in.strong_q) >> 16);
    s->weak[x] = static_cast<int32_t>((positive * in.weak_q) >> 16);
  }
  std::fill(s->strong_count.begin() + x0, s->strong_count.begin() + x1,
            uint16_t{0});
  for (int j = 0; j < k; ++j) {
    const uint16_t* a = patterns[j].Row(y);
    uint32_t* __restrict code = s->code.data();
    uint32_t* __restrict unsure = s->unsure.data();
    const int32_t* __restrict amb = s->amb.data();
    const int32_t* __restrict strong = s->strong.data();
    uint16_t* __restrict count = s->strong_count.data();
    if (in.complements) {
      const uint16_t* c = patterns[j + k].Row(y);
      for (int x = x0; x < x1; ++x) {
        const int32_t d = int32_t(a[x]) - int32_t(c[x]);
        const int32_t ad = d < 0 ? -d : d;
        code[x] = (code[x] << 1) | static_cast<uint32_t>(d > 0);
        unsure[x] = (unsure[x] << 1) | static_cast<uint32_t>(ad < amb[x]);
        count[x] = static_cast<uint16_t>(count[x] + (ad >= strong[x]));
      }
      if (in.weak_q > 0)
        for (int x = x0; x < x1; ++x) {
          const int32_t d = int32_t(a[x]) - int32_t(c[x]);
          if ((d < 0 ? -d : d) < s->weak[x]) s->valid[x] = 0;
        }
    } else {
      const int32_t* __restrict limit = s->limit.data();
      for (int x = x0; x < x1; ++x) {
        const int32_t d = 2 * int32_t(a[x]) - limit[x];
        const int32_t ad = d < 0 ? -d : d;
        code[x] = (code[x] << 1) | static_cast<uint32_t>(d >= 0);
        unsure[x] = (unsure[x] << 1) | static_cast<uint32_t>(ad < amb[x]);
        count[x] = static_cast<uint16_t>(count[x] + (ad >= strong[x]));
      }
    }
  }
}

}  // namespace

LightMap Codify(const Model& model,
                const std::vector<PlaneView<const uint16_t>>& patterns,
                PlaneView<const uint16_t> black, const CodifyOptions& options) {
  LightMap map;
  Codify(model, patterns, black, options, &map);
  return map;
}

void Codify(const Model& model,
            const std::vector<PlaneView<const uint16_t>>& patterns,
            PlaneView<const uint16_t> black, const CodifyOptions& options,
            LightMap* out) {
  options.Check();
  MESO_CHECK(model.IsCoded());
  MESO_CHECK(static_cast<int>(patterns.size()) == model.num_patterns());
  const bool complements = model.HasComplements();
  Require(!(complements && options.rule == CodifyOptions::Rule::kThesis),
          "codify",
          "the thesis rule is defined for models without complements");
  const int k = model.num_code_bits();
  Require(k <= 32, "codify", "codes of more than 32 bits are not supported");
  const int on_row = model.AllOnRow();
  MESO_CHECK(on_row >= 0);
  const CodeBook book(model);
  const int w = patterns[0].width, h = patterns[0].height;
  for (const auto& p : patterns) MESO_CHECK(p.width == w && p.height == h);
  const bool has_black = !black.empty();
  if (has_black) MESO_CHECK(black.width == w && black.height == h);
  const int t16 = static_cast<int>(std::lround(options.threshold * 65535));
  const int r16 = static_cast<int>(std::lround(options.range * 65535));
  const bool thesis = options.rule == CodifyOptions::Rule::kThesis;
  // Shares of the span in 1/65536 units, so that the kernel stays integer.
  const uint32_t amb_q = thesis ? 0
                                : static_cast<uint32_t>(std::lround(
                                      options.ambiguous_contrast * 65536));
  const uint32_t weak_q =
      static_cast<uint32_t>(std::lround(options.min_bit_contrast * 65536));
  const uint32_t strong_q =
      static_cast<uint32_t>(std::lround(options.strong_contrast * 65536));
  // Bits (of k) that must be strong; none for the thesis rule.
  const int min_strong =
      thesis ? 0
             : static_cast<int>(std::ceil(options.min_strong_share * k - 1e-9));
  const int lights_h = model.horizontal_lights;
  LightMap& map = *out;
  if (map.light.width() != w || map.light.height() != h) {
    map.light = Plane<int32_t>(w, h);
    map.strength = Plane<float>(w, h);
  }
  map.refined.clear();
  std::vector<std::vector<LightMap::Refined>> refined(h);
  const int32_t* table = book.DirectTable();
  ParallelFor(0, h, [&](long y0, long y1) {
    const int width = w;  // a local bound lets the compiler vectorise
    RowScratch s(width);
    for (long yl = y0; yl < y1; ++yl) {
      const int y = static_cast<int>(yl);
      const uint16_t* on = patterns[on_row].Row(y);
      const uint16_t* off = complements ? patterns[on_row + k].Row(y)
                                        : (has_black ? black.Row(y) : nullptr);
      const TileInputs in{patterns, y,   k,     complements, on,    off,
                          t16,      r16, amb_q, strong_q,    weak_q};
      // Tiles of a row keep the per-pixel state in L1 across the patterns.
      for (int x0 = 0; x0 < width; x0 += kTile) {
        const int x1 = std::min(width, x0 + kTile);
        // Bits -> code, per the rule and the code's length.
        const bool fast = !thesis && k <= 16;
        if (fast) {
          FastTile16(patterns, y, k, complements, on, off, t16, amb_q, strong_q,
                     weak_q, x0, x1, &s);
        } else if (thesis) {
          ThesisTile(in, x0, x1, &s);
        } else {
          HalfRuleTile32(in, x0, x1, &s);
        }
        // Too few clearly lit-or-dark bits: diffuse light, not a highlight.
        if (min_strong > 0)
          for (int x = x0; x < x1; ++x)
            if (s.strong_count[x] < min_strong) s.valid[x] = 0;
        // Code -> light through the code book.
        int32_t* light = map.light.Row(y);
        float* strength = map.strength.Row(y);
        if (fast && table) {
          const uint16_t* code16 = s.code16.data();
          for (int x = x0; x < x1; ++x)
            light[x] = s.valid[x] ? table[code16[x]] : -1;
          for (int x = x0; x < x1; ++x) {
            if (!s.valid[x] || !s.unsure16[x]) continue;
            s.code[x] = s.code16[x];
            s.unsure[x] = s.unsure16[x];
          }
        } else if (table) {
          for (int x = x0; x < x1; ++x)
            light[x] = s.valid[x] ? table[s.code[x]] : -1;
        } else {
          for (int x = x0; x < x1; ++x)
            light[x] = s.valid[x] ? book.Lookup(s.code[x]) : -1;
        }
        // Pixels with unsure bits: the centroid of the lights they allow.
        const uint16_t* unsure16 = s.unsure16.data();
        for (int x = x0; x < x1; ++x) {
          if (!s.valid[x] || !(fast ? unsure16[x] : s.unsure[x])) continue;
          float column = 0, row = 0;
          light[x] = Resolve(book, s.code[x], s.unsure[x], lights_h, options,
                             &column, &row);
          if (light[x] >= 0)
            refined[y].push_back(
                {static_cast<int64_t>(y) * width + x, column, row});
        }
        for (int x = x0; x < x1; ++x)
          strength[x] = light[x] >= 0
                            ? static_cast<float>(s.span[x]) * (1.f / 65535.f)
                            : 0.f;
      }
    }
  });
  for (const auto& row : refined)
    map.refined.insert(map.refined.end(), row.begin(), row.end());
}

}  // namespace mesoscan
