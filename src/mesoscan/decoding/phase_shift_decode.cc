#include "mesoscan/decoding/phase_shift_decode.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "mesoscan/illumination/phase_shift.h"
#include "mesoscan/util/check.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr double kMinLobePx = 2.0;  // narrower lobes need no edge margin
// The spacing of the lattice of about 20000 pixels that the capture-wide
// statistics (noise, best contrast) sample.
int LatticeStep(int width, int height) {
  return std::max(1,
                  static_cast<int>(std::sqrt(double(width) * height / 20000)));
}

struct AxisResult {
  double position = kNaN;            // desktop pixels
  double modulation = 0;             // finest used, relative
  double blur = kNaN;                // lobe sigma, pixels (set with position)
  uint32_t used = 0;                 // bit f: period f placed the pixel
  bool low_coarse_contrast = false;  // refused by min_coarse_contrast
};

// Per-thread buffers of DecodeAxis, so that no pixel allocates.
struct AxisScratch {
  std::vector<int> order;
  std::vector<double> unwrapped;
  // Consistent candidates: position and worst disagreement (in periods).
  std::vector<std::pair<double, double>> consistent;
};

// One axis of one pixel: wrapped positions w[f] and relative amplitudes
// r[f] of every period.
AxisResult DecodeAxis(const std::vector<double>& periods, const double* w,
                      const double* r, double level, double min_amplitude,
                      double amplitude_noise, double extent,
                      const PhaseDecodeOptions& options, AxisScratch* scratch) {
  AxisResult out;
  const int nf = static_cast<int>(periods.size());
  // Levels with contrast, coarse to fine. Contrast counts relative to the
  // best period's: a dielectric's white level is mostly diffuse light.
  const double best_r = *std::max_element(r, r + nf);
  const double min_r =
      std::max(options.min_modulation * best_r, min_amplitude / (0.5 * level));
  std::vector<int>& order = scratch->order;
  order.clear();
  for (int f = 0; f < nf; ++f)
    if (r[f] >= min_r) order.push_back(f);
  if (order.empty()) return out;
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return periods[a] > periods[b]; });
  const int coarse = order[0];
  const double pc = periods[coarse];
  // A period of half the desktop or more modulates the diffuse light the
  // whole screen casts, and that light shifts its phase; a highlight alone
  // (any lobe much narrower than the period) keeps nearly full contrast.
  if (pc >= 0.5 * extent && r[coarse] < options.min_coarse_contrast) {
    out.low_coarse_contrast = true;
    return out;
  }
  const int candidates =
      pc >= extent ? 1 : static_cast<int>(std::ceil(extent / pc)) + 1;
  // Agreement the chosen place needs, in periods. Among the tens of
  // candidates of a search the loose bound lets a wrong place agree by chance
  // (a footprint that sees two places offers one): there it is the pixel's
  // phase noise (noise_factor sigmas), at least search_disagreement. Rivals
  // are still every candidate within the loose bound.
  auto tolerance = [&](int f) {
    if (candidates == 1) return options.max_disagreement;
    const double phase_sigma =
        amplitude_noise / (2 * M_PI * std::max(1e-9, r[f] * 0.5 * level));
    return std::clamp(options.noise_factor * phase_sigma,
                      options.search_disagreement, options.max_disagreement);
  };
  auto& consistent = scratch->consistent;
  consistent.clear();
  double best_cost = std::numeric_limits<double>::infinity(), best = kNaN;
  int best_fine = coarse;
  uint32_t best_mask = 0;
  bool best_tight = false;
  std::vector<double>& unwrapped = scratch->unwrapped;
  unwrapped.resize(nf);
  for (int k = candidates == 1 ? 0 : -1; k < candidates; ++k) {
    double x = w[coarse] + k * pc;
    if (x < -0.5 || x > extent + 0.5) continue;
    // Successive unwrapping; the running estimate weighs each level by its
    // precision (amplitude / period)^2. A faint level that disagrees is too
    // fine for this pixel's footprint or lobe: it and finer ones are left
    // out. A contrasty one that disagrees rules the candidate out.
    double sum_w = 0, sum_wx = 0, cost = 0;
    bool ok = true;
    int used = 0, fine = coarse;
    uint32_t mask = 0;
    for (int f : order) {
      const double p = periods[f];
      const double xf = UnwrapNear(w[f], p, x);
      if (sum_w > 0 && std::abs(xf - x) > options.max_disagreement * p) {
        // Left out, but not to leave the coarsest period alone: a period
        // with this much contrast is not washed out by a wide lobe, so its
        // disagreement says the footprint saw two places.
        if (r[f] < options.trusted_modulation * best_r && used >= 2) break;
        ok = false;
        break;
      }
      unwrapped[used++] = xf;
      mask |= uint32_t{1} << f;
      const double wf = UnwrapWeight(r[f], p);
      sum_w += wf;
      sum_wx += wf * xf;
      x = sum_wx / sum_w;
      fine = f;
    }
    if (!ok) continue;
    // In search mode a lone coarse level says nothing about which candidate.
    if (candidates > 1 && used < std::min(3, nf)) continue;
    double worst = 0;
    bool tight = true;
    for (int u = 0; u < used; ++u) {
      const int f = order[u];
      const double d = (unwrapped[u] - x) / periods[f];
      cost += r[f] * r[f] * d * d;
      worst = std::max(worst, std::abs(d));
      tight = tight && std::abs(d) <= tolerance(f);
    }
    consistent.push_back({x, worst});
    if (cost < best_cost) {
      best_cost = cost;
      best = x;
      best_fine = fine;
      best_mask = mask;
      best_tight = tight;
    }
  }
  if (consistent.empty() || !best_tight || best < 0 || best >= extent)
    return out;
  // Unique: no other place agrees nearly as well (twice the best's worst
  // disagreement, at least a third of the allowed one).
  double best_worst = 1;
  for (const auto& c : consistent)
    if (std::abs(c.first - best) < 1)
      best_worst = std::min(best_worst, c.second);
  const double rival = std::max(2 * best_worst, options.max_disagreement / 3);
  for (const auto& c : consistent)
    if (std::abs(c.first - best) >= 1 && c.second < rival) return out;
  out.position = best;
  out.modulation = r[best_fine];
  out.used = best_mask;
  // One lobe must explain every level's contrast (a Gaussian fades as r =
  // r_c exp(-2 pi^2 sigma^2 (1/P^2 - 1/P_c^2))); a footprint that straddles
  // two distant screen positions (a crease, an edge) gives contrasts none
  // does, and the midpoint it decodes to is no normal.
  if (order.size() >= 2) {
    const int finest = order.back();
    auto fade = [&](int f) {
      return 2 * M_PI * M_PI * (1 / (periods[f] * periods[f]) - 1 / (pc * pc));
    };
    const double sigma2 =
        std::log(std::max(1.0, r[coarse] / r[finest])) / fade(finest);
    for (std::size_t u = 1; u + 1 < order.size(); ++u) {
      const int f = order[u];
      if (std::abs(r[f] - r[coarse] * std::exp(-sigma2 * fade(f))) >
          options.lobe_tolerance * best_r)
        return AxisResult{};
    }
  }
  out.blur = LobeSigma(pc, r[coarse], periods[best_fine], r[best_fine]);
  return out;
}

// One period's N-step sums at a pixel, v in fractions of full scale: v cos
// and v sin (phase and amplitude), v and v^2 (mean and residual).
struct PeriodSums {
  double c = 0, s = 0, sum = 0, sq = 0;
};

PeriodSums SumPeriod(const Model& model,
                     const std::vector<PlaneView<const uint16_t>>& patterns,
                     const std::vector<double>& cos_d,
                     const std::vector<double>& sin_d, int axis, int f, int x,
                     int y) {
  PeriodSums p;
  for (int k = 0; k < model.phase.steps; ++k) {
    const double v =
        patterns[PhasePatternIndex(model, axis, f, k)](x, y) * (1.0 / 65535.0);
    p.c += v * cos_d[k];
    p.s += v * sin_d[k];
    p.sum += v;
    p.sq += v * v;
  }
  return p;
}

// Standard deviation of a period's amplitude (fraction of full scale) from
// noise alone: the median over a lattice of lit pixels of what the N-step
// fits leave unexplained (N > 3), or, with 3 steps, of how far each
// period's mean lies from half of white + black, which a sinusoid of full
// swing has.
double AmplitudeNoise(const Model& model,
                      const std::vector<PlaneView<const uint16_t>>& patterns,
                      const std::vector<double>& cos_d,
                      const std::vector<double>& sin_d,
                      PlaneView<const uint16_t> black,
                      PlaneView<const uint16_t> white, double min_white) {
  const int width = patterns[0].width, height = patterns[0].height;
  const int steps = model.phase.steps;
  // A period's mean, in units of white - black above black.
  const double mean_share =
      model.phase.Light(0) + 0.5 * model.phase.FullContrast();
  const bool by_mean = steps == 3;
  if (by_mean && white.empty()) return 0;
  const int step = LatticeStep(width, height);
  constexpr double kScale = 1.0 / 65535.0;
  std::vector<double> variances;
  for (int y = step / 2; y < height; y += step)
    for (int x = step / 2; x < width; x += step) {
      const double b = black.empty() ? 0.0 : black(x, y) * kScale;
      const double level = white.empty() ? 1.0 : white(x, y) * kScale - b;
      if (!white.empty() && level < min_white) continue;
      double sum_sq = 0;
      int dof = 0;
      for (int a = 0; a < 2; ++a)
        for (int f = 0; f < model.phase.NumPeriods(a); ++f) {
          const PeriodSums p =
              SumPeriod(model, patterns, cos_d, sin_d, a, f, x, y);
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
double CoarseContrastReference(
    const Model& model, const std::vector<PlaneView<const uint16_t>>& patterns,
    const std::vector<double>& cos_d, const std::vector<double>& sin_d,
    const PhaseAxisOnDesktop axes[2], PlaneView<const uint16_t> black,
    PlaneView<const uint16_t> white, PlaneView<const uint8_t> mask,
    double min_white) {
  if (white.empty()) return 1;
  const int width = patterns[0].width, height = patterns[0].height;
  const int step = LatticeStep(width, height);
  const double full = model.phase.FullContrast();
  constexpr double kScale = 1.0 / 65535.0;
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
      const double b = black.empty() ? 0.0 : black(x, y) * kScale;
      const double level = white(x, y) * kScale - b;
      if (level < min_white) continue;
      for (int a = 0; a < 2; ++a) {
        if (coarse[a] < 0) continue;
        const PeriodSums p =
            SumPeriod(model, patterns, cos_d, sin_d, a, coarse[a], x, y);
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
// the brightest white of the blocks around it: a whole region can be dim).
void RejectByWhiteLevel(const Plane<uint8_t>& near_edge,
                        const PhaseDecodeOptions& options, PhaseMap* map) {
  const int width = near_edge.width(), height = near_edge.height();
  auto reference_pixel = [&](int u, int v) {
    return !near_edge(u, v) && std::isfinite(map->x(u, v));
  };
  // Brightest reference white per block of b x b pixels.
  const int b = std::max(8, std::min(width, height) / 16);
  const int bw = (width + b - 1) / b, bh = (height + b - 1) / b;
  std::vector<float> block(static_cast<std::size_t>(bw) * bh, 0.f);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      if (reference_pixel(x, y)) {
        float& m = block[(y / b) * bw + x / b];
        m = std::max(m, map->white(x, y));
      }
  const int r = options.edge_window;
  std::vector<uint8_t> keep(near_edge.size(), 0);
  ParallelFor(0, height, [&](long y0, long y1) {
    for (long yl = y0; yl < y1; ++yl) {
      const int y = static_cast<int>(yl);
      for (int x = 0; x < width; ++x) {
        if (!std::isfinite(map->x(x, y))) continue;
        const float white = map->white(x, y);
        float wide = 0;
        for (int v = std::max(0, y / b - 1); v <= std::min(bh - 1, y / b + 1);
             ++v)
          for (int u = std::max(0, x / b - 1); u <= std::min(bw - 1, x / b + 1);
               ++u)
            wide = std::max(wide, block[v * bw + u]);
        bool ok = white >= options.min_white_share * wide;
        if (ok && near_edge(x, y)) {
          float local = 0;
          for (int v = std::max(0, y - r); v <= std::min(height - 1, y + r);
               ++v)
            for (int u = std::max(0, x - r); u <= std::min(width - 1, x + r);
                 ++u)
              if (reference_pixel(u, v))
                local = std::max(local, map->white(u, v));
          ok = local > 0 && white >= options.edge_white_ratio * local;
        }
        keep[static_cast<std::size_t>(y) * width + x] = ok;
      }
    }
  });
  for (std::size_t i = 0; i < keep.size(); ++i)
    if (!keep[i]) {
      map->x.data()[i] = map->y.data()[i] = kNaN;
      map->modulation.data()[i] = 0;
      map->blur.data()[i] = map->blur_min.data()[i] = kNaN;
      map->used.data()[i] = 0;
    }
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
  Require(edge_window >= 1 && edge_window <= 64, w,
          "edge window must be 1 to 64 pixels");
  Require(lobe_tolerance > 0, w, "lobe tolerance must be positive");
}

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
    const double fade =
        2 * M_PI * M_PI *
        (1 / (fine_period * fine_period) - 1 / (coarse_period * coarse_period));
    return std::sqrt(std::log(std::max(1.0, coarse_contrast / fine_contrast)) /
                     fade);
  }
  return coarse_period / (std::sqrt(2.0) * M_PI) *
         std::sqrt(-std::log(std::clamp(coarse_contrast, 1e-9, 1.0)));
}

int ScreenAtDesktopX(const Setup& setup, double x, double* sx) {
  for (int s = 0; s < static_cast<int>(setup.screens.size()); ++s) {
    const double local = x - setup.DesktopOffset(s);
    if (local >= 0 && local < setup.screens[s].width_px) {
      *sx = local;
      return s;
    }
  }
  return -1;
}

int DesktopPointInCamera(const Setup& setup, double x, double y,
                         Eigen::Vector3d* point) {
  double sx = 0;
  const int s = ScreenAtDesktopX(setup, x, &sx);
  if (s >= 0) *point = setup.screens[s].PointInCamera(sx, y);
  return s;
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
  const PhaseAxisOnDesktop axes[2] = {PhaseAxisOf(model, setup, 0),
                                      PhaseAxisOf(model, setup, 1)};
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
  const double amplitude_noise = AmplitudeNoise(
      model, patterns, cos_d, sin_d, black, white, options.min_white);
  PhaseMap map(width, height);
  map.coarse_contrast_reference =
      CoarseContrastReference(model, patterns, cos_d, sin_d, axes, black, white,
                              mask, options.min_white);
  // The diffuse-light test counts against the capture's best contrast.
  PhaseDecodeOptions effective = options;
  effective.min_coarse_contrast *= map.coarse_contrast_reference;
  // The amplitude floor is the capture's own noise.
  const double min_amplitude = options.noise_factor * amplitude_noise;
  // 1: decoded within the edge margin, to be tested against its neighbours.
  Plane<uint8_t> near_edge(width, height, 0);
  constexpr double kScale = 1.0 / 65535.0;
  std::vector<long> lit_rows(height, 0), low_rows(height, 0);
  ParallelFor(0, height, [&](long y0, long y1) {
    std::vector<double> w(nfs[0] + nfs[1]), r(nfs[0] + nfs[1]);
    AxisScratch scratch;
    for (long yl = y0; yl < y1; ++yl) {
      const int y = static_cast<int>(yl);
      for (int x = 0; x < width; ++x) {
        if (!mask.empty() && !mask(x, y)) continue;
        const double b = black.empty() ? 0.0 : black(x, y) * kScale;
        // Per axis and period: N-step least squares phase and amplitude.
        double mean_coarse = 0;
        for (int a = 0; a < 2; ++a)
          for (int f = 0; f < nfs[a]; ++f) {
            const PeriodSums ps =
                SumPeriod(model, patterns, cos_d, sin_d, a, f, x, y);
            const int i = (a == 0 ? 0 : nfs[0]) + f;
            w[i] = axes[a].Wrapped(f, std::atan2(ps.s, ps.c));
            r[i] = 2.0 / steps * std::sqrt(ps.c * ps.c + ps.s * ps.s);
            if (a == 0 && f == coarsest) mean_coarse = ps.sum / steps - b;
          }
        const double level =
            white.empty() ? mean_coarse / mean_share : white(x, y) * kScale - b;
        map.white(x, y) = static_cast<float>(std::max(0.0, level));
        if (level < options.min_white) continue;
        ++lit_rows[y];
        for (double& v : r) v /= 0.5 * level * full_contrast;
        const double amplitude_level = level * full_contrast;
        const AxisResult ax = DecodeAxis(
            axes[0].periods, w.data(), r.data(), amplitude_level, min_amplitude,
            amplitude_noise, axes[0].extent, effective, &scratch);
        const AxisResult ay =
            DecodeAxis(axes[1].periods, w.data() + nfs[0], r.data() + nfs[0],
                       amplitude_level, min_amplitude, amplitude_noise,
                       axes[1].extent, effective, &scratch);
        low_rows[y] += ax.low_coarse_contrast || ay.low_coarse_contrast;
        if (!std::isfinite(ax.position) || !std::isfinite(ay.position))
          continue;
        // Edge test on the screen the x position falls on.
        double sx = 0;
        const int screen = ScreenAtDesktopX(setup, ax.position, &sx);
        if (screen < 0) continue;
        const Screen& sc = setup.screens[screen];
        // Every decoded axis has a width (LobeSigma is finite).
        const double sigma = std::max(ax.blur, ay.blur);
        auto inside = [&](double margin) {
          return sx >= margin && sx <= sc.width_px - margin &&
                 ay.position >= margin && ay.position <= sc.height_px - margin;
        };
        if (!inside(0.5)) continue;
        // A lobe of a few pixels (or noise in its estimate) cannot bias much.
        if (sigma > kMinLobePx && !inside(0.5 + options.edge_margin * sigma))
          near_edge(x, y) = 1;
        map.x(x, y) = static_cast<float>(ax.position);
        map.y(x, y) = static_cast<float>(ay.position);
        map.modulation(x, y) =
            static_cast<float>(std::min(ax.modulation, ay.modulation));
        map.blur(x, y) = static_cast<float>(sigma);
        map.blur_min(x, y) = static_cast<float>(std::min(ax.blur, ay.blur));
        map.used(x, y) = ax.used | ay.used << 16;
      }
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
