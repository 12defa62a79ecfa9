#include "mesoscan/util/fast_math.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mesoscan {
namespace {

// Dense sweeps against libm in double: the bounds the header states, with
// a float ulp (6e-8) of slack for the argument's own rounding.
TEST(FastMathTest, LogIsWithinItsStatedRelativeError) {
  double worst_relative = 0, worst_near_one = 0;
  for (double e = -30; e <= 30; e += 1e-4) {
    const float v = static_cast<float>(std::pow(10.0, e));
    const double exact = std::log(static_cast<double>(v));
    const double error = std::abs(FastLog(v) - exact);
    if (std::abs(exact) > 1e-3)
      worst_relative = std::max(worst_relative, error / std::abs(exact));
    else
      worst_near_one = std::max(worst_near_one, error);
  }
  EXPECT_LT(worst_relative, 3e-7);
  EXPECT_LT(worst_near_one, 1e-9);  // log(1 + d) keeps d's digits
  EXPECT_EQ(FastLog(1.f), 0.f);
}

TEST(FastMathTest, ExpIsWithinItsStatedRelativeErrorAndClamps) {
  double worst = 0;
  for (double v = -87; v <= 88; v += 1e-4) {
    const double exact = std::exp(static_cast<double>(static_cast<float>(v)));
    worst = std::max(worst,
                     std::abs(FastExp(static_cast<float>(v)) - exact) / exact);
  }
  EXPECT_LT(worst, 3e-7);
  EXPECT_FLOAT_EQ(FastExp(-200.f), FastExp(-87.f));
  EXPECT_TRUE(std::isfinite(FastExp(200.f)));
}

TEST(FastMathTest, Atan2IsWithinItsStatedErrorInEveryOctant) {
  double worst = 0;
  for (double a = -M_PI; a <= M_PI; a += 1e-5) {
    const float y = static_cast<float>(3 * std::sin(a)),
                x = static_cast<float>(3 * std::cos(a));
    worst = std::max(
        worst, std::abs(FastAtan2(y, x) - std::atan2(double(y), double(x))));
  }
  EXPECT_LT(worst, 6e-7);
  EXPECT_EQ(FastAtan2(0.f, 0.f), 0.f);
}

}  // namespace
}  // namespace mesoscan
