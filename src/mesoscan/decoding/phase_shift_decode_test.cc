#include "mesoscan/decoding/phase_shift_decode.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "mesoscan/geometry/default_setups.h"
#include "mesoscan/illumination/phase_shift.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan {
namespace {

// Images of pixels that each see one desktop point (x, y) with a Gaussian
// lobe of `sigma` pixels (contrast exp(-2 pi^2 sigma^2 / P^2)) plus noise.
struct Scene {
  std::vector<Plane<uint16_t>> images;
  Plane<uint16_t> black, white;
  std::vector<double> x, y;
};

Scene MakeScene(const Model& m, const mesoscan::Setup& setup, int w, int h,
                double sigma, double noise, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(0, setup.DesktopWidth()),
      uy(0, setup.DesktopHeight());
  std::normal_distribution<double> n(0, noise);
  Scene s;
  for (int i = 0; i < w * h; ++i) {
    s.x.push_back(ux(rng));
    s.y.push_back(uy(rng));
  }
  const double level = 0.8, base = 0.05;  // white - black, black
  auto put = [&](double v) {
    return static_cast<uint16_t>(
        std::lround(65535 * std::clamp(v + n(rng), 0.0, 1.0)));
  };
  for (int p = 0; p < m.num_patterns(); ++p) {
    const PhasePattern pp = PhasePatternOf(m, p);
    const double period = m.phase.periods[pp.period];
    const double fade =
        std::exp(-2 * M_PI * M_PI * sigma * sigma / (period * period));
    Plane<uint16_t> image(w, h);
    for (int i = 0; i < w * h; ++i) {
      const double u = pp.axis == 0 ? s.x[i] : s.y[i];
      const double c =
          std::cos(2 * M_PI * (u / period - double(pp.step) / m.phase.steps));
      image.data()[i] = put(base + level * (0.5 + 0.5 * fade * c));
    }
    s.images.push_back(std::move(image));
  }
  s.black = Plane<uint16_t>(w, h);
  s.white = Plane<uint16_t>(w, h);
  for (int i = 0; i < w * h; ++i) {
    s.black.data()[i] = put(base);
    s.white.data()[i] = put(base + level);
  }
  return s;
}

PhaseMap DecodeScene(const Model& m, const mesoscan::Setup& setup,
                     const Scene& s) {
  return DecodePhaseShift(m, setup, ViewsOf(s.images), s.black.View(),
                          s.white.View(), PhaseDecodeOptions());
}

mesoscan::Setup SmallDesktop() {
  TwoScreenOptions o;
  o.screen_width_px = 1024;
  o.screen_height_px = 600;
  return MakeTwoScreenSetup(o);
}

// Share of pixels decoded and their worst error (pixels), counted where the
// true position is farther than `margin` from every screen edge.
void Measure(const Scene& s, const PhaseMap& map, const mesoscan::Setup& setup,
             double margin, double* coverage, double* worst, double* mean) {
  long counted = 0, decoded = 0;
  double sum = 0;
  *worst = 0;
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    double sx = 0;
    const int screen = ScreenAtDesktopX(setup, s.x[i], &sx);
    if (screen < 0 || sx < margin || sx > 1024 - margin || s.y[i] < margin ||
        s.y[i] > 600 - margin)
      continue;
    ++counted;
    const float x = map.x.data()[i], y = map.y.data()[i];
    if (!std::isfinite(x)) continue;
    ++decoded;
    const double e = std::hypot(x - s.x[i], y - s.y[i]);
    *worst = std::max(*worst, e);
    sum += e;
  }
  *coverage = counted ? double(decoded) / counted : 0;
  *mean = decoded ? sum / decoded : 1e9;
}

TEST(PhaseShiftDecodeTest, HierarchicalPeriodsGiveSubPixelPositions) {
  const mesoscan::Setup setup = SmallDesktop();
  const Model m = CreatePhaseShiftModel({2048, 256, 32}, 4);
  // Noise 0.2 % of full scale on an amplitude of 0.4: phase noise ~0.005
  // rad, i.e. 0.03 px at the 32 px period; 0.1 px leaves room for the tails.
  const Scene s = MakeScene(m, setup, 60, 50, 0.0, 0.002, 7);
  const PhaseMap map = DecodeScene(m, setup, s);
  double coverage, worst, mean;
  Measure(s, map, setup, 1.0, &coverage, &worst, &mean);
  EXPECT_GT(coverage, 0.99);
  EXPECT_LT(mean, 0.05);
  EXPECT_LT(worst, 0.2);
}

// Pixels outside the mask (whole rows, and single pixels within rows) get
// no position, no white level and are not counted as lit; the others decode
// exactly as without a mask.
TEST(PhaseShiftDecodeTest, TheMaskLeavesItsPixelsUndecoded) {
  const mesoscan::Setup setup = SmallDesktop();
  const Model m = CreatePhaseShiftModel({2048, 256, 32}, 4);
  const int w = 40, h = 30;
  const Scene s = MakeScene(m, setup, w, h, 0.0, 0.002, 11);
  Plane<uint8_t> mask(w, h, 255);
  std::mt19937 rng(3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (y < 4 || y == 17 || rng() % 5 == 0) mask(x, y) = 0;
  const PhaseMap all = DecodeScene(m, setup, s);
  const PhaseMap masked =
      DecodePhaseShift(m, setup, ViewsOf(s.images), s.black.View(),
                       s.white.View(), PhaseDecodeOptions(), mask.View());
  long inside = 0, decoded = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!mask(x, y)) {
        EXPECT_FALSE(std::isfinite(masked.x(x, y))) << x << "," << y;
        EXPECT_FALSE(std::isfinite(masked.blur(x, y)));
        EXPECT_EQ(masked.modulation(x, y), 0.f);
        EXPECT_EQ(masked.white(x, y), 0.f);
        EXPECT_EQ(masked.used(x, y), 0u);
        continue;
      }
      ++inside;
      EXPECT_EQ(masked.white(x, y), all.white(x, y));
      if (!std::isfinite(all.x(x, y))) continue;
      ++decoded;
      EXPECT_EQ(masked.x(x, y), all.x(x, y));
      EXPECT_EQ(masked.y(x, y), all.y(x, y));
      EXPECT_EQ(masked.used(x, y), all.used(x, y));
    }
  EXPECT_EQ(masked.lit, inside);  // every pixel here is lit
  EXPECT_GT(decoded, inside * 9 / 10);
}

TEST(PhaseShiftDecodeTest, MicroPeriodsAloneAreSearched) {
  // No period covers the 2048 px desktop: the candidate search over the
  // coarsest (61 px) finds the one position every period agrees with.
  const mesoscan::Setup setup = SmallDesktop();
  const Model m = CreatePhaseShiftModel({61, 53, 47, 43}, 4);
  const Scene s = MakeScene(m, setup, 60, 50, 0.0, 0.001, 11);
  const PhaseMap map = DecodeScene(m, setup, s);
  double coverage, worst, mean;
  Measure(s, map, setup, 1.0, &coverage, &worst, &mean);
  EXPECT_GT(coverage, 0.95);
  EXPECT_LT(worst, 0.5);
}

TEST(PhaseShiftDecodeTest, GlossyLobeWidthIsMeasuredAndCutLobesRejected) {
  const mesoscan::Setup setup = SmallDesktop();
  const Model m = CreatePhaseShiftModel({2048, 256, 64}, 4);
  const double sigma = 12;  // contrast 0.99, 0.69 and 0.0 at P = 64: unused
  Scene s = MakeScene(m, setup, 60, 50, sigma, 0.001, 3);
  // Lobes within one sigma of a screen edge lose part of their light to it:
  // 20 % (the edge test's business) or 50 % (dim for any pixel).
  auto edge_distance = [&](std::size_t i) {
    double sx = 0;
    ScreenAtDesktopX(setup, s.x[i], &sx);
    return std::min({sx, 1024 - sx, s.y[i], 600 - s.y[i]});
  };
  std::vector<double> kept_share(s.x.size(), 1.0);
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (edge_distance(i) > sigma) continue;
    kept_share[i] = i % 2 ? 0.8 : 0.5;
    auto cut = [&](Plane<uint16_t>* image) {
      const double b = s.black.data()[i];
      image->data()[i] = static_cast<uint16_t>(
          std::lround(b + kept_share[i] * (image->data()[i] - b)));
    };
    for (auto& image : s.images) cut(&image);
    cut(&s.white);
  }
  const PhaseMap map = DecodeScene(m, setup, s);
  double coverage, worst, mean;
  Measure(s, map, setup, 0.5 + sigma + 2, &coverage, &worst, &mean);
  EXPECT_GT(coverage, 0.98);
  EXPECT_LT(worst, 0.5);
  long cut = 0, near_uncut = 0, near_uncut_kept = 0;
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    const bool decoded = std::isfinite(map.x.data()[i]);
    if (kept_share[i] < 1) {
      ++cut;
      EXPECT_FALSE(decoded) << "a lobe cut to " << kept_share[i];
    } else if (edge_distance(i) < 2 * sigma && edge_distance(i) > 1) {
      // Within the edge margin but whole: the white level clears it.
      ++near_uncut;
      near_uncut_kept += decoded;
    }
    if (decoded) {
      EXPECT_NEAR(map.blur.data()[i], sigma, 0.1 * sigma);
    }
  }
  EXPECT_GT(cut, 50);
  EXPECT_GT(near_uncut, 50);
  EXPECT_GT(near_uncut_kept, 0.9 * near_uncut);
}

TEST(PhaseShiftDecodeTest, LobeSigmaInvertsTheGaussianFade) {
  // Seeded random lobes and period pairs: the contrasts a Gaussian lobe
  // gives back its sigma, from two periods or from the coarse one alone.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> sigma_of(1, 300), period_of(64, 4096);
  auto contrast = [](double sigma, double p) {
    return std::exp(-2 * M_PI * M_PI * sigma * sigma / (p * p));
  };
  for (int k = 0; k < 100; ++k) {
    const double sigma = sigma_of(rng);
    const double coarse = period_of(rng) + 4096, fine = period_of(rng);
    if (contrast(sigma, fine) < 1e-6) continue;
    EXPECT_NEAR(
        LobeSigma(coarse, contrast(sigma, coarse), fine, contrast(sigma, fine)),
        sigma, 1e-6 * sigma);
    EXPECT_NEAR(LobeSigma(coarse, contrast(sigma, coarse), coarse,
                          contrast(sigma, coarse)),
                sigma, 1e-6 * sigma);
  }
  EXPECT_EQ(LobeSigma(4096, 1.01, 4096, 1.01), 0);  // noise above full swing
}

TEST(PhaseShiftDecodeTest, ALobeOnlyTheCoarsestPeriodResolvesHasAWidth) {
  // sigma 150 px: contrast 0.90 at 2048 px, ~1e-3 at 256 (unused). The
  // coarse contrast alone gives the width (Phong n ~ 20-50 at 250 mm).
  const mesoscan::Setup setup = SmallDesktop();
  const Model m = CreatePhaseShiftModel({2048, 256, 64}, 4);
  const double sigma = 150;
  const Scene s = MakeScene(m, setup, 60, 50, sigma, 0.001, 5);
  const PhaseMap map = DecodeScene(m, setup, s);
  long decoded = 0;
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (!std::isfinite(map.x.data()[i])) continue;
    ++decoded;
    EXPECT_NEAR(map.blur.data()[i], sigma, 0.1 * sigma);
    EXPECT_EQ(map.used.data()[i], 1u | 1u << 16);  // the 2048 px period
  }
  EXPECT_GT(decoded, 0.3 * s.x.size());
}

TEST(PhaseShiftDecodeTest, WashedOutPeriodsDecodeNothing) {
  // A lobe far wider than every period leaves the images flat: their
  // amplitudes are noise, and among ~40 candidate positions of the micro
  // periods some would agree by chance. The noise estimated from the fits
  // (3 and 4 steps) keeps every one of them out.
  const mesoscan::Setup setup = SmallDesktop();
  for (int steps : {3, 4}) {
    const Model m = CreatePhaseShiftModel({61, 53, 47, 43}, steps);
    const Scene s = MakeScene(m, setup, 80, 60, 300, 0.004, 13);
    const PhaseMap map = DecodeScene(m, setup, s);
    long decoded = 0;
    for (std::size_t i = 0; i < s.x.size(); ++i)
      decoded += std::isfinite(map.x.data()[i]);
    EXPECT_EQ(decoded, 0) << steps << " steps";
    PhaseDecodeOptions no_noise_test;
    no_noise_test.noise_factor = 0;
    const PhaseMap loose =
        DecodePhaseShift(m, setup, ViewsOf(s.images), s.black.View(),
                         s.white.View(), no_noise_test);
    long chance = 0;
    for (std::size_t i = 0; i < s.x.size(); ++i)
      chance += std::isfinite(loose.x.data()[i]);
    EXPECT_GT(chance, 0) << steps << " steps";
  }
}

TEST(PhaseShiftDecodeTest, MicroPeriodsDoNotDecodeTwoPlacesToAThird) {
  // Footprints that see two places (60 % and 40 % of their light): each
  // period's phase lies between the two, differently for each period. Among
  // the ~50 candidates of the search a loose agreement bound finds a third
  // place that fits; the bound from the phase noise leaves such pixels out.
  const mesoscan::Setup setup = SmallDesktop();
  const Model m = CreatePhaseShiftModel({61, 53, 47, 43}, 3);
  Scene a = MakeScene(m, setup, 80, 60, 0.0, 0.001, 19);
  const Scene b = MakeScene(m, setup, 80, 60, 0.0, 0.001, 23);
  for (std::size_t p = 0; p < a.images.size(); ++p)
    for (std::size_t i = 0; i < a.x.size(); ++i)
      a.images[p].data()[i] = static_cast<uint16_t>(std::lround(
          0.6 * a.images[p].data()[i] + 0.4 * b.images[p].data()[i]));
  auto third_places = [&](const PhaseMap& map) {
    long n = 0;
    for (std::size_t i = 0; i < a.x.size(); ++i) {
      const double x = map.x.data()[i], y = map.y.data()[i];
      n += std::isfinite(x) && std::hypot(x - a.x[i], y - a.y[i]) > 5 &&
           std::hypot(x - b.x[i], y - b.y[i]) > 5;
    }
    return n;
  };
  const long tight = third_places(DecodeScene(m, setup, a));
  PhaseDecodeOptions loose;
  loose.search_disagreement = loose.max_disagreement;
  const long chance = third_places(DecodePhaseShift(
      m, setup, ViewsOf(a.images), a.black.View(), a.white.View(), loose));
  EXPECT_LT(tight, 0.01 * a.x.size());
  EXPECT_GT(chance, 3 * std::max(1L, tight));  // 9 against 71 here
}

TEST(PhaseShiftDecodeTest, DarkPixelsAndDisagreeingPeriodsGetNoPosition) {
  const mesoscan::Setup setup = SmallDesktop();
  const Model m = CreatePhaseShiftModel({2048, 256, 32}, 4);
  Scene s = MakeScene(m, setup, 20, 10, 0.0, 0.0, 5);
  // Pixel 0: dark (white = black). Pixel 1: the 256 px period says a place
  // 100 px from what the others say (two surfaces in one footprint), with
  // full contrast.
  s.white.data()[0] = s.black.data()[0];
  const double moved = s.x[1] + 100;
  for (int k = 0; k < 4; ++k) {
    const int p = PhasePatternIndex(m, 0, 1, k);
    const double c = std::cos(2 * M_PI * (moved / 256 - k / 4.0));
    s.images[p].data()[1] = static_cast<uint16_t>(
        std::lround(65535 * (0.05 + 0.8 * (0.5 + 0.5 * c))));
  }
  // Pixel 3: the same with less contrast at 256 px (0.4 of the best: it may
  // be left out), and none at 32 px: the 2048 px period alone must not
  // place it.
  const double moved3 = s.x[3] + 100;
  for (int k = 0; k < 4; ++k) {
    const double c = std::cos(2 * M_PI * (moved3 / 256 - k / 4.0));
    s.images[PhasePatternIndex(m, 0, 1, k)].data()[3] = static_cast<uint16_t>(
        std::lround(65535 * (0.05 + 0.8 * (0.5 + 0.2 * c))));
    s.images[PhasePatternIndex(m, 0, 2, k)].data()[3] =
        static_cast<uint16_t>(std::lround(65535 * (0.05 + 0.4)));
  }
  const PhaseMap map = DecodeScene(m, setup, s);
  EXPECT_FALSE(std::isfinite(map.x.data()[0]));
  EXPECT_FALSE(std::isfinite(map.x.data()[1]));
  EXPECT_TRUE(std::isfinite(map.x.data()[2]) ||
              std::min(s.x[2], 2048 - s.x[2]) < 2);
  EXPECT_FALSE(std::isfinite(map.x.data()[3]));
}

// The white-share test against a noisy camera: each pixel's white level
// scatters by 3 % and one pixel in 50 is 50 % brighter (a noise tail of a
// highlight whose diffuse light was subtracted), one in 10 is at 40 % (a
// footprint mostly off the screens). Against each block's brightest white
// the outliers reject most honest pixels; against its upper quartile only
// the dim ones go.
TEST(PhaseShiftDecodeTest, TheWhiteShareTestStandsOnAQuantileNotTheBrightest) {
  const mesoscan::Setup setup = SmallDesktop();
  const Model m = CreatePhaseShiftModel({2048, 256, 32}, 4);
  const int w = 96, h = 64;  // blocks of 8 x 8 pixels
  Scene s = MakeScene(m, setup, w, h, 0.0, 0.0, 13);
  std::mt19937 rng(21);
  std::normal_distribution<double> scatter(1, 0.03);
  std::uniform_int_distribution<int> kind(0, 99);
  std::vector<int> kinds(w * h);  // 0 honest, 1 bright, 2 dim
  for (int i = 0; i < w * h; ++i) {
    const int k = kind(rng);
    kinds[i] = k < 2 ? 1 : k < 12 ? 2 : 0;
    const double f = kinds[i] == 1 ? 1.5 : kinds[i] == 2 ? 0.4 : scatter(rng);
    const double b = s.black.data()[i];
    auto scale = [&](uint16_t* v) {
      *v = static_cast<uint16_t>(std::lround(b + 0.6 * f * (*v - b)));
    };
    scale(&s.white.data()[i]);
    for (auto& image : s.images) scale(&image.data()[i]);
  }
  auto decoded_share = [&](double quantile, int which) {
    PhaseDecodeOptions o;
    o.white_reference_quantile = quantile;
    const PhaseMap map = DecodePhaseShift(m, setup, ViewsOf(s.images),
                                          s.black.View(), s.white.View(), o);
    long n = 0, decoded = 0;
    for (int i = 0; i < w * h; ++i) {
      double sx = 0;
      if (kinds[i] != which || ScreenAtDesktopX(setup, s.x[i], &sx) < 0 ||
          sx < 4 || sx > 1020 || s.y[i] < 4 || s.y[i] > 596)
        continue;  // away from the screens' edges (their own test)
      ++n;
      decoded += std::isfinite(map.x.data()[i]);
    }
    return double(decoded) / n;
  };
  EXPECT_GT(decoded_share(0.75, 0), 0.99);
  EXPECT_EQ(decoded_share(0.75, 2), 0);
  EXPECT_LT(decoded_share(1.0, 0), 0.2);  // 0.7 x 1.5 = 1.05 of honest
  EXPECT_EQ(decoded_share(1.0, 2), 0);
}

TEST(PhaseShiftDecodeTest, BadOptionsAreInputErrors) {
  PhaseDecodeOptions o;
  o.max_disagreement = 0.6;
  EXPECT_THROW(o.Check(), InputError);
  o = PhaseDecodeOptions();
  o.trusted_modulation = 0.05;  // below min_modulation
  EXPECT_THROW(o.Check(), InputError);
  o = PhaseDecodeOptions();
  o.noise_factor = -1;
  EXPECT_THROW(o.Check(), InputError);
  o = PhaseDecodeOptions();
  o.min_white_share = 1.5;
  EXPECT_THROW(o.Check(), InputError);
  o = PhaseDecodeOptions();
  o.white_reference_quantile = 0.3;  // a median or lower is no brightest
  EXPECT_THROW(o.Check(), InputError);
  o.white_reference_quantile = 1.01;
  EXPECT_THROW(o.Check(), InputError);
  o = PhaseDecodeOptions();
  o.edge_window = 0;
  EXPECT_THROW(o.Check(), InputError);
  o = PhaseDecodeOptions();
  o.search_disagreement = 0.2;  // above max_disagreement
  EXPECT_THROW(o.Check(), InputError);
}

TEST(PhaseDecodeTest, ResultsDoNotDependOnTheThreadCount) {
  // Rows decode independently: one thread and four give the same bits, on
  // a scene of micro periods (a candidate search, whose tolerances follow
  // each pixel's level) with lobes and noise.
  const mesoscan::Setup setup = SmallDesktop();
  const Model m = CreatePhaseShiftModel({97, 89, 83, 79}, 3);
  Scene s = MakeScene(m, setup, 200, 150, 1.0, 0.01, 11);
  // Each pixel its own gain, so that pixels' levels differ widely.
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> gain(0.2, 1.0);
  for (std::size_t i = 0; i < s.white.size(); ++i) {
    const double g = gain(rng), b = s.black.data()[i];
    auto scaled = [&](uint16_t v) {
      return static_cast<uint16_t>(std::lround(b + g * (v - b)));
    };
    for (auto& image : s.images) image.data()[i] = scaled(image.data()[i]);
    s.white.data()[i] = scaled(s.white.data()[i]);
  }
  SetNumThreads(1);
  const PhaseMap one = DecodeScene(m, setup, s);
  SetNumThreads(4);
  const PhaseMap four = DecodeScene(m, setup, s);
  SetNumThreads(0);
  long decoded = 0;
  for (std::size_t i = 0; i < one.x.size(); ++i) {
    decoded += std::isfinite(one.x.data()[i]);
    // NaN == NaN is false: compare the bits.
    EXPECT_EQ(std::memcmp(&one.x.data()[i], &four.x.data()[i], 4), 0) << i;
    EXPECT_EQ(std::memcmp(&one.y.data()[i], &four.y.data()[i], 4), 0) << i;
    EXPECT_EQ(one.modulation.data()[i], four.modulation.data()[i]) << i;
    EXPECT_EQ(one.used.data()[i], four.used.data()[i]) << i;
  }
  EXPECT_GT(decoded, 0.3 * one.x.size());  // dim pixels and edges aside
}

}  // namespace
}  // namespace mesoscan
