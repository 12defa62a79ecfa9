#include "mesoscan/recovery/pixel_mask.h"

#include <gtest/gtest.h>

#include <random>

#include "mesoscan/util/error.h"

namespace mesoscan {
namespace {

// A dark background with noise (stray light at 8 % of full scale), a lit
// square, a dim lit strip (a lobe partly off a screen, 30 % of the square's
// level) touching it and a small lit island apart from both.
Plane<float> Scene() {
  std::mt19937 rng(11);
  std::normal_distribution<float> noise(0, 0.01f);
  Plane<float> level(80, 60);
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 80; ++x) {
      float v = 0.08f;
      if (x >= 10 && x < 50 && y >= 10 && y < 50) v = 0.9f;
      if (x >= 50 && x < 53 && y >= 10 && y < 50) v = 0.3f;
      if (x >= 65 && x < 70 && y >= 20 && y < 25) v = 0.9f;
      if (x >= 25 && x < 30 && y >= 25 && y < 30) v = 0.08f;  // a hole
      level(x, y) = v + noise(rng);
    }
  return level;
}

TEST(PixelMaskTest, LitKeepsDimLitPixelsAndDropsTheBackground) {
  const Plane<float> level = Scene();
  const Plane<uint8_t> mask = PixelMask(level.View(), MaskMode::kLit);
  EXPECT_EQ(mask(5, 5), 0);     // background
  EXPECT_EQ(mask(27, 27), 0);   // the hole
  EXPECT_EQ(mask(30, 30), 255);
  EXPECT_EQ(mask(51, 30), 255);  // dim but lit
  EXPECT_EQ(mask(67, 22), 255);  // the island
  long background_in = 0;
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 80; ++x)
      background_in += mask(x, y) && level(x, y) < 0.2f;
  EXPECT_EQ(background_in, 0);
}

TEST(PixelMaskTest, LargestKeepsOneRegionWithoutItsHoles) {
  const Plane<uint8_t> mask = PixelMask(Scene().View(), MaskMode::kLargest);
  EXPECT_EQ(mask(30, 30), 255);
  EXPECT_EQ(mask(51, 30), 255);
  EXPECT_EQ(mask(67, 22), 0);   // the island is another region
  EXPECT_EQ(mask(27, 27), 0);   // the hole is not lit
}

TEST(PixelMaskTest, ASampleLitAllOverKeepsEveryPixel) {
  // A matte sample: levels spread from 0.2 to 0.8, no dark background.
  Plane<float> level(64, 48);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) level(x, y) = 0.2f + 0.6f * x / 63;
  const Plane<uint8_t> mask = PixelMask(level.View(), MaskMode::kLit);
  for (std::size_t i = 0; i < mask.size(); ++i) ASSERT_EQ(mask.data()[i], 255);
  const Plane<uint8_t> all = PixelMask(Scene().View(), MaskMode::kAll);
  for (std::size_t i = 0; i < all.size(); ++i) ASSERT_EQ(all.data()[i], 255);
}

TEST(PixelMaskTest, ModeNamesRoundTripAndBadOnesAreInputErrors) {
  for (MaskMode m : {MaskMode::kLit, MaskMode::kLargest, MaskMode::kAll})
    EXPECT_EQ(ParseMaskMode(MaskModeName(m)), m);
  EXPECT_THROW(ParseMaskMode("biggest"), InputError);
}

}  // namespace
}  // namespace mesoscan
