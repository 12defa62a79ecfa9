#include "mesoscan/decoding/phase_axis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace mesoscan {
namespace {

// A row of pixels for one axis: most see one place through a Gaussian lobe
// (contrast c exp(-2 pi^2 sigma^2 / P^2), phase noise), some through a
// mixture of a narrow and a wide lobe, some see two places (wrapped
// positions of one, contrasts of another), some are faint or random.
// Amplitudes are given in units where to_relative = 2 / level.
struct Row {
  std::vector<std::vector<float>> wrapped, amplitude;
  std::vector<float> to_relative;
  int n = 0;
};

Row MakeRow(const AxisPlan& plan, int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> place(0, plan.extent), unit(0, 1);
  std::normal_distribution<double> noise(0, 1);
  const int nf = static_cast<int>(plan.periods.size());
  Row row;
  row.n = n;
  row.wrapped.assign(nf, std::vector<float>(n));
  row.amplitude.assign(nf, std::vector<float>(n));
  row.to_relative.resize(n);
  for (int x = 0; x < n; ++x) {
    const double level = 0.1 + 0.9 * unit(rng);
    row.to_relative[x] = static_cast<float>(2 / level);
    const double u = place(rng), sigma = 4 * unit(rng) * unit(rng);
    const double contrast = 0.7 + 0.3 * unit(rng);
    const double kind = unit(rng);
    const double other = place(rng);
    for (int f = 0; f < nf; ++f) {
      const double p = plan.periods[f];
      double r =
          contrast * std::exp(-2 * M_PI * M_PI * sigma * sigma / (p * p));
      if (kind >= 0.03 && kind < 0.13)  // a quarter narrow, the rest wide
        r = contrast *
            (0.25 + 0.75 * std::exp(-2 * M_PI * M_PI * 70 * 70 / (p * p)));
      double at = u + 0.002 * p * noise(rng);
      if (kind > 0.9) at = other;      // a second place
      if (kind > 0.95) r = unit(rng);  // random contrasts
      if (kind < 0.03) r *= 0.01;      // faint
      double wrapped = std::fmod(at, p);
      if (wrapped < 0) wrapped += p;
      row.wrapped[f][x] = static_cast<float>(wrapped);
      row.amplitude[f][x] = static_cast<float>(r * 0.5 * level);
    }
  }
  return row;
}

// The row kernel agrees with the scalar decoder wherever it settles a
// pixel (position to float precision over a 2560-pixel desktop), settles
// almost every pixel with one clean lobe, and leaves the rest to it.
void ExpectRowMatchesScalar(const std::vector<double>& periods, uint64_t seed,
                            bool lobe_mixtures = false) {
  PhaseAxisOnDesktop axis;
  axis.periods = periods;
  axis.extent = 2560;
  const AxisPlan plan(axis);
  ASSERT_TRUE(plan.RowDecodable());
  PhaseDecodeOptions options;
  options.min_coarse_contrast = 0.8;  // what a capture's reference makes it
  options.lobe_mixtures = lobe_mixtures;
  const int n = 20000;
  const Row row = MakeRow(plan, n, seed);
  const int nf = static_cast<int>(periods.size());
  const double coarsest = periods[plan.coarse_to_fine[0]];
  const double finest = periods[plan.coarse_to_fine[nf - 1]];
  const double fade = nf > 1 ? GaussianFade(coarsest, finest)
                             : 2 * M_PI * M_PI / (coarsest * coarsest);
  std::vector<const float*> w(nf), a(nf);
  for (int f = 0; f < nf; ++f) {
    w[f] = row.wrapped[f].data();
    a[f] = row.amplitude[f].data();
  }
  const float min_amplitude = 0.002f;
  std::vector<float> position(n), modulation(n), blur(n);
  std::vector<uint8_t> ok(n);
  DecodeAxisRow(plan, w.data(), a.data(), row.to_relative.data(), min_amplitude,
                options, n, position.data(), modulation.data(), blur.data(),
                ok.data());
  PixelLevels levels;
  levels.min_amplitude = min_amplitude;
  std::vector<std::pair<double, double>> scratch;
  int settled = 0, scalar_decoded = 0, settled_of_decoded = 0;
  double worst_position = 0, worst_blur = 0;
  for (int x = 0; x < n; ++x) {
    std::vector<double> wd(nf), rd(nf);
    for (int f = 0; f < nf; ++f) {
      wd[f] = row.wrapped[f][x];
      rd[f] = double(row.amplitude[f][x]) * row.to_relative[x];
    }
    levels.level = 2 / double(row.to_relative[x]);
    const AxisResult s =
        DecodeAxis(plan, wd.data(), rd.data(), levels, options, &scratch);
    const bool decoded = std::isfinite(s.position);
    scalar_decoded += decoded;
    if (!ok[x]) continue;
    ++settled;
    ASSERT_TRUE(decoded) << "pixel " << x << " settled by the row kernel only";
    settled_of_decoded += decoded;
    worst_position =
        std::max(worst_position, std::abs(position[x] - s.position));
    // The lobe's sigma^2 is log(contrast ratio) / fade: a float ratio's
    // rounding (1e-7) over the fade, plus a relative 1e-5.
    const double sigma2 = s.blur * s.blur;
    worst_blur =
        std::max(worst_blur, std::abs(double(blur[x]) * blur[x] - sigma2) /
                                 (4e-7 / fade + 1e-5 * sigma2));
    EXPECT_NEAR(modulation[x], s.modulation, 1e-5);
    EXPECT_EQ(s.used, (uint32_t{1} << nf) - 1);
  }
  EXPECT_LT(worst_position, 2e-3);  // float ulp at 2560 is 2.4e-4
  EXPECT_LT(worst_blur, 1);         // in units of the tolerance
  // The clean lobes clear of the coarse-contrast test (over half of the
  // pixels) are nearly all the kernel's.
  EXPECT_GT(settled, 0.5 * n);
  EXPECT_GT(settled_of_decoded, 0.95 * scalar_decoded);
}

TEST(PhaseAxisTest, RowKernelAgreesWithTheScalarDecoder) {
  ExpectRowMatchesScalar({2560 / 0.9, 2560 / 3.9, 2560 / 15.9, 2560 / 63.9}, 1);
  ExpectRowMatchesScalar({256, 4096, 32}, 2);  // not in order
  ExpectRowMatchesScalar({3000, 1000}, 3);
  ExpectRowMatchesScalar({4096, 1024, 256, 64}, 5, true);
  ExpectRowMatchesScalar({4096, 256, 32}, 6, true);
}

// One pixel of a 2560-px axis at 1234.5, every period's wrapped position exact,
// with contrasts `r` (model order): its decoded position, NaN if rejected.
double DecodeOne(const std::vector<double>& periods,
                 const std::vector<double>& r, bool lobe_mixtures) {
  PhaseAxisOnDesktop axis;
  axis.periods = periods;
  axis.extent = 2560;
  const AxisPlan plan(axis);
  const double u = 1234.5;
  std::vector<double> w;
  for (double p : periods) w.push_back(std::fmod(u, p));
  PhaseDecodeOptions options;
  options.lobe_mixtures = lobe_mixtures;
  PixelLevels levels;
  levels.level = 0.5;
  std::vector<std::pair<double, double>> scratch;
  return DecodeAxis(plan, w.data(), r.data(), levels, options, &scratch)
      .position;
}

// A footprint whose highlight is a quarter narrow lobe and three quarters a
// wide one (sigma 70 px: a curved facet) fades faster under the middle
// periods than one Gaussian through the coarsest and finest: rejected as
// one lobe, decoded where mixtures are allowed. A finer period more
// contrasty than a coarser one (two places) is rejected either way, and so
// is the mixture under periods 16 apart (one middle period).
TEST(PhaseAxisTest, AMixtureOfLobesDecodesWhereAllowed) {
  const std::vector<double> apart4 = {4096, 1024, 256, 64};
  std::vector<double> mixture;
  for (double p : apart4)
    mixture.push_back(0.25 +
                      0.75 * std::exp(-2 * M_PI * M_PI * 70 * 70 / (p * p)));
  EXPECT_TRUE(std::isnan(DecodeOne(apart4, mixture, false)));
  EXPECT_NEAR(DecodeOne(apart4, mixture, true), 1234.5, 1e-6);
  const std::vector<double> two_places = {1, 0.5, 0.95, 0.9};
  EXPECT_TRUE(std::isnan(DecodeOne(apart4, two_places, false)));
  EXPECT_TRUE(std::isnan(DecodeOne(apart4, two_places, true)));
  EXPECT_TRUE(std::isnan(DecodeOne({4096, 256, 32}, {1, 0.3, 0.25}, true)));
  // A clean Gaussian lobe either way.
  std::vector<double> lobe;
  for (double p : apart4)
    lobe.push_back(std::exp(-2 * M_PI * M_PI * 10 * 10 / (p * p)));
  EXPECT_NEAR(DecodeOne(apart4, lobe, false), 1234.5, 1e-6);
  EXPECT_NEAR(DecodeOne(apart4, lobe, true), 1234.5, 1e-6);
}

TEST(PhaseAxisTest, OneScreenWidePeriodAloneIsRowDecoded) {
  ExpectRowMatchesScalar({4096}, 4);
}

TEST(PhaseAxisTest, OnlyAPlanWhoseCoarsestSpansTheDesktopIsRowDecodable) {
  PhaseAxisOnDesktop axis;
  axis.extent = 2560;
  axis.periods = {523, 457, 389};  // a search over candidates
  EXPECT_FALSE(AxisPlan(axis).RowDecodable());
  axis.periods = {4096, 256, 256};  // two equal periods
  EXPECT_FALSE(AxisPlan(axis).RowDecodable());
  axis.periods = {32, 4096, 256};  // any order
  EXPECT_TRUE(AxisPlan(axis).RowDecodable());
}

}  // namespace
}  // namespace mesoscan
