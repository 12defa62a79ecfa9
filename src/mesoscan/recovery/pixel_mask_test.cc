#include "mesoscan/recovery/pixel_mask.h"

#include <gtest/gtest.h>

#include <random>

#include "mesoscan/util/error.h"

namespace mesoscan {
namespace {

constexpr float kSigma = 200;  // camera noise per frame, counts

// A black frame of noise kSigma around 1000 counts.
Plane<uint16_t> BlackFrame(int width, int height) {
  std::mt19937 rng(5);
  std::normal_distribution<float> noise(1000, kSigma);
  Plane<uint16_t> black(width, height);
  for (std::size_t i = 0; i < black.size(); ++i)
    black.data()[i] = static_cast<uint16_t>(std::lround(noise(rng)));
  return black;
}

// white - black of a scene: unlit background (noise only), a lit square, a
// dim strip touching it (a lobe partly off a screen: 2000 counts, 7 noise
// sigmas of a difference), a small lit island and an unlit hole.
Plane<float> Scene() {
  std::mt19937 rng(11);
  std::normal_distribution<float> noise(0, kSigma * std::sqrt(2.f));
  Plane<float> level(80, 60);
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 80; ++x) {
      float v = 0;
      if (x >= 10 && x < 50 && y >= 10 && y < 50) v = 40000;
      if (x >= 50 && x < 53 && y >= 10 && y < 50) v = 2000;
      if (x >= 65 && x < 70 && y >= 20 && y < 25) v = 40000;
      if (x >= 25 && x < 30 && y >= 25 && y < 30) v = 0;  // a hole
      level(x, y) = v + noise(rng);
    }
  return level;
}

TEST(PixelMaskTest, FrameNoiseIsTheCamerasSigma) {
  EXPECT_NEAR(FrameNoise(BlackFrame(400, 300).View()), kSigma, 0.05 * kSigma);
  EXPECT_EQ(FrameNoise(Plane<uint16_t>(40, 30, 7).View()), 0);
}

TEST(PixelMaskTest, LitKeepsDimLitPixelsAndDropsTheBackground) {
  const Plane<float> level = Scene();
  const Plane<uint8_t> mask = PixelMask(level.View(), kSigma, MaskMode::kLit);
  EXPECT_EQ(mask(27, 27), 0);  // the hole
  EXPECT_EQ(mask(30, 30), 255);
  EXPECT_EQ(mask(67, 22), 255);  // the island
  long background = 0, background_in = 0, dim = 0, dim_in = 0;
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 80; ++x) {
      const bool strip = x >= 50 && x < 53 && y >= 10 && y < 50;
      const bool lit = (x >= 10 && x < 50 && y >= 10 && y < 50) ||
                       (x >= 65 && x < 70 && y >= 20 && y < 25);
      if (strip) {
        ++dim;
        dim_in += mask(x, y) != 0;
      } else if (!lit) {
        ++background;
        background_in += mask(x, y) != 0;
      }
    }
  // 4 sigmas: 3e-5 of the background passes by chance; the dim strip at 7
  // sigmas all but never fails.
  EXPECT_LE(background_in, 2);
  EXPECT_EQ(dim_in, dim);
}

TEST(PixelMaskTest, LargestKeepsOneRegionWithoutItsHoles) {
  const Plane<uint8_t> mask =
      PixelMask(Scene().View(), kSigma, MaskMode::kLargest);
  EXPECT_EQ(mask(30, 30), 255);
  EXPECT_EQ(mask(51, 30), 255);
  EXPECT_EQ(mask(67, 22), 0);  // the island is another region
  EXPECT_EQ(mask(27, 27), 0);  // the hole is not lit
}

TEST(PixelMaskTest, NoiseFreeFramesAndModeAll) {
  // A render without noise: anything above a count is lit.
  Plane<float> level(8, 8, 0.f);
  level(3, 3) = 2;
  const Plane<uint8_t> mask = PixelMask(level.View(), 0, MaskMode::kLit);
  EXPECT_EQ(mask(3, 3), 255);
  EXPECT_EQ(mask(4, 4), 0);
  const Plane<uint8_t> all = PixelMask(level.View(), 0, MaskMode::kAll);
  for (std::size_t i = 0; i < all.size(); ++i) ASSERT_EQ(all.data()[i], 255);
}

TEST(PixelMaskTest, ModeNamesRoundTripAndBadOnesAreInputErrors) {
  for (MaskMode m : {MaskMode::kLit, MaskMode::kLargest, MaskMode::kAll})
    EXPECT_EQ(ParseMaskMode(MaskModeName(m)), m);
  EXPECT_THROW(ParseMaskMode("biggest"), InputError);
}

}  // namespace
}  // namespace mesoscan
