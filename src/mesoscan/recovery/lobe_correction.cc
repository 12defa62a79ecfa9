#include "mesoscan/recovery/lobe_correction.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <optional>
#include <vector>

#include "mesoscan/illumination/phase_shift.h"
#include "mesoscan/recovery/falloff_fit.h"
#include "mesoscan/util/check.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr double kConverged = 0.2;  // screen pixels: a fit this close stops
// ... once the fitted width also changes by less than this share a step
// (0.3 %: the exponent to 0.6 %, far below a pixel's own spread).
constexpr double kWidthConverged = 3e-3;

// A lobe fit's state: the mirror point (desktop pixels), the Phong exponent,
// and the narrower axis's width the last step decoded (screen pixels).
struct LobeEstimate {
  double tx = 0, ty = 0, n = 1, sigma_min = 0;
};

// What the lobe fit made of a pixel.
enum class LobeFit : uint8_t {
  kRejected = 0,  // the fit failed: no normal
  kFitted = 1,    // moved to the fitted mirror point
  kAsDecoded = 2  // no Phong lobe to trace: left where it decoded
};

// Gauss-Legendre nodes and weights of order q on (0, 1): Newton on the
// Legendre polynomial's roots.
void GaussLegendre(int q, std::vector<double>* nodes,
                   std::vector<double>* weights) {
  nodes->resize(q);
  weights->resize(q);
  for (int i = 0; i < q; ++i) {
    double x = std::cos(M_PI * (i + 0.75) / (q + 0.5)), dp = 1;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = x;
      for (int k = 2; k <= q; ++k) {
        const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = q * (x * p1 - p0) / (x * x - 1);
      const double step = p1 / dp;
      x -= step;
      if (std::abs(step) < 1e-15) break;
    }
    (*nodes)[i] = 0.5 * (1 - x);
    (*weights)[i] = 1 / ((1 - x * x) * dp * dp);  // half of 2 / ((1-x^2) p'^2)
  }
}

// What the decoder would report for a lobe: per axis the position, and the
// larger axis's lobe sigma (screen pixels).
struct Decoded {
  double position[2];
  double sigma, sigma_min;  // the larger and the smaller axis's
};

// A Phong lobe about a mirror direction, traced to the screens and reduced
// to the decoder's statistics.
class LobeModel {
 public:
  LobeModel(const Model& model, const Setup& setup,
            const LobeCorrectionOptions& options, double lcd_falloff)
      : setup_(setup),
        periods_{PhaseAxisOf(model, setup, 0).periods,
                 PhaseAxisOf(model, setup, 1).periods},
        options_(options),
        lcd_falloff_(lcd_falloff) {
    for (int s = 0; s < static_cast<int>(setup.screens.size()); ++s) {
      frames_.emplace_back(setup.screens[s]);
      offsets_.push_back(setup.DesktopOffset(s));
    }
    const int q = options.lobe_samples;
    for (int k = 0; k < q; ++k) {
      cos_phi_.push_back(std::cos(2 * M_PI * (k + 0.5) / q));
      sin_phi_.push_back(std::sin(2 * M_PI * (k + 0.5) / q));
    }
    GaussLegendre(q, &u_, &u_weight_);
    for (int a = 0; a < 2; ++a) {
      for (double p : periods_[a])
        angular_[a].push_back(static_cast<float>(2 * M_PI / p));
      for (int f = 0; f < static_cast<int>(periods_[a].size()); ++f)
        coarse_to_fine_[a].push_back(f);
      std::sort(coarse_to_fine_[a].begin(), coarse_to_fine_[a].end(),
                [&](int u, int v) { return periods_[a][u] > periods_[a][v]; });
    }
  }

  // The camera-frame point of desktop position (x, y); false off the screens.
  bool DesktopPoint(double x, double y, Eigen::Vector3d* q) const {
    return DesktopPointInCamera(setup_, x, y, q) >= 0;
  }

  // The lobe of exponent n about the mirror direction toward desktop point
  // (x, y), seen from surface point p, decoded with the periods in `used`.
  bool Decode(const Eigen::Vector3d& p, double x, double y, double n,
              uint32_t used, Decoded* out) const {
    Eigen::Vector3d q;
    if (!DesktopPoint(x, y, &q)) return false;
    const Eigen::Vector3d r = (q - p).normalized();
    const Eigen::Vector3d normal = (r - p.normalized()).normalized();
    Eigen::Vector3d t1, t2;
    FrameAbout(r, &t1, &t2);
    // Each screen's view of the lobe frame, so that a direction costs a few
    // multiply-adds per screen.
    struct View {
      Eigen::Vector3d o, r, t1, t2;
    };
    thread_local std::vector<View> views;
    const int num_frames = static_cast<int>(frames_.size());
    views.resize(num_frames);
    for (int s = 0; s < num_frames; ++s) {
      const ScreenFrame<double>& f = frames_[s];
      views[s] = {f.PointInScreen(p), f.screen_from_camera * r,
                  f.screen_from_camera * t1, f.screen_from_camera * t2};
    }
    const double rn = r.dot(normal), t1n = t1.dot(normal), t2n = t2.dot(normal);
    const int samples = options_.lobe_samples;
    thread_local Eigen::ArrayXf hits[2], weights, phases, cosines, sines;
    hits[0].resize(samples * samples);
    hits[1].resize(samples * samples);
    weights.resize(samples * samples);
    int m = 0;
    double total = 0;
    const double exponent = 1.0 / (n + 1);
    for (int i = 0; i < samples; ++i) {
      // Phong importance sampling: cos a = u^(1 / (n + 1)), u in (0, 1);
      // Gauss-Legendre in u (the far tail is where the screen position
      // bends), uniform in the azimuth (periodic).
      const double cos_a = std::pow(u_[i], exponent);
      const double sin_a = std::sqrt(std::max(0.0, 1 - cos_a * cos_a));
      for (int k = 0; k < samples; ++k) {
        const double a1 = sin_a * cos_phi_[k], a2 = sin_a * sin_phi_[k];
        if (cos_a * rn + a1 * t1n + a2 * t2n <= 0) continue;  // below surface
        double best_t = std::numeric_limits<double>::infinity(), hx = 0, hy = 0,
               weight = 0;
        for (int s = 0; s < num_frames; ++s) {
          const ScreenFrame<double>& f = frames_[s];
          const View& v = views[s];
          const Eigen::Vector3d d = cos_a * v.r + a1 * v.t1 + a2 * v.t2;
          double sx, sy, t;
          bool hit = false;
          if (f.shaped) {
            // A measured screen shape: the exact (iterative) trace.
            const Screen& sc = setup_.screens[s];
            const std::optional<Eigen::Vector2d> h =
                sc.Trace(p, sc.camera_from_screen.linear() * d, &t);
            if (h) {
              hit = true;
              sx = h->x();
              sy = h->y();
            }
          } else {
            hit = HitScreenFrame<double>(v.o, d, f.pitch_x, f.pitch_y, f.width,
                                         f.height, &sx, &sy, &t);
          }
          if (hit && t < best_t) {
            best_t = t;
            hx = offsets_[s] + sx;
            hy = sy;
            weight = u_weight_[i] *
                     (lcd_falloff_ > 0 ? std::pow(d.z(), lcd_falloff_) : 1.0);
          }
        }
        if (weight <= 0) continue;
        total += weight;
        hits[0][m] = static_cast<float>(hx);
        hits[1][m] = static_cast<float>(hy);
        weights[m] = static_cast<float>(weight);
        ++m;
      }
    }
    if (total <= 0) return false;
    // Each used period's phasor, vectorised (float phases: 4000 px at
    // P = 32 is still 5e-5 rad).
    std::complex<double> sums[2][16] = {};
    for (int a = 0; a < 2; ++a)
      for (int f = 0; f < static_cast<int>(periods_[a].size()); ++f)
        if (used >> (16 * a + f) & 1) {
          phases = hits[a].head(m) * angular_[a][f];
          cosines = phases.cos();
          sines = phases.sin();
          sums[a][f] = {(weights.head(m) * cosines).sum(),
                        (weights.head(m) * sines).sum()};
        }
    const double target[2] = {x, y};
    out->sigma = 0;
    out->sigma_min = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 2; ++a) {
      // The decoder's unwrapping of the used periods, coarse to fine.
      double position = target[a], sum_w = 0, sum_wx = 0;
      int coarse = -1, fine = -1;
      for (int f : coarse_to_fine_[a]) {
        if (!(used >> (16 * a + f) & 1)) continue;
        const double period = periods_[a][f];
        const double wrapped = std::arg(sums[a][f]) / (2 * M_PI) * period;
        const double w = UnwrapWeight(std::abs(sums[a][f]) / total, period);
        sum_w += w;
        sum_wx += w * UnwrapNear(wrapped, period, position);
        position = sum_wx / sum_w;
        if (coarse < 0) coarse = f;
        fine = f;
      }
      if (coarse < 0) return false;
      out->position[a] = position;
      const double sigma =
          LobeSigma(periods_[a][coarse], std::abs(sums[a][coarse]) / total,
                    periods_[a][fine], std::abs(sums[a][fine]) / total);
      out->sigma = std::max(out->sigma, sigma);
      out->sigma_min = std::min(out->sigma_min, sigma);
    }
    return true;
  }

 private:
  const Setup& setup_;
  const std::vector<double> periods_[2];  // desktop pixels, per axis
  const LobeCorrectionOptions& options_;
  const double lcd_falloff_;
  std::vector<ScreenFrame<double>> frames_;
  std::vector<double> offsets_;  // each screen's desktop column offset
  std::vector<double> cos_phi_, sin_phi_;
  std::vector<double> u_, u_weight_;
  std::vector<float> angular_[2];       // 2 pi / period
  std::vector<int> coarse_to_fine_[2];  // period indices, longest first
};

}  // namespace

void LobeCorrectionOptions::Check() const {
  const std::string w = "lobe correction options";
  Require(min_blur >= 0, w, "min blur must be >= 0");
  Require(lobe_samples >= 2 && lobe_samples <= 64, w,
          "lobe samples must be 2 to 64 per axis");
  Require(iterations >= 1 && iterations <= 100, w,
          "iterations must be 1 to 100");
  Require((lcd_falloff >= 0 || lcd_falloff == -1) && std::isfinite(lcd_falloff),
          w, "LCD falloff must be >= 0, or -1 to fit it");
  Require(min_falloff_share >= 0 && min_falloff_share <= 1, w,
          "min falloff share must be in [0, 1]");
  Require(max_residual > 0, w, "max residual must be positive");
  Require(max_width_error > 0, w, "max width error must be positive");
  Require(window >= 0 && window <= 16, w, "window must be 0 to 16 pixels");
}

double PhongExponentOfWidth(const Screen& screen, const Eigen::Vector3d& q,
                            const Eigen::Vector3d& p, double sigma_px) {
  return PhongExponentOfWidth((q - p).norm(), sigma_px,
                              screen.pixel_pitch_mm.mean());
}

double EstimateLcdFalloff(const Setup& setup, const SurfacePoints& points,
                          const PhaseMap& map, double* explained) {
  const int width = map.x.width(), height = map.x.height();
  const int step = FalloffLatticeStep(width, height);
  std::vector<double> log_cos, log_white;
  for (int y = 0; y < height; y += step)
    for (int x = 0; x < width; x += step) {
      const double dx = map.x(x, y), dy = map.y(x, y), white = map.white(x, y);
      const Eigen::Vector3f p = points(x, y);
      double sx = 0;
      const int s = std::isfinite(dx) ? ScreenAtDesktopX(setup, dx, &sx) : -1;
      if (s < 0 || !(white > 0) || !p.allFinite()) continue;
      // Lobes well inside a screen: the whole lobe's light.
      const Screen& sc = setup.screens[s];
      const double blur = map.blur(x, y),
                   margin = 16 + 2 * (std::isfinite(blur) ? blur : 0.0);
      if (sx < margin || sx > sc.width_px - margin || dy < margin ||
          dy > sc.height_px - margin)
        continue;
      const Eigen::Vector3d q = sc.PointInCamera(sx, dy);
      const double c =
          (p.cast<double>() - q).normalized().dot(sc.EmitDirection());
      if (c <= 1e-3) continue;
      log_cos.push_back(std::log(c));
      log_white.push_back(std::log(white));
    }
  return FitCosineExponent(log_cos, log_white, explained);
}

Plane<float> CorrectLobeCentres(const Model& model, const Setup& setup,
                                const SurfacePoints& points,
                                const LobeCorrectionOptions& options,
                                PhaseMap* map, double* lcd_falloff) {
  options.Check();
  MESO_CHECK(model.IsPhaseShift() && model.phase.NumPeriods(0) <= 16 &&
             model.phase.NumPeriods(1) <= 16);
  const int width = map->x.width(), height = map->x.height();
  MESO_CHECK(points.width() == width && points.height() == height);
  double falloff = options.lcd_falloff;
  if (falloff < 0) {
    double explained = 0;
    falloff = EstimateLcdFalloff(setup, points, *map, &explained);
    if (explained < options.min_falloff_share) falloff = 0;
  }
  if (lcd_falloff) *lcd_falloff = falloff;
  const LobeModel lobe(model, setup, options, falloff);
  // Gloss is a material's: a lobe counts where most decoded neighbours have
  // one too. A mirror's footprint that straddles two slopes fades the
  // contrast alone, and that is no lobe to trace.
  const int k = options.window;
  Plane<uint8_t> glossy(width, height, 0);
  ParallelFor(0, height, [&](long y0, long y1) {
    for (long yl = y0; yl < y1; ++yl) {
      const int y = static_cast<int>(yl);
      for (int x = 0; x < width; ++x) {
        if (!(map->blur(x, y) >= options.min_blur)) continue;
        int decoded = 0, wide = 0;
        for (int v = std::max(0, y - k); v <= std::min(height - 1, y + k); ++v)
          for (int u = std::max(0, x - k); u <= std::min(width - 1, x + k); ++u)
            if (std::isfinite(map->x(u, v))) {
              ++decoded;
              wide += map->blur(u, v) >= options.min_blur;
            }
        glossy(x, y) = 2 * wide > decoded;
      }
    }
  });
  // A capture without wide lobes (a mirror) has nothing to fit.
  if (std::none_of(glossy.data(), glossy.data() + glossy.size(),
                   [](uint8_t g) { return g != 0; }))
    return Plane<float>();
  Plane<float> exponent(width, height, kNaN);
  // Fixed-point steps from `lobe_fit` (mirror point and exponent) toward
  // the mirror point whose lobe decodes to the measured place and, unless n
  // is fixed, width. Returns the last step's residual (screen pixels;
  // infinite when a trace failed); `lobe_fit` ends with the fitted lobe's
  // narrower-axis width.
  auto fit = [&](int x, int y, const Eigen::Vector3d& p, double sigma,
                 bool fixed_n, LobeEstimate* lobe_fit) {
    LobeEstimate& e = *lobe_fit;
    const double mx = map->x(x, y), my = map->y(x, y);
    double residual = std::numeric_limits<double>::infinity();
    for (int it = 0; it < options.iterations; ++it) {
      Decoded d;
      if (!lobe.Decode(p, e.tx, e.ty, e.n, map->used(x, y), &d))
        return std::numeric_limits<double>::infinity();
      const double ex = mx - d.position[0], ey = my - d.position[1];
      e.sigma_min = d.sigma_min;
      residual = std::hypot(ex, ey);
      e.tx += ex;
      e.ty += ey;
      // sigma ~ n^-1/2 for a lobe seen square-on.
      const double ratio = fixed_n ? 1 : d.sigma / sigma;
      if (d.sigma > 0) e.n = ClampPhongExponent(e.n * ratio * ratio);
      if (residual < kConverged && std::abs(ratio - 1) < kWidthConverged) break;
    }
    return residual;
  };
  // Pass 1: each glossy pixel's mirror point and exponent from its own
  // width.
  Plane<float> fx(width, height, kNaN), fy(width, height, kNaN);
  Plane<LobeFit> state(width, height, LobeFit::kRejected);
  ParallelFor(0, height, [&](long y0, long y1) {
    for (long yl = y0; yl < y1; ++yl) {
      const int y = static_cast<int>(yl);
      // The last fit in this row (its shift off the decoded place and its
      // exponent): the next pixel's lobe is much like it, so it starts there.
      bool warm = false;
      double shift_x = 0, shift_y = 0, warm_n = 0;
      for (int x = 0; x < width; ++x) {
        const double sigma = map->blur(x, y);
        const double mx = map->x(x, y), my = map->y(x, y);
        state(x, y) = LobeFit::kAsDecoded;
        if (!std::isfinite(mx) || !glossy(x, y)) continue;
        const Eigen::Vector3d p = points(x, y).cast<double>();
        Eigen::Vector3d q;
        const int screen = DesktopPointInCamera(setup, mx, my, &q);
        if (!p.allFinite() || screen < 0) continue;
        // Start: the decoded place, and the exponent of a lobe of that
        // width seen square-on.
        LobeEstimate e;
        e.n = ClampPhongExponent(
            PhongExponentOfWidth(setup.screens[screen], q, p, sigma));
        e.tx = mx;
        e.ty = my;
        if (warm && lobe.DesktopPoint(mx + shift_x, my + shift_y, &q)) {
          e.tx += shift_x;
          e.ty += shift_y;
          e.n = warm_n;
        }
        const double residual = fit(x, y, p, sigma, false, &e);
        // A lobe whose other axis the fit does not explain is not Phong's
        // (a mirror's footprint across a slope, brushed metal): as decoded.
        const double measured_min = map->blur_min(x, y);
        if (std::isfinite(residual) && std::isfinite(measured_min) &&
            std::abs(e.sigma_min - measured_min) >
                options.max_width_error * measured_min)
          continue;
        state(x, y) = LobeFit::kRejected;
        if (!(residual <= options.max_residual) ||
            !lobe.DesktopPoint(e.tx, e.ty, &q))
          continue;
        state(x, y) = LobeFit::kFitted;
        fx(x, y) = static_cast<float>(e.tx);
        fy(x, y) = static_cast<float>(e.ty);
        exponent(x, y) = static_cast<float>(e.n);
        warm = true;
        shift_x = e.tx - mx;
        shift_y = e.ty - my;
        warm_n = e.n;
      }
    }
  });
  // Pass 2: the exponent is the material's, a single pixel's is noisy: each
  // fitted pixel is fitted again with the median exponent of the fitted
  // pixels around it, from where pass 1 ended.
  Plane<float> median_n(width, height, kNaN);
  ParallelFor(0, height, [&](long y0, long y1) {
    std::vector<float> values;
    for (long yl = y0; yl < y1; ++yl) {
      const int y = static_cast<int>(yl);
      for (int x = 0; x < width; ++x) {
        if (state(x, y) != LobeFit::kFitted) continue;
        values.clear();
        for (int v = std::max(0, y - k); v <= std::min(height - 1, y + k); ++v)
          for (int u = std::max(0, x - k); u <= std::min(width - 1, x + k); ++u)
            if (state(u, v) == LobeFit::kFitted)
              values.push_back(exponent(u, v));
        auto mid = values.begin() + values.size() / 2;
        std::nth_element(values.begin(), mid, values.end());
        median_n(x, y) = *mid;
      }
    }
  });
  ParallelFor(0, height, [&](long y0, long y1) {
    for (long yl = y0; yl < y1; ++yl) {
      const int y = static_cast<int>(yl);
      for (int x = 0; x < width; ++x) {
        if (state(x, y) == LobeFit::kAsDecoded) continue;
        if (state(x, y) == LobeFit::kFitted) {
          const Eigen::Vector3d p = points(x, y).cast<double>();
          LobeEstimate e;
          e.tx = fx(x, y);
          e.ty = fy(x, y);
          e.n = median_n(x, y);
          Eigen::Vector3d q;
          const double residual = fit(x, y, p, map->blur(x, y), true, &e);
          if (residual <= options.max_residual &&
              lobe.DesktopPoint(e.tx, e.ty, &q)) {
            map->x(x, y) = static_cast<float>(e.tx);
            map->y(x, y) = static_cast<float>(e.ty);
            exponent(x, y) = static_cast<float>(e.n);
            continue;
          }
        }
        map->x(x, y) = map->y(x, y) = kNaN;
        exponent(x, y) = kNaN;
      }
    }
  });
  return exponent;
}

}  // namespace mesoscan
