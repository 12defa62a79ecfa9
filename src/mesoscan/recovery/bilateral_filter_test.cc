#include "mesoscan/recovery/bilateral_filter.h"

#include <gtest/gtest.h>

#include <random>

#include "mesoscan/util/error.h"

namespace mesoscan {
namespace {

double MeanError(const NormalMap& a, const NormalMap& b) {
  double sum = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    sum += (a.data()[i] - b.data()[i]).norm();
  return sum / a.size();
}

TEST(BilateralFilterTest, DenoisesButKeepsAStepEdge) {
  // Two planes meeting at x = 16 (normals 0.6 apart), plus seeded noise.
  const int w = 32, h = 16;
  NormalMap clean(w, h), noisy(w, h);
  std::mt19937 rng(9);
  std::normal_distribution<float> noise(0, 0.03f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      clean(x, y) = Eigen::Vector3f(x < 16 ? -0.3f : 0.3f, 0, 1).normalized();
      noisy(x, y) =
          (clean(x, y) + Eigen::Vector3f(noise(rng), noise(rng), noise(rng)))
              .normalized();
    }
  BilateralOptions o;
  o.sigma_range = 0.1;
  const NormalMap filtered = BilateralFilterNormals(noisy, o);
  EXPECT_LT(MeanError(filtered, clean), 0.5 * MeanError(noisy, clean));
  for (int y = 0; y < h; ++y) {
    EXPECT_LT((filtered(15, y) - clean(15, y)).norm(),
              0.05f);  // edge kept sharp
    EXPECT_LT((filtered(16, y) - clean(16, y)).norm(), 0.05f);
    EXPECT_NEAR(filtered(3, y).norm(), 1.f, 1e-5f);
  }
}

TEST(BilateralFilterTest, FillsHolesOnlyWhenAsked) {
  NormalMap n(5, 5, Eigen::Vector3f(0, 0, 1));
  n(2, 2) = NoNormal();
  BilateralOptions o;
  EXPECT_FALSE(HasNormal(BilateralFilterNormals(n, o)(2, 2)));
  o.fill_holes = true;
  EXPECT_TRUE(
      BilateralFilterNormals(n, o)(2, 2).isApprox(Eigen::Vector3f(0, 0, 1)));
  o.sigma_range = -1;
  EXPECT_THROW(BilateralFilterNormals(n, o), InputError);
}

}  // namespace
}  // namespace mesoscan
