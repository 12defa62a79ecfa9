#include "mesoscan/recovery/falloff_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace mesoscan {
namespace {

TEST(FitCosineExponentTest, RecoversTheExponentOfNoisyLevels) {
  // Seeded levels A cos^k with 1 % multiplicative noise over emission angles
  // of 10-60 degrees: k within 0.1, nearly all the variance explained.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(10, 60), exponent(0.5, 8);
  std::normal_distribution<double> noise(0, 0.01);
  for (int trial = 0; trial < 20; ++trial) {
    const double k = exponent(rng);
    std::vector<double> log_cos, log_level;
    for (int i = 0; i < 500; ++i) {
      const double c = std::cos(angle(rng) * M_PI / 180);
      log_cos.push_back(std::log(c));
      log_level.push_back(std::log(0.7) + k * std::log(c) + noise(rng));
    }
    double explained = 0;
    EXPECT_NEAR(FitCosineExponent(log_cos, log_level, &explained), k, 0.1);
    EXPECT_GT(explained, 0.9);
  }
}

TEST(FitCosineExponentTest, NoFalloffOrNoSpreadGivesZero) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> angle(10, 60);
  std::normal_distribution<double> noise(0, 0.05);
  std::vector<double> log_cos, log_level, same_cos;
  for (int i = 0; i < 500; ++i) {
    log_cos.push_back(std::log(std::cos(angle(rng) * M_PI / 180)));
    log_level.push_back(noise(rng));  // levels unrelated to the angle
    same_cos.push_back(std::log(0.8));
  }
  double explained = 1;
  EXPECT_LT(FitCosineExponent(log_cos, log_level, &explained), 0.3);
  EXPECT_LT(explained, 0.05);
  EXPECT_EQ(FitCosineExponent(same_cos, log_level, &explained), 0);
  EXPECT_EQ(explained, 0);
  EXPECT_EQ(FitCosineExponent({}, {}, &explained), 0);
}

TEST(FalloffLatticeStepTest, SamplesAboutTheTargetCount) {
  for (const auto& [w, h] : {std::pair{320, 240}, {640, 480}, {4500, 3000}}) {
    const int step = FalloffLatticeStep(w, h);
    const double samples =
        double((w + step - 1) / step) * ((h + step - 1) / step);
    EXPECT_GE(step, 1);
    // Small images: every pixel; large ones: within a factor of the target.
    EXPECT_LE(samples, std::max(double(w) * h, 2 * kFalloffSamples)) << w;
    EXPECT_GE(samples, std::min(double(w) * h, kFalloffSamples / 2)) << w;
  }
}

}  // namespace
}  // namespace mesoscan
