#include "mesoscan/decoding/phase_shift_decode.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "mesoscan/decoding/phase_axis.h"
#include "mesoscan/decoding/photo_linearisation.h"
#include "mesoscan/illumination/phase_shift.h"
#include "mesoscan/util/check.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/fast_math.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr double kMinLobePx = 2.0;  // narrower lobes need no edge margin
// The capture-wide statistics (noise, best contrast) sample a lattice of
// about this many pixels: a median or a 95th percentile of 20000 values is
// good to about 1 %, and costs nothing beside the decoding.
constexpr double kStatisticsSamples = 20000;
int LatticeStep(int width, int height) {
  return std::max(1, static_cast<int>(std::sqrt(double(width) * height /
                                                kStatisticsSamples)));
}

// The photos as the decoder reads them: samples in fractions of full scale
// above 0, or, linearised by the display response, shown value / 255 (black
// 0, white 1).
struct Photos {
  const std::vector<PlaneView<const uint16_t>>& patterns;
  PlaneView<const uint16_t> black, white;
  const PhotoLinearisation* linearisation;  // null: photos are linear

  static constexpr double kScale = 1.0 / 65535.0;
  double Black(int x, int y) const {
    return black.empty() || linearisation ? 0.0 : black(x, y) * kScale;
  }
  // White minus black (white must not be empty).
  double Level(int x, int y) const {
    if (linearisation) return white(x, y) > black(x, y) ? 1.0 : 0.0;
    return white(x, y) * kScale - Black(x, y);
  }
  double Sample(int pattern, int x, int y) const {
    const uint16_t v = patterns[pattern](x, y);
    if (!linearisation) return v * kScale;
    float offset, scale;
    PhotoLinearisation::PixelConstants(black(x, y), white(x, y), &offset,
                                       &scale);
    return linearisation->Linearise(v, offset, scale);
  }
};

// One period's N-step sums at a pixel: v cos and v sin (phase and
// amplitude), v and v^2 (mean and residual).
struct PeriodSums {
  double c = 0, s = 0, sum = 0, sq = 0;
};

PeriodSums SumPeriod(const Model& model, const Photos& photos,
                     const std::vector<double>& cos_d,
                     const std::vector<double>& sin_d, int axis, int f, int x,
                     int y) {
  PeriodSums p;
  for (int k = 0; k < model.phase.steps; ++k) {
    const double v = photos.Sample(PhasePatternIndex(model, axis, f, k), x, y);
    p.c += v * cos_d[k];
    p.s += v * sin_d[k];
    p.sum += v;
    p.sq += v * v;
  }
  return p;
}

// The row loops of the fits, cloned for AVX2 where the CPU has it.
#define MESOSCAN_ROW_KERNEL __attribute__((target_clones("avx2", "default")))

// Samples in fractions of full scale.
MESOSCAN_ROW_KERNEL void ScaleRow(const uint16_t* __restrict row, int n,
                                  float* __restrict out) {
  for (int x = 0; x < n; ++x)
    out[x] = row[x] * static_cast<float>(Photos::kScale);
}

// One step's samples v into a period's sums.
MESOSCAN_ROW_KERNEL void AccumulateStep(const float* __restrict v, float ck,
                                        float sk, int n, float* __restrict c,
                                        float* __restrict s,
                                        float* __restrict sum) {
  for (int x = 0; x < n; ++x) {
    c[x] += v[x] * ck;
    s[x] += v[x] * sk;
    sum[x] += v[x];
  }
}

// A period's amplitude and the position its phase shows, folded into [0, p).
MESOSCAN_ROW_KERNEL void PhaseAndAmplitude(const float* __restrict c,
                                           const float* __restrict s, int n,
                                           float to_amplitude, float p,
                                           float origin, float per_radian,
                                           float* __restrict wrapped,
                                           float* __restrict amplitude) {
  for (int x = 0; x < n; ++x) {
    amplitude[x] = to_amplitude * std::sqrt(c[x] * c[x] + s[x] * s[x]);
    float u = origin + per_radian * FastAtan2(s[x], c[x]);
    u = u < 0 ? u + p : u;
    wrapped[x] = u >= p ? u - p : u;
  }
}

// Each screen's span of the desktop's x and its size (pixels).
struct ScreenSpans {
  std::vector<float> offset, width, height;
  float edge_margin;
  ScreenSpans(const Setup& setup, double margin)
      : edge_margin(static_cast<float>(margin)) {
    int at = 0;
    for (const Screen& screen : setup.screens) {
      offset.push_back(static_cast<float>(at));
      width.push_back(static_cast<float>(screen.width_px));
      height.push_back(static_cast<float>(screen.height_px));
      at += screen.width_px;
    }
  }
};

// One row of the map's planes and the edge flags.
struct RowOutputs {
  float *x, *y, *modulation, *blur, *blur_min, *white;
  uint32_t* used;
  uint8_t* near_edge;
};

// The screen x and size (0: off every screen) of each desktop x in `xs`.
MESOSCAN_ROW_KERNEL void LocateOnScreens(const ScreenSpans& spans,
                                         const float* __restrict xs, int n,
                                         float* __restrict sx,
                                         float* __restrict sw,
                                         float* __restrict sh) {
  for (int x = 0; x < n; ++x) sx[x] = sw[x] = sh[x] = 0.f;
  for (std::size_t s = 0; s < spans.offset.size(); ++s) {
    const float lo = spans.offset[s], w = spans.width[s], h = spans.height[s];
    for (int x = 0; x < n; ++x) {
      const float local = xs[x] - lo;
      const bool on = local >= 0.f && local < w;  // false for NaN
      sx[x] = on ? local : sx[x];
      sw[x] = on ? w : sw[x];
      sh[x] = on ? h : sh[x];
    }
  }
}

// A row's map entries from both axes' results: a position inside a screen
// by half a pixel, flagged near_edge where a lobe wider than kMinLobePx
// reaches within edge_margin sigma of an edge; NaN (modulation and used 0)
// elsewhere. `lit`: decoded pixels; white for those in the mask.
MESOSCAN_ROW_KERNEL void WriteDecodedRow(
    const float* __restrict px, const float* __restrict py,
    const float* __restrict mx, const float* __restrict my,
    const float* __restrict bx, const float* __restrict by,
    const uint32_t* __restrict ux, const uint32_t* __restrict uy,
    const float* __restrict sx, const float* __restrict sw,
    const float* __restrict sh, const uint8_t* __restrict lit,
    const float* __restrict level, const uint8_t* __restrict mask,
    float edge_margin, int n, RowOutputs out) {
  for (int x = 0; x < n; ++x) {
    const float sigma = bx[x] > by[x] ? bx[x] : by[x];
    const float u = sx[x], v = py[x], w = sw[x], h = sh[x];
    const bool keep = lit[x] && u >= 0.5f && u <= w - 0.5f && v >= 0.5f &&
                      v <= h - 0.5f;  // w = 0: off the screens
    const float m = 0.5f + edge_margin * sigma;
    const bool inner = u >= m && u <= w - m && v >= m && v <= h - m;
    out.near_edge[x] = keep && sigma > float(kMinLobePx) && !inner;
    out.x[x] = keep ? px[x] : kNaN;
    out.y[x] = keep ? v : kNaN;
    out.modulation[x] = keep ? (mx[x] < my[x] ? mx[x] : my[x]) : 0.f;
    out.blur[x] = keep ? sigma : kNaN;
    out.blur_min[x] = keep ? (bx[x] < by[x] ? bx[x] : by[x]) : kNaN;
    out.used[x] = keep ? ux[x] | uy[x] << 16 : 0u;
    const float white = level[x] > 0.f ? level[x] : 0.f;
    out.white[x] = !mask || mask[x] ? white : 0.f;
  }
}

#undef MESOSCAN_ROW_KERNEL

// One row's N-step fits, per thread: for every period (x axis then y),
// the wrapped desktop position and the amplitude (full-scale units), and the
// coarsest x period's mean above black.
class RowFits {
 public:
  // `cos_d` and `sin_d`: each step's shift, as the statistics use them.
  RowFits(const Model& model, const Photos& photos,
          const PhaseAxisOnDesktop axes[2], int coarsest,
          const std::vector<double>& cos_d, const std::vector<double>& sin_d)
      : model_(model),
        photos_(photos),
        coarsest_(coarsest),
        cos_(cos_d.begin(), cos_d.end()),
        sin_(sin_d.begin(), sin_d.end()) {
    width_ = photos.patterns[0].width;
    for (int a = 0; a < 2; ++a)
      for (int f = 0; f < static_cast<int>(axes[a].periods.size()); ++f) {
        Period q;
        q.axis = a;
        q.index = f;
        q.period = static_cast<float>(axes[a].periods[f]);
        q.origin = static_cast<float>(axes[a].FoldedOrigin(f));
        q.per_radian = static_cast<float>(axes[a].PixelsPerRadian(f));
        periods_.push_back(q);
      }
    const std::size_t n = periods_.size() * width_;
    wrapped_.resize(n);
    amplitude_.resize(n);
    for (auto* v :
         {&offset_, &scale_, &base_, &sample_, &c_, &s_, &sum_, &mean_coarse_})
      v->resize(width_);
  }

  void Fit(int y) {
    const int w = width_;
    const Photos& ph = photos_;
    if (ph.linearisation)
      PhotoLinearisation::RowConstants(ph.black.Row(y), ph.white.Row(y), w,
                                       offset_.data(), scale_.data());
    for (int x = 0; x < w; ++x) base_[x] = static_cast<float>(ph.Black(x, y));
    const int steps = model_.phase.steps;
    for (std::size_t i = 0; i < periods_.size(); ++i) {
      const Period& q = periods_[i];
      float* c = c_.data();
      float* s = s_.data();
      float* sum = sum_.data();
      std::fill(c, c + w, 0.f);
      std::fill(s, s + w, 0.f);
      std::fill(sum, sum + w, 0.f);
      for (int k = 0; k < steps; ++k) {
        const uint16_t* row =
            ph.patterns[PhasePatternIndex(model_, q.axis, q.index, k)].Row(y);
        float* v = sample_.data();
        if (ph.linearisation)
          ph.linearisation->LineariseRow(row, offset_.data(), scale_.data(), w,
                                         v);
        else
          ScaleRow(row, w, v);
        AccumulateStep(v, cos_[k], sin_[k], w, c, s, sum);
      }
      PhaseAndAmplitude(c, s, w, 2.0f / steps, q.period, q.origin, q.per_radian,
                        wrapped_.data() + i * w, amplitude_.data() + i * w);
      if (q.axis == 0 && q.index == coarsest_) {
        const float inv_steps = 1.0f / steps;
        for (int x = 0; x < w; ++x)
          mean_coarse_[x] = sum[x] * inv_steps - base_[x];
      }
    }
  }

  int num_periods() const { return static_cast<int>(periods_.size()); }
  const float* wrapped_row(int i) const { return &wrapped_[i * width_]; }
  const float* amplitude_row(int i) const { return &amplitude_[i * width_]; }
  float wrapped(int i, int x) const { return wrapped_[i * width_ + x]; }
  float amplitude(int i, int x) const { return amplitude_[i * width_ + x]; }
  float mean_coarse(int x) const { return mean_coarse_[x]; }

 private:
  struct Period {
    int axis = 0, index = 0;
    float period = 0, origin = 0, per_radian = 0;
  };
  const Model& model_;
  const Photos& photos_;
  const int coarsest_;
  int width_ = 0;
  std::vector<float> cos_, sin_;
  std::vector<Period> periods_;
  std::vector<float> offset_, scale_, base_, sample_, c_, s_, sum_,
      mean_coarse_;
  std::vector<float> wrapped_, amplitude_;
};

// Row y of `map`'s planes and of `near_edge`.
RowOutputs RowRefs(PhaseMap* map, Plane<uint8_t>* near_edge, int y) {
  return {map->x.Row(y),    map->y.Row(y),        map->modulation.Row(y),
          map->blur.Row(y), map->blur_min.Row(y), map->white.Row(y),
          map->used.Row(y), near_edge->Row(y)};
}

// Row y as a pixel without a position and outside the mask has it.
void ClearRow(int y, PhaseMap* map, Plane<uint8_t>* near_edge) {
  const RowOutputs out = RowRefs(map, near_edge, y);
  const int n = map->x.width();
  std::fill(out.x, out.x + n, kNaN);
  std::fill(out.y, out.y + n, kNaN);
  std::fill(out.modulation, out.modulation + n, 0.f);
  std::fill(out.blur, out.blur + n, kNaN);
  std::fill(out.blur_min, out.blur_min + n, kNaN);
  std::fill(out.white, out.white + n, 0.f);
  std::fill(out.used, out.used + n, 0u);
  std::fill(out.near_edge, out.near_edge + n, uint8_t{0});
}

// Standard deviation of a period's amplitude (fraction of full scale) from
// noise alone: the median over a lattice of lit pixels of what the N-step
// fits leave unexplained (N > 3), or, with 3 steps, of how far each
// period's mean lies from half of white + black, which a sinusoid of full
// swing has.
double AmplitudeNoise(const Model& model, const Photos& photos,
                      const std::vector<double>& cos_d,
                      const std::vector<double>& sin_d, double min_white) {
  const int width = photos.patterns[0].width;
  const int height = photos.patterns[0].height;
  const bool has_white = !photos.white.empty();
  const int steps = model.phase.steps;
  // A period's mean, in units of white - black above black.
  const double mean_share =
      model.phase.Light(0) + 0.5 * model.phase.FullContrast();
  const bool by_mean = steps == 3;
  if (by_mean && !has_white) return 0;
  const int step = LatticeStep(width, height);
  std::vector<double> variances;
  for (int y = step / 2; y < height; y += step)
    for (int x = step / 2; x < width; x += step) {
      const double b = photos.Black(x, y);
      const double level = has_white ? photos.Level(x, y) : 1.0;
      if (has_white && level < min_white) continue;
      double sum_sq = 0;
      int dof = 0;
      for (int a = 0; a < 2; ++a)
        for (int f = 0; f < model.phase.NumPeriods(a); ++f) {
          const PeriodSums p =
              SumPeriod(model, photos, cos_d, sin_d, a, f, x, y);
          const double mean = p.sum / steps;
          if (by_mean) {
            const double d = mean - (b + mean_share * level);
            sum_sq += steps * d * d;  // the mean of N has 1/N the variance
            dof += 1;
          } else {
            sum_sq += std::max(0.0, p.sq - steps * mean * mean -
                                        2.0 / steps * (p.c * p.c + p.s * p.s));
            dof += steps - 3;
          }
        }
      if (dof > 0) variances.push_back(sum_sq / dof);
    }
  if (variances.empty()) return 0;
  auto mid = variances.begin() + variances.size() / 2;
  std::nth_element(variances.begin(), mid, variances.end());
  return std::sqrt(*mid * 2.0 / steps);
}

// The best contrast this capture shows under its screen-wide periods: the
// 95th percentile, over a lattice of lit pixels in the mask, of their contrast
// (relative to a full swing of the model's values), at most 1. A real
// display and camera fall short of their calibration by a few tenths
// everywhere; diffuse light lowers only the pixels it mixes into.
double CoarseContrastReference(const Model& model, const Photos& photos,
                               const std::vector<double>& cos_d,
                               const std::vector<double>& sin_d,
                               const PhaseAxisOnDesktop axes[2],
                               PlaneView<const uint8_t> mask,
                               double min_white) {
  if (photos.white.empty()) return 1;
  const int width = photos.patterns[0].width;
  const int height = photos.patterns[0].height;
  const int step = LatticeStep(width, height);
  const double full = model.phase.FullContrast();
  int coarse[2];
  for (int a = 0; a < 2; ++a) {
    coarse[a] = static_cast<int>(
        std::max_element(axes[a].periods.begin(), axes[a].periods.end()) -
        axes[a].periods.begin());
    if (axes[a].periods[coarse[a]] < 0.5 * axes[a].extent) coarse[a] = -1;
  }
  std::vector<double> contrasts;
  for (int y = step / 2; y < height; y += step)
    for (int x = step / 2; x < width; x += step) {
      if (!mask.empty() && !mask(x, y)) continue;
      const double level = photos.Level(x, y);
      if (level < min_white) continue;
      for (int a = 0; a < 2; ++a) {
        if (coarse[a] < 0) continue;
        const PeriodSums p =
            SumPeriod(model, photos, cos_d, sin_d, a, coarse[a], x, y);
        contrasts.push_back(2.0 / model.phase.steps * std::hypot(p.c, p.s) /
                            (0.5 * level * full));
      }
    }
  if (contrasts.empty()) return 1;
  auto at =
      contrasts.begin() + static_cast<long>(0.95 * (contrasts.size() - 1));
  std::nth_element(contrasts.begin(), at, contrasts.end());
  return std::min(1.0, *at);
}

// A lobe cut by a screen edge (or the gap) loses part of its light: its white
// level falls below that of neighbours whose lobes lie wholly on a screen.
// Positions near an edge are kept only when their white level shows no cut;
// any position only when most of its footprint reflects a screen (against
// a high quantile of the whites of the blocks around it: a whole region can
// be dim).
void RejectByWhiteLevel(const Plane<uint8_t>& near_edge,
                        const PhaseDecodeOptions& options, PhaseMap* map) {
  const int width = near_edge.width(), height = near_edge.height();
  auto reference_pixel = [&](int u, int v) {
    return !near_edge(u, v) && std::isfinite(map->x(u, v));
  };
  // Per block of b x b pixels, the reference whites' quantile (the
  // brightest, at quantile 1).
  const int b = std::max(8, std::min(width, height) / 16);
  const int bw = (width + b - 1) / b, bh = (height + b - 1) / b;
  std::vector<float> block(static_cast<std::size_t>(bw) * bh, 0.f);
  ParallelFor(0, bh, [&](long v0, long v1) {  // rows of blocks
    std::vector<float> values;
    for (long v = v0; v < v1; ++v)
      for (int u = 0; u < bw; ++u) {
        values.clear();
        for (int y = static_cast<int>(v) * b;
             y < std::min<long>(height, (v + 1) * b); ++y) {
          const float* whites = map->white.Row(y);
          for (int x = u * b; x < std::min(width, (u + 1) * b); ++x)
            if (reference_pixel(x, y)) values.push_back(whites[x]);
        }
        if (values.empty()) continue;
        const auto at = values.begin() +
                        static_cast<long>(options.white_reference_quantile *
                                          (values.size() - 1));
        std::nth_element(values.begin(), at, values.end());
        block[v * bw + u] = *at;
      }
  });
  // Per block, the brightest of the 3 x 3 blocks around it.
  std::vector<float> around(block.size(), 0.f);
  for (int v = 0; v < bh; ++v)
    for (int u = 0; u < bw; ++u) {
      float& m = around[v * bw + u];
      for (int j = std::max(0, v - 1); j <= std::min(bh - 1, v + 1); ++j)
        for (int i = std::max(0, u - 1); i <= std::min(bw - 1, u + 1); ++i)
          m = std::max(m, block[j * bw + i]);
    }
  const int r = options.edge_window;
  const float min_share = static_cast<float>(options.min_white_share);
  // Decided for all pixels first (the neighbourhood test reads positions),
  // then cleared.
  Plane<uint8_t> keep(width, height);
  ParallelFor(0, height, [&](long y0, long y1) {
    for (long yl = y0; yl < y1; ++yl) {
      const int y = static_cast<int>(yl);
      const float* xs = map->x.Row(y);
      const float* whites = map->white.Row(y);
      const uint8_t* edge = near_edge.Row(y);
      uint8_t* out = keep.Row(y);
      for (int u = 0; u < bw; ++u) {
        const float wide = min_share * around[(y / b) * bw + u];
        for (int x = u * b; x < std::min(width, (u + 1) * b); ++x)
          out[x] = !std::isfinite(xs[x]) || whites[x] >= wide;
      }
      for (int x = 0; x < width; ++x) {
        if (!out[x] || !edge[x] || !std::isfinite(xs[x])) continue;
        float local = 0;
        for (int v = std::max(0, y - r); v <= std::min(height - 1, y + r); ++v)
          for (int u = std::max(0, x - r); u <= std::min(width - 1, x + r); ++u)
            if (reference_pixel(u, v))
              local = std::max(local, map->white(u, v));
        out[x] = local > 0 && whites[x] >= options.edge_white_ratio * local;
      }
    }
  });
  ParallelFor(0, height, [&](long y0, long y1) {
    for (long yl = y0; yl < y1; ++yl) {
      const int y = static_cast<int>(yl);
      const uint8_t* k = keep.Row(y);
      for (int x = 0; x < width; ++x)
        if (!k[x]) {
          map->x(x, y) = map->y(x, y) = kNaN;
          map->modulation(x, y) = 0;
          map->blur(x, y) = map->blur_min(x, y) = kNaN;
          map->used(x, y) = 0;
        }
    }
  });
}

}  // namespace

void PhaseDecodeOptions::Check() const {
  const std::string w = "phase decode options";
  Require(min_white >= 0 && min_white < 1, w, "min white must be in [0, 1)");
  Require(min_coarse_contrast >= 0 && min_coarse_contrast <= 1, w,
          "min coarse contrast must be in [0, 1]");
  Require(noise_factor >= 0 && noise_factor <= 100, w,
          "noise factor must be 0 to 100");
  Require(min_modulation > 0 && min_modulation <= 1, w,
          "min modulation must be in (0, 1]");
  Require(trusted_modulation >= min_modulation && trusted_modulation <= 1, w,
          "trusted modulation must be in [min modulation, 1]");
  Require(max_disagreement > 0 && max_disagreement < 0.5, w,
          "max disagreement must be in (0, 0.5)");
  Require(search_disagreement > 0 && search_disagreement <= max_disagreement, w,
          "search disagreement must be in (0, max disagreement]");
  Require(edge_margin >= 0, w, "edge margin must be >= 0");
  Require(edge_white_ratio > 0, w, "edge white ratio must be positive");
  Require(min_white_share >= 0 && min_white_share <= 1, w,
          "min white share must be in [0, 1]");
  Require(white_reference_quantile >= 0.5 && white_reference_quantile <= 1, w,
          "white reference quantile must be in [0.5, 1]");
  Require(edge_window >= 1 && edge_window <= 64, w,
          "edge window must be 1 to 64 pixels");
  Require(lobe_tolerance > 0, w, "lobe tolerance must be positive");
}

PhaseMap::PhaseMap(int width, int height, Uninitialised)
    : x(width, height),
      y(width, height),
      modulation(width, height),
      blur(width, height),
      blur_min(width, height),
      white(width, height),
      used(width, height) {}

PhaseMap::PhaseMap(int width, int height)
    : x(width, height, kNaN),
      y(width, height, kNaN),
      modulation(width, height, 0.f),
      blur(width, height, kNaN),
      blur_min(width, height, kNaN),
      white(width, height, 0.f),
      used(width, height, 0u) {}

double LobeSigma(double coarse_period, double coarse_contrast,
                 double fine_period, double fine_contrast) {
  if (fine_period < coarse_period) {
    const double fade = GaussianFade(coarse_period, fine_period);
    return std::sqrt(std::log(std::max(1.0, coarse_contrast / fine_contrast)) /
                     fade);
  }
  return coarse_period / (std::sqrt(2.0) * M_PI) *
         std::sqrt(-std::log(std::clamp(coarse_contrast, 1e-9, 1.0)));
}

PhaseMap DecodePhaseShift(
    const Model& model, const Setup& setup,
    const std::vector<PlaneView<const uint16_t>>& patterns,
    PlaneView<const uint16_t> black, PlaneView<const uint16_t> white,
    const PhaseDecodeOptions& options, PlaneView<const uint8_t> mask) {
  options.Check();
  MESO_CHECK(mask.empty() || (mask.width == patterns[0].width &&
                              mask.height == patterns[0].height));
  MESO_CHECK(model.IsPhaseShift());
  MESO_CHECK(static_cast<int>(patterns.size()) == model.num_patterns());
  const int width = patterns[0].width, height = patterns[0].height;
  for (const auto& p : patterns)
    MESO_CHECK(p.width == width && p.height == height);
  MESO_CHECK(black.empty() || (black.width == width && black.height == height));
  MESO_CHECK(white.empty() || (white.width == width && white.height == height));
  std::optional<PhotoLinearisation> linearisation;
  if (options.linearise) {
    MESO_CHECK(!black.empty() && !white.empty() && !setup.response.empty());
    linearisation.emplace(setup.response);
  }
  const Photos photos{patterns, black, white,
                      linearisation ? &*linearisation : nullptr};
  const PhaseAxisOnDesktop axes[2] = {PhaseAxisOf(model, setup, 0),
                                      PhaseAxisOf(model, setup, 1)};
  const AxisPlan plans[2] = {AxisPlan(axes[0]), AxisPlan(axes[1])};
  const int nfs[2] = {model.phase.NumPeriods(0), model.phase.NumPeriods(1)};
  const int steps = model.phase.steps;
  // Contrasts count against what a perfect mirror shows (the value range).
  const double full_contrast = model.phase.FullContrast();
  const double mean_share = model.phase.Light(0) + 0.5 * full_contrast;
  std::vector<double> cos_d(steps), sin_d(steps);
  for (int k = 0; k < steps; ++k) {
    cos_d[k] = std::cos(2 * M_PI * k / steps);
    sin_d[k] = std::sin(2 * M_PI * k / steps);
  }
  int coarsest = 0;
  for (int f = 1; f < nfs[0]; ++f)
    if (axes[0].periods[f] > axes[0].periods[coarsest]) coarsest = f;
  PixelLevels capture_levels;  // each thread copies it and sets its level
  capture_levels.amplitude_noise =
      AmplitudeNoise(model, photos, cos_d, sin_d, options.min_white);
  PhaseMap map(width, height, PhaseMap::kUninitialised);
  map.coarse_contrast_reference = CoarseContrastReference(
      model, photos, cos_d, sin_d, axes, mask, options.min_white);
  // The diffuse-light test counts against the capture's best contrast.
  PhaseDecodeOptions effective = options;
  effective.min_coarse_contrast *= map.coarse_contrast_reference;
  // The amplitude floor is the capture's own noise.
  capture_levels.min_amplitude =
      options.noise_factor * capture_levels.amplitude_noise;
  // 1: decoded within the edge margin, to be tested against its neighbours.
  Plane<uint8_t> near_edge(width, height);
  std::vector<long> lit_rows(height, 0), low_rows(height, 0);
  const bool by_row[2] = {plans[0].RowDecodable(), plans[1].RowDecodable()};
  const ScreenSpans spans(setup, options.edge_margin);
  ParallelFor(0, height, [&](long y0, long y1) {
    RowFits fits(model, photos, axes, coarsest, cos_d, sin_d);
    const int nf = fits.num_periods();
    std::vector<double> w(nf), r(nf);
    std::vector<std::pair<double, double>> consistent;
    PixelLevels levels = capture_levels;
    // Per row: each pixel's level, what makes its amplitudes contrasts, and
    // each axis's results (from the row kernel or DecodeAxis).
    std::vector<float> level_row(width), to_relative(width), sx(width),
        sw(width), sh(width);
    std::vector<float> row_out[2][3];
    std::vector<uint8_t> row_ok[2], lit(width);
    std::vector<uint32_t> row_used[2];
    std::vector<const float*> wrapped_rows(nf), amplitude_rows(nf);
    for (int a = 0; a < 2; ++a) {
      for (auto& v : row_out[a]) v.resize(width);
      row_ok[a].assign(width, 0);
      row_used[a].resize(width);
    }
    for (long yl = y0; yl < y1; ++yl) {
      const int y = static_cast<int>(yl);
      const uint8_t* mask_row = mask.empty() ? nullptr : mask.Row(y);
      if (mask_row && std::none_of(mask_row, mask_row + width,
                                   [](uint8_t m) { return m != 0; })) {
        ClearRow(y, &map, &near_edge);
        continue;
      }
      // Per axis and period: N-step least squares phase and amplitude.
      fits.Fit(y);
      for (int x = 0; x < width; ++x) {
        const double level = white.empty() ? fits.mean_coarse(x) / mean_share
                                           : photos.Level(x, y);
        level_row[x] = static_cast<float>(level);
        lit[x] = (!mask_row || mask_row[x]) && level >= options.min_white;
        to_relative[x] =
            level >= options.min_white
                ? static_cast<float>(1 / (0.5 * level * full_contrast))
                : 0.f;
      }
      for (int i = 0; i < nf; ++i) {
        wrapped_rows[i] = fits.wrapped_row(i);
        amplitude_rows[i] = fits.amplitude_row(i);
      }
      for (int a = 0; a < 2; ++a) {
        if (by_row[a])
          DecodeAxisRow(plans[a], wrapped_rows.data() + a * nfs[0],
                        amplitude_rows.data() + a * nfs[0], to_relative.data(),
                        static_cast<float>(capture_levels.min_amplitude),
                        effective, width, row_out[a][0].data(),
                        row_out[a][1].data(), row_out[a][2].data(),
                        row_ok[a].data());
        const uint32_t all = (uint32_t{1} << nfs[a]) - 1;
        for (int x = 0; x < width; ++x) row_used[a][x] = all;
      }
      // The pixels the row kernel left: the scalar decoder.
      long lit_count = 0, low_count = 0;
      for (int x = 0; x < width; ++x) {
        if (!lit[x]) continue;
        ++lit_count;
        if (row_ok[0][x] && row_ok[1][x]) continue;
        levels.level = level_row[x] * full_contrast;
        bool low = false;
        for (int a = 0; a < 2; ++a) {
          if (row_ok[a][x]) continue;
          const int first = a * nfs[0];
          for (int i = first; i < first + nfs[a]; ++i) {
            w[i] = fits.wrapped(i, x);
            r[i] = fits.amplitude(i, x) * to_relative[x];
          }
          const AxisResult ar =
              DecodeAxis(plans[a], w.data() + first, r.data() + first, levels,
                         effective, &consistent);
          row_out[a][0][x] = static_cast<float>(ar.position);
          row_out[a][1][x] = static_cast<float>(ar.modulation);
          row_out[a][2][x] = static_cast<float>(ar.blur);
          row_used[a][x] = ar.used;
          low = low || ar.low_coarse_contrast;
        }
        low_count += low;
      }
      lit_rows[y] = lit_count;
      low_rows[y] = low_count;
      LocateOnScreens(spans, row_out[0][0].data(), width, sx.data(), sw.data(),
                      sh.data());
      WriteDecodedRow(
          row_out[0][0].data(), row_out[1][0].data(), row_out[0][1].data(),
          row_out[1][1].data(), row_out[0][2].data(), row_out[1][2].data(),
          row_used[0].data(), row_used[1].data(), sx.data(), sw.data(),
          sh.data(), lit.data(), level_row.data(), mask_row, spans.edge_margin,
          width, RowRefs(&map, &near_edge, y));
    }
  });
  for (int y = 0; y < height; ++y) {
    map.lit += lit_rows[y];
    map.low_coarse_contrast += low_rows[y];
  }
  RejectByWhiteLevel(near_edge, options, &map);
  return map;
}

std::string CoarseContrastWarning(const PhaseMap& map,
                                  const PhaseDecodeOptions& options) {
  if (map.lit == 0 || map.low_coarse_contrast < 0.25 * map.lit) return "";
  char text[640];
  std::snprintf(
      text, sizeof(text),
      "%.0f %% of the lit pixels have less than %.2f contrast under the "
      "screen-wide sinusoids (--min-coarse-contrast %.2f of the capture's "
      "best, %.2f) and got no normal: "
      "either diffuse light from the sample (plastic, tape, skin: use a "
      "model of short periods only, e.g. model create --type PHASESHIFT "
      "--periods 523,457,389 --steps 4) or a camera or display response the "
      "patterns were not made for (run mesoscan measure-display and make "
      "the model with --display-profile)",
      100.0 * map.low_coarse_contrast / map.lit,
      options.min_coarse_contrast * map.coarse_contrast_reference,
      options.min_coarse_contrast, map.coarse_contrast_reference);
  return text;
}

}  // namespace mesoscan
