#include "mesoscan/recovery/spill_rejection.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "mesoscan/recovery/falloff_fit.h"
#include "mesoscan/util/check.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan {
namespace {

// Lights per steradian around light l, seen from p.
double LightDensity(const LightGrid& grid, const Setup& setup, int l,
                    const Eigen::Vector3f& p, double* cos_emission) {
  const Screen& s = setup.screens[grid.ScreenOf(l)];
  const Eigen::Vector3d d = p.cast<double>() - grid.Position(l);
  const double dist = d.norm();
  const double cos_emit = s.EmitDirection().dot(d) / dist;
  *cos_emission = cos_emit;
  const double area = s.width_px * s.pixel_pitch_mm.x() /
                      grid.columns_per_screen() * s.height_px *
                      s.pixel_pitch_mm.y() / grid.vertical();
  return cos_emit > 1e-6 ? dist * dist / (area * cos_emit) : 0.0;
}

// Lights at least (margin_columns, margin_rows) from every edge of their
// screen.
bool Interior(const LightGrid& grid, int l, int margin_columns,
              int margin_rows) {
  const int col =
      l % grid.horizontal() - grid.ScreenOf(l) * grid.columns_per_screen();
  const int row = l / grid.horizontal();
  return col >= margin_columns &&
         col < grid.columns_per_screen() - margin_columns &&
         row >= margin_rows && row < grid.vertical() - margin_rows;
}

}  // namespace

void SpillOptions::Check() const {
  Require(min_lobe_fraction >= 0 && min_lobe_fraction < 1, "spill rejection",
          "min lobe fraction must be in [0, 1)");
  Require(edge_margin >= 0 && edge_margin < 0.5 && min_reference_pixels >= 1,
          "spill rejection",
          "edge margin must be in [0, 0.5) and reference pixels >= 1");
}

long RejectSpill(const LightGrid& grid, const Setup& setup,
                 const SurfacePoints& points, PlaneView<const float> white,
                 const SpillOptions& options, LightMap* map) {
  options.Check();
  if (options.min_lobe_fraction <= 0) return 0;
  const int w = map->light.width(), h = map->light.height();
  MESO_CHECK(white.width == w && white.height == h && points.width() == w);
  // A glossy lobe spans several lights: spill can decode a few lights in
  // from an edge, and the reference must come from lights well inside.
  const int mx =
      std::max(1, static_cast<int>(std::lround(options.edge_margin *
                                               grid.columns_per_screen())));
  const int my = std::max(
      1, static_cast<int>(std::lround(options.edge_margin * grid.vertical())));
  // White level over the lobe model, for a decoded pixel, and the cosine of
  // the angle at which its light emits toward it.
  auto raw_ratio = [&](int x, int y, double* cos_emit) {
    const double density =
        LightDensity(grid, setup, map->light(x, y), points(x, y), cos_emit);
    return density > 0 ? white(x, y) / density : 0.0;
  };
  // The reference from interior-light pixels; a sparse lattice of pixels is
  // plenty for a median and keeps this off the recovery's critical path.
  const int step = FalloffLatticeStep(w, h);
  std::vector<double> log_ratio, log_cos;
  for (int y = 0; y < h; y += step)
    for (int x = 0; x < w; x += step) {
      const int l = map->light(x, y);
      if (l < 0 || !points(x, y).allFinite() || !Interior(grid, l, mx, my))
        continue;
      double c = 0;
      const double r = raw_ratio(x, y, &c);
      if (r > 0 && c > 1e-3) {
        log_ratio.push_back(std::log(r));
        log_cos.push_back(std::log(c));
      }
    }
  if (static_cast<int>(log_ratio.size()) < options.min_reference_pixels)
    return 0;
  // LCD panels dim with the viewing angle (thesis fig. 4.1), roughly as
  // cos^k: fit k on the reference (log-log regression). It is used only when
  // it explains the reference's spread (at least a fifth of it), so that the
  // falloff is not mistaken for a lumpy lobe or for spill, while a sample
  // without falloff keeps the plain model.
  const double fitted_k = FitCosineExponent(log_cos, log_ratio);
  // Median and interquartile spread / median of the reference at exponent k.
  auto reference_at = [&](double k, float* median) {
    std::vector<float> reference(log_ratio.size());
    for (std::size_t i = 0; i < log_ratio.size(); ++i)
      reference[i] =
          static_cast<float>(std::exp(log_ratio[i] - k * log_cos[i]));
    auto quantile = [&](double q) {
      auto it =
          reference.begin() + static_cast<long>(q * (reference.size() - 1));
      std::nth_element(reference.begin(), it, reference.end());
      return *it;
    };
    const float q25 = quantile(0.25), q75 = quantile(0.75);
    *median = quantile(0.5);
    return *median > 0 ? (q75 - q25) / *median : 1e9f;
  };
  float median = 0, median_k = 0;
  double k = 0;
  float spread = reference_at(0, &median);
  if (fitted_k > 0) {
    const float spread_k = reference_at(fitted_k, &median_k);
    if (spread_k < 0.8f * spread) {
      k = fitted_k;
      spread = spread_k;
      median = median_k;
    }
  }
  auto ratio = [&](int x, int y) {
    double c = 0;
    const double r = raw_ratio(x, y, &c);
    if (k == 0) return static_cast<float>(r);
    return c > 1e-3 ? static_cast<float>(r / std::pow(c, k)) : 0.f;
  };
  // A lobe narrower than the light spacing makes the white level lumpy (it
  // depends on how near the nearest light is): the full-lobe model does not
  // hold, and spill then costs no more than the light grid itself.
  if (!(spread <= options.max_reference_spread)) return 0;
  const float limit = static_cast<float>(options.min_lobe_fraction) * median;
  std::vector<long> rejected_rows(h, 0);
  ParallelFor(0, h, [&](long y0, long y1) {
    for (long yl = y0; yl < y1; ++yl) {
      const int y = static_cast<int>(yl);
      for (int x = 0; x < w; ++x) {
        const int l = map->light(x, y);
        if (l < 0 || Interior(grid, l, mx, my) || !points(x, y).allFinite())
          continue;
        if (ratio(x, y) < limit) {
          map->light(x, y) = -1;
          map->strength(x, y) = 0;
          ++rejected_rows[y];
        }
      }
    }
  });
  long rejected = 0;
  for (long r : rejected_rows) rejected += r;
  return rejected;
}

}  // namespace mesoscan
