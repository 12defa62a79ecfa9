#include "mesoscan/decoding/photo_linearisation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace mesoscan {
namespace {

// A gamma-2.2 response with a black level, sampled every 15 values.
DisplayResponse GammaResponse() {
  DisplayResponse response;
  for (int v = 0; v <= 255; v += 15) {
    response.values.push_back(v);
    response.light.push_back(0.01 + std::pow(v / 255.0, 2.2));
  }
  return response;
}

TEST(PhotoLinearisationTest, MapsPhotosBackToTheShownValue) {
  // Random pixels (gain, black level) photographing random shown values:
  // each sample maps back to value / 255 within the response table's linear
  // pieces (15 values apart, 0.3 % of full scale), the camera's counts (a
  // gain of 20000 resolves the values above 40 to better than 0.1 %) and
  // the table's steps (1 / 65536 of the range).
  const DisplayResponse response = GammaResponse();
  const PhotoLinearisation linearisation(response);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> gain(20000, 60000), offset(0, 3000),
      shown(40, 255);
  const int n = 257;
  std::vector<uint16_t> row(n);
  std::vector<float> offsets(n), scales(n), out(n);
  std::vector<double> truth(n);
  for (int x = 0; x < n; ++x) {
    const double g = gain(rng), b = offset(rng);
    truth[x] = shown(rng);
    row[x] = static_cast<uint16_t>(
        std::lround(b + g * response.ShareOfValue(truth[x])));
    PhotoLinearisation::PixelConstants(
        static_cast<uint16_t>(std::lround(b)),
        static_cast<uint16_t>(std::lround(b + g)), &offsets[x], &scales[x]);
  }
  linearisation.LineariseRow(row.data(), offsets.data(), scales.data(), n,
                             out.data());
  for (int x = 0; x < n; ++x) {
    EXPECT_NEAR(out[x], truth[x] / 255, 3e-3) << x;
    // The row (vector) and the single-sample forms agree exactly.
    EXPECT_EQ(out[x], linearisation.Linearise(row[x], offsets[x], scales[x]));
  }
}

TEST(PhotoLinearisationTest, ClampsAndGivesDeadPixelsZero) {
  const PhotoLinearisation linearisation(GammaResponse());
  float offset, scale;
  PhotoLinearisation::PixelConstants(1000, 21000, &offset, &scale);
  EXPECT_EQ(linearisation.Linearise(500, offset, scale), 0.f);    // below black
  EXPECT_EQ(linearisation.Linearise(30000, offset, scale), 1.f);  // above white
  EXPECT_NEAR(linearisation.Linearise(21000, offset, scale), 1.f, 1e-6);
  // White not above black: no range, every sample maps to the table's start.
  PhotoLinearisation::PixelConstants(5000, 5000, &offset, &scale);
  EXPECT_EQ(scale, 0.f);
  EXPECT_EQ(linearisation.Linearise(60000, offset, scale), 0.f);
}

}  // namespace
}  // namespace mesoscan
