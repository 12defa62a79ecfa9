#include "mesoscan/recovery/error_estimate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "mesoscan/util/error.h"

namespace mesoscan {
namespace {

constexpr double kRad = M_PI / 180;

// A smooth field of normals: tilts (degrees) quadratic in the pixel, as a
// gently curved sample gives.
Eigen::Vector3d TrueTilt(int x, int y) {
  return Eigen::Vector3d(0.002 * (x - 40) * (x - 40) / 10 + 0.05 * y,
                         -0.03 * x + 0.001 * y * y, 0);
}
Eigen::Vector3f NormalOfTilt(const Eigen::Vector3d& deg) {
  return Eigen::Vector3d(std::tan(deg.x() * kRad), std::tan(deg.y() * kRad), -1)
      .normalized()
      .cast<float>();
}
double AngleDeg(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) / kRad;
}

// The stated share within 1 degree against the observed share, over the
// pixels stated at least `at_least`.
struct Calibration {
  long pixels = 0;
  double stated = 0, observed = 0;
};
Calibration Check(const ErrorEstimate& e, const NormalMap& rec,
                  const NormalMap& truth, double at_least) {
  Calibration c;
  for (std::size_t i = 0; i < rec.size(); ++i) {
    if (!HasNormal(rec.data()[i]) || e.within.data()[i] < at_least) continue;
    ++c.pixels;
    c.stated += e.within.data()[i];
    c.observed += AngleDeg(rec.data()[i], truth.data()[i]) <= 1.0;
  }
  if (c.pixels) c.stated /= c.pixels, c.observed /= c.pixels;
  return c;
}

TEST(ErrorEstimateTest, RiceWithinMatchesItsClosedFormsAndSampling) {
  // Centred: a Rayleigh law, 1 - exp(-r^2 / 2 s^2).
  for (double s : {0.2, 0.5, 1.0, 3.0})
    EXPECT_NEAR(RiceWithin(0, s, 1), 1 - std::exp(-0.5 / (s * s)), 2e-3) << s;
  // Far off centre: about normal in the radius.
  EXPECT_NEAR(RiceWithin(30, 1, 31), 0.5 * std::erfc(-1 / std::sqrt(2.0)),
              2e-3);
  EXPECT_EQ(RiceWithin(2, 0, 1), 0);
  EXPECT_EQ(RiceWithin(0.5, 0, 1), 1);
  // Off centre, against seeded sampling (20000 draws: 1 sigma ~ 0.0035).
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0, 1);
  for (const auto& [nu, s] :
       {std::pair{0.6, 0.4}, std::pair{1.2, 0.7}, std::pair{0.3, 2.0}}) {
    int inside = 0;
    const int n = 20000;
    for (int i = 0; i < n; ++i)
      inside += std::hypot(nu + s * g(rng), s * g(rng)) < 1;
    EXPECT_NEAR(RiceWithin(nu, s, 1), double(inside) / n, 0.012)
        << nu << " " << s;
  }
}

// Independent seeded noise of a known spread on a smooth field: the share
// stated within 1 degree is the share found there, over all pixels and over
// the confident ones, for spreads that put most, about half and few pixels
// within 1 degree. Tolerance 0.04: the model's Gaussian approximations (the
// windowed median of 25 draws), not the sampling (80 x 60 pixels).
TEST(ErrorEstimateTest, StatedShareMatchesIndependentNoise) {
  const int w = 80, h = 60;
  std::mt19937 rng(11);
  for (double sigma : {0.3, 0.7, 1.5}) {
    std::normal_distribution<double> noise(0, sigma);
    NormalMap truth(w, h), rec(w, h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const Eigen::Vector3d t = TrueTilt(x, y);
        truth(x, y) = NormalOfTilt(t);
        rec(x, y) =
            NormalOfTilt(t + Eigen::Vector3d(noise(rng), noise(rng), 0));
      }
    const ErrorEstimate e =
        EstimateNormalErrors(rec, Plane<float>(), ErrorEstimateOptions());
    EXPECT_NEAR(e.pooled_sigma_deg, sigma, 0.1 * sigma);
    for (double at_least : {0.0, 0.5, 0.9}) {
      const Calibration c = Check(e, rec, truth, at_least);
      std::printf(
          "sigma %.1f, stated >= %.1f: %ld pixels, %.3f stated, "
          "%.3f found\n",
          sigma, at_least, c.pixels, c.stated, c.observed);
      if (c.pixels < 200) continue;
      EXPECT_NEAR(c.stated, c.observed, 0.04)
          << "sigma " << sigma << ", stated >= " << at_least << ": " << c.pixels
          << " pixels";
    }
    // The expected RMS error is the observed one.
    double sum2 = 0, rms2 = 0;
    for (std::size_t i = 0; i < rec.size(); ++i) {
      sum2 += std::pow(AngleDeg(rec.data()[i], truth.data()[i]), 2);
      rms2 += std::pow(e.rms_deg.data()[i], 2);
    }
    EXPECT_NEAR(std::sqrt(rms2 / rec.size()), std::sqrt(sum2 / rec.size()),
                0.1 * sigma);
  }
}

// A wrong normal among good ones (a misdecoded pixel) is stated unlikely
// within 1 degree; its neighbours keep a high share.
TEST(ErrorEstimateTest, AnIsolatedWrongNormalIsStatedUnlikely) {
  const int w = 40, h = 30;
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.2);
  NormalMap rec(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      rec(x, y) = NormalOfTilt(TrueTilt(x, y) +
                               Eigen::Vector3d(noise(rng), noise(rng), 0));
  rec(20, 15) = NormalOfTilt(TrueTilt(20, 15) + Eigen::Vector3d(8, 0, 0));
  const ErrorEstimate e =
      EstimateNormalErrors(rec, Plane<float>(), ErrorEstimateOptions());
  EXPECT_LT(e.within(20, 15), 0.01);
  EXPECT_GT(e.rms_deg(20, 15), 4);
  EXPECT_GT(e.within(25, 15), 0.99);
  // No normal: no estimate.
  rec(5, 5) = NoNormal();
  const ErrorEstimate f =
      EstimateNormalErrors(rec, Plane<float>(), ErrorEstimateOptions());
  EXPECT_EQ(f.within(5, 5), 0);
  EXPECT_TRUE(std::isnan(f.rms_deg(5, 5)));
}

// Scattered normals, none with a neighbour: nothing can vouch for any of
// them (a capture refused nearly everywhere keeps a few stray ones).
TEST(ErrorEstimateTest, NormalsWithoutNeighboursAreNotVouchedFor) {
  NormalMap rec(30, 20, NoNormal());
  rec(3, 4) = NormalOfTilt(Eigen::Vector3d(1, 0, 0));
  rec(20, 10) = NormalOfTilt(Eigen::Vector3d(12, -3, 0));
  const ErrorEstimate e =
      EstimateNormalErrors(rec, Plane<float>(), ErrorEstimateOptions());
  for (const auto& [x, y] : {std::pair{3, 4}, std::pair{20, 10}}) {
    EXPECT_EQ(e.within(x, y), 0);
    EXPECT_TRUE(std::isnan(e.rms_deg(x, y)));
  }
}

// Where the normals are quantised (a light grid) the neighbours see steps,
// not the error: a floor larger than their spread states the floor's
// Rayleigh share.
TEST(ErrorEstimateTest, AFloorAboveTheNeighboursSpreadIsWhatIsStated) {
  const int w = 20, h = 20;
  NormalMap rec(w, h, NormalOfTilt(Eigen::Vector3d(1, 2, 0)));
  const Plane<float> floor(w, h, 0.6f);
  const ErrorEstimate e =
      EstimateNormalErrors(rec, floor, ErrorEstimateOptions());
  EXPECT_NEAR(e.within(10, 10), 1 - std::exp(-0.5 / 0.36), 2e-3);
  EXPECT_NEAR(e.rms_deg(10, 10), 0.6 * std::sqrt(2.0), 1e-4);
}

TEST(ErrorEstimateTest, BadOptionsAreRefused) {
  ErrorEstimateOptions o;
  o.within_deg = 0;
  EXPECT_THROW(o.Check(), InputError);
  o = ErrorEstimateOptions();
  o.window = 0;
  EXPECT_THROW(o.Check(), InputError);
  o = ErrorEstimateOptions();
  o.window = 2;
  o.min_pooled = 25;  // the window holds 24 others
  EXPECT_THROW(o.Check(), InputError);
  o.window = 3;
  EXPECT_NO_THROW(o.Check());
}

}  // namespace
}  // namespace mesoscan
