#include "mesoscan/decoding/phase_axis.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mesoscan/util/check.h"
#include "mesoscan/util/fast_math.h"

namespace mesoscan {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

AxisPlan::AxisPlan(const PhaseAxisOnDesktop& axis)
    : periods(axis.periods), extent(axis.extent) {
  const int n = static_cast<int>(periods.size());
  for (int f = 0; f < n; ++f) {
    coarse_to_fine.push_back(f);
    inv_periods.push_back(1 / periods[f]);
  }
  std::stable_sort(coarse_to_fine.begin(), coarse_to_fine.end(),
                   [&](int a, int b) { return periods[a] > periods[b]; });
  fade.resize(static_cast<std::size_t>(n) * n);
  for (int c = 0; c < n; ++c)
    for (int f = 0; f < n; ++f)
      fade[c * n + f] = GaussianFade(periods[c], periods[f]);
}

bool AxisPlan::RowDecodable() const {
  const int n = static_cast<int>(periods.size());
  if (n < 1 || n > 8 || periods[coarse_to_fine[0]] < extent) return false;
  for (int u = 1; u < n; ++u)
    if (!(periods[coarse_to_fine[u]] < periods[coarse_to_fine[u - 1]]))
      return false;
  return true;
}

AxisResult DecodeAxis(const AxisPlan& plan, const double* w, const double* r,
                      const PixelLevels& levels,
                      const PhaseDecodeOptions& options,
                      std::vector<std::pair<double, double>>* consistent) {
  AxisResult out;
  const std::vector<double>& periods = plan.periods;
  const double* inv_periods = plan.inv_periods.data();
  const int nf = static_cast<int>(periods.size());
  // Levels with contrast, coarse to fine. Contrast counts relative to the
  // best period's: a dielectric's white level is mostly diffuse light.
  const double best_r = *std::max_element(r, r + nf);
  const double min_r = std::max(options.min_modulation * best_r,
                                levels.min_amplitude / (0.5 * levels.level));
  int order[kMaxPhasePeriods];
  int num = 0;
  for (int f : plan.coarse_to_fine)
    if (r[f] >= min_r) order[num++] = f;
  if (num == 0) return out;
  const int coarse = order[0];
  const double pc = periods[coarse];
  // A period of half the desktop or more modulates the diffuse light the
  // whole screen casts, and that light shifts its phase; a highlight alone
  // (any lobe much narrower than the period) keeps nearly full contrast.
  if (pc >= 0.5 * plan.extent && r[coarse] < options.min_coarse_contrast) {
    out.low_coarse_contrast = true;
    return out;
  }
  const int candidates =
      pc >= plan.extent ? 1 : static_cast<int>(std::ceil(plan.extent / pc)) + 1;
  // Agreement the chosen place needs, in periods. Among the tens of
  // candidates of a search the loose bound lets a wrong place agree by chance
  // (a footprint that sees two places offers one): there it is the pixel's
  // phase noise (noise_factor sigmas), at least search_disagreement. Rivals
  // are still every candidate within the loose bound.
  double tolerance[kMaxPhasePeriods];
  for (int u = 0; u < num; ++u) {
    const int f = order[u];
    if (candidates == 1) {
      tolerance[u] = options.max_disagreement;
    } else {
      const double phase_sigma =
          levels.amplitude_noise /
          (2 * M_PI * std::max(1e-9, r[f] * 0.5 * levels.level));
      tolerance[u] =
          std::clamp(options.noise_factor * phase_sigma,
                     options.search_disagreement, options.max_disagreement);
    }
  }
  consistent->clear();
  double best_cost = std::numeric_limits<double>::infinity(), best = kNaN;
  int best_fine = coarse;
  uint32_t best_mask = 0;
  bool best_tight = false;
  double unwrapped[kMaxPhasePeriods];
  for (int k = candidates == 1 ? 0 : -1; k < candidates; ++k) {
    double x = w[coarse] + k * pc;
    if (x < -0.5 || x > plan.extent + 0.5) continue;
    // Successive unwrapping; the running estimate weighs each level by its
    // precision (amplitude / period)^2. A faint level that disagrees is too
    // fine for this pixel's footprint or lobe: it and finer ones are left
    // out. A contrasty one that disagrees rules the candidate out.
    double sum_w = 0, sum_wx = 0;
    bool ok = true;
    int used = 0, fine = coarse;
    uint32_t mask = 0;
    for (int u = 0; u < num; ++u) {
      const int f = order[u];
      const double p = periods[f];
      const double xf = UnwrapNear(w[f], p, inv_periods[f], x);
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
      const double wf = UnwrapWeightOfReciprocal(r[f], inv_periods[f]);
      sum_w += wf;
      sum_wx += wf * xf;
      x = sum_wx / sum_w;
      fine = f;
    }
    if (!ok) continue;
    // In search mode a lone coarse level says nothing about which candidate.
    if (candidates > 1 && used < std::min(3, nf)) continue;
    double worst = 0, cost = 0;
    bool tight = true;
    for (int u = 0; u < used; ++u) {
      const int f = order[u];
      const double d = (unwrapped[u] - x) * inv_periods[f];
      cost += r[f] * r[f] * d * d;
      worst = std::max(worst, std::abs(d));
      tight = tight && std::abs(d) <= tolerance[u];
    }
    consistent->push_back({x, worst});
    if (cost < best_cost) {
      best_cost = cost;
      best = x;
      best_fine = fine;
      best_mask = mask;
      best_tight = tight;
    }
  }
  if (consistent->empty() || !best_tight || best < 0 || best >= plan.extent)
    return out;
  // Unique: no other place agrees nearly as well (twice the best's worst
  // disagreement, at least a third of the allowed one).
  double best_worst = 1;
  for (const auto& c : *consistent)
    if (std::abs(c.first - best) < 1)
      best_worst = std::min(best_worst, c.second);
  const double rival = std::max(2 * best_worst, options.max_disagreement / 3);
  for (const auto& c : *consistent)
    if (std::abs(c.first - best) >= 1 && c.second < rival) return out;
  out.position = best;
  out.modulation = r[best_fine];
  out.used = best_mask;
  // One lobe must explain every level's contrast (a Gaussian fades as r =
  // r_c exp(-sigma^2 fade)); a footprint that straddles two distant screen
  // positions (a crease, an edge) gives contrasts none does, and the
  // midpoint it decodes to is no normal. A mixture of lobes (lobe_mixtures)
  // may fade faster, down to the next finer period's contrast, where two or
  // more middle periods show it (with one, as under periods 16 apart, it
  // admits more wrong normals on path-traced plastic: docs/beyond.md).
  const double* fade = &plan.fade[static_cast<std::size_t>(coarse) * nf];
  if (num >= 2) {
    const int finest = order[num - 1];
    const double sigma2 =
        std::log(std::max(1.0, r[coarse] / r[finest])) / fade[finest];
    const bool mixtures = options.lobe_mixtures && candidates == 1 && num >= 4;
    for (int u = 1; u + 1 < num; ++u) {
      const int f = order[u];
      const double lobe = r[coarse] * std::exp(-sigma2 * fade[f]);
      const double below = mixtures ? r[order[u + 1]] - r[f] : lobe - r[f];
      if (std::max(r[f] - lobe, below) > options.lobe_tolerance * best_r)
        return AxisResult{};
    }
  }
  out.blur = LobeSigma(pc, r[coarse], periods[best_fine], r[best_fine]);
  return out;
}

namespace {

// The constants of DecodeAxisRow's kernel, in coarse-to-fine order.
struct RowPlan {
  float period[8], inv_period[8], fade[8];  // fade against the coarsest
  float extent, min_modulation, min_coarse_contrast, max_disagreement,
      lobe_tolerance;
  bool lobe_mixtures;
};

// DecodeAxis's single-candidate path for N periods with every branch a
// mask, so that the loop over pixels vectorises; inlined into one
// AVX2-cloned function per N below (clang takes no clones of templates).
template <int N>
[[gnu::always_inline]] inline void RowKernel(
    const RowPlan& q, const float* const* __restrict wrapped,
    const float* const* __restrict amplitude,
    const float* __restrict to_relative, float min_amplitude, int n,
    float* __restrict position, float* __restrict modulation,
    float* __restrict blur, uint8_t* __restrict ok) {
  const float* rows_w[N];
  const float* rows_a[N];
  for (int i = 0; i < N; ++i) {
    rows_w[i] = wrapped[i];
    rows_a[i] = amplitude[i];
  }
  for (int x = 0; x < n; ++x) {
    float r[N], w[N], xf[N];
    for (int i = 0; i < N; ++i) {
      r[i] = rows_a[i][x] * to_relative[x];
      w[i] = rows_w[i][x];
    }
    float best = r[0];
    for (int i = 1; i < N; ++i) best = std::max(best, r[i]);
    const float min_r =
        std::max(q.min_modulation * best, min_amplitude * to_relative[x]);
    // Every period has contrast (so the coarsest leads), and the coarsest
    // shows no diffuse light.
    int good = r[N - 1] > 0;  // & below, not &&: && would branch
    for (int i = 0; i < N; ++i) good &= r[i] >= min_r;
    good &= r[0] >= q.min_coarse_contrast;
    // Successive unwrapping weighted by precision; every level agrees.
    float est = w[0];
    good &= (est >= -0.5f) & (est <= q.extent + 0.5f);
    xf[0] = w[0];
    float sum_w = r[0] * r[0] * (q.inv_period[0] * q.inv_period[0]);
    float sum_wx = sum_w * est;
    for (int i = 1; i < N; ++i) {
      xf[i] = UnwrapBy(w[i], q.period[i], (est - w[i]) * q.inv_period[i]);
      good &= std::abs(xf[i] - est) <= q.max_disagreement * q.period[i];
      const float wt = r[i] * r[i] * (q.inv_period[i] * q.inv_period[i]);
      sum_w += wt;
      sum_wx += wt * xf[i];
      est = sum_wx / sum_w;
    }
    for (int i = 0; i < N; ++i)
      good &= std::abs((xf[i] - est) * q.inv_period[i]) <= q.max_disagreement;
    good &= (est >= 0) & (est < q.extent);
    float sigma;
    if constexpr (N >= 2) {
      // One Gaussian lobe (or a mixture: DecodeAxis) explains every level's
      // contrast.
      const float ratio = std::min(1e30f, std::max(1.f, r[0] / r[N - 1]));
      const float sigma2 = FastLog(ratio) / q.fade[N - 1];
      for (int i = 1; i + 1 < N; ++i) {
        const float lobe = r[0] * FastExp(-sigma2 * q.fade[i]);
        const float below =
            q.lobe_mixtures && N >= 4 ? r[i + 1] - r[i] : lobe - r[i];
        good &= std::max(r[i] - lobe, below) <= q.lobe_tolerance * best;
      }
      sigma = std::sqrt(sigma2);
    } else {
      sigma = q.period[0] * static_cast<float>(1 / (std::sqrt(2.0) * M_PI)) *
              std::sqrt(-FastLog(std::min(1.f, std::max(1e-9f, r[0]))));
    }
    position[x] = est;
    modulation[x] = r[N - 1];
    blur[x] = sigma;
    ok[x] = static_cast<uint8_t>(good);
  }
}

#define MESOSCAN_ROW_KERNEL(N)                                         \
  __attribute__((target_clones("avx2", "default"))) void RowKernel##N( \
      const RowPlan& q, const float* const* wrapped,                   \
      const float* const* amplitude, const float* to_relative,         \
      float min_amplitude, int n, float* position, float* modulation,  \
      float* blur, uint8_t* ok) {                                      \
    RowKernel<N>(q, wrapped, amplitude, to_relative, min_amplitude, n, \
                 position, modulation, blur, ok);                      \
  }
MESOSCAN_ROW_KERNEL(1)
MESOSCAN_ROW_KERNEL(2)
MESOSCAN_ROW_KERNEL(3)
MESOSCAN_ROW_KERNEL(4)
MESOSCAN_ROW_KERNEL(5)
MESOSCAN_ROW_KERNEL(6)
MESOSCAN_ROW_KERNEL(7)
MESOSCAN_ROW_KERNEL(8)
#undef MESOSCAN_ROW_KERNEL

}  // namespace

void DecodeAxisRow(const AxisPlan& plan, const float* const* wrapped,
                   const float* const* amplitude, const float* to_relative,
                   float min_amplitude, const PhaseDecodeOptions& options,
                   int n, float* position, float* modulation, float* blur,
                   uint8_t* ok) {
  MESO_CHECK(plan.RowDecodable());
  const int nf = static_cast<int>(plan.periods.size());
  const int coarse = plan.coarse_to_fine[0];
  RowPlan q;
  const float* w[8];
  const float* a[8];
  for (int u = 0; u < nf; ++u) {
    const int f = plan.coarse_to_fine[u];
    q.period[u] = static_cast<float>(plan.periods[f]);
    q.inv_period[u] = static_cast<float>(plan.inv_periods[f]);
    q.fade[u] = static_cast<float>(plan.fade[coarse * nf + f]);
    w[u] = wrapped[f];
    a[u] = amplitude[f];
  }
  q.extent = static_cast<float>(plan.extent);
  q.min_modulation = static_cast<float>(options.min_modulation);
  q.min_coarse_contrast = static_cast<float>(options.min_coarse_contrast);
  q.max_disagreement = static_cast<float>(options.max_disagreement);
  q.lobe_tolerance = static_cast<float>(options.lobe_tolerance);
  q.lobe_mixtures = options.lobe_mixtures;
  switch (nf) {
#define MESOSCAN_ROW_CASE(N)                                              \
  case N:                                                                 \
    return RowKernel##N(q, w, a, to_relative, min_amplitude, n, position, \
                        modulation, blur, ok);
    MESOSCAN_ROW_CASE(1)
    MESOSCAN_ROW_CASE(2)
    MESOSCAN_ROW_CASE(3)
    MESOSCAN_ROW_CASE(4)
    MESOSCAN_ROW_CASE(5)
    MESOSCAN_ROW_CASE(6)
    MESOSCAN_ROW_CASE(7)
    MESOSCAN_ROW_CASE(8)
#undef MESOSCAN_ROW_CASE
  }
}

}  // namespace mesoscan
