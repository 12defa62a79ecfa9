#include "mesoscan/io/image_io.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"
#include "mesoscan/util/test_util.h"

namespace mesoscan {
namespace {

TEST(ImageIoTest, Gray16RoundTrip) {
  const auto dir = FreshTempDir("img16");
  Plane<uint16_t> image(9, 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 9; ++x)
      image(x, y) = static_cast<uint16_t>(x * 7001 + y);
  WriteGray16(dir / "a.png", image);
  const Plane<uint16_t> back = ReadIntensity(dir / "a.png");
  ASSERT_EQ(back.width(), 9);
  ASSERT_EQ(back.height(), 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 9; ++x) EXPECT_EQ(back(x, y), image(x, y));
}

TEST(ImageIoTest, RgbIntensityIsChannelMean) {
  const auto dir = FreshTempDir("imgrgb");
  const uint8_t rgb[6] = {30, 60, 90, 255, 255, 255};
  WriteRgb8(dir / "a.png", 2, 1, rgb);
  const Plane<uint16_t> back = ReadIntensity(dir / "a.png");
  EXPECT_EQ(back(0, 0), 60 * 257);  // (30+60+90)/3 on the 16-bit scale
  EXPECT_EQ(back(1, 0), 65535);
}

TEST(ImageIoTest, MaskIsNonZeroIntensity) {
  const auto dir = FreshTempDir("imgmask");
  Plane<uint8_t> image(3, 1, 0);
  image(1, 0) = 1;
  image(2, 0) = 255;
  WriteGray8(dir / "m.png", image);
  const Plane<uint8_t> mask = ReadMask(dir / "m.png");
  EXPECT_EQ(mask(0, 0), 0);
  EXPECT_EQ(mask(1, 0), 255);
  EXPECT_EQ(mask(2, 0), 255);
}

TEST(ImageIoTest, TiffIsRead) {
  const auto dir = FreshTempDir("imgtif");
  Plane<uint16_t> image(3, 3, 1234);
  WriteGray16(dir / "a.tif", image);
  EXPECT_EQ(ReadIntensity(dir / "a.tif")(1, 1), 1234);
}

TEST(ImageIoTest, UnreadableAndTruncatedFilesAreErrors) {
  const auto dir = FreshTempDir("imgbad");
  EXPECT_THROW(ReadIntensity(dir / "missing.png"), InputError);
  WriteTextFile(dir / "text.png", "not an image");
  EXPECT_THROW(ReadIntensity(dir / "text.png"), InputError);
  Plane<uint16_t> image(64, 64, 5);
  WriteGray16(dir / "ok.png", image);
  const std::string bytes = ReadTextFile(dir / "ok.png");
  WriteTextFile(dir / "cut.png", bytes.substr(0, bytes.size() / 2));
  EXPECT_THROW(ReadIntensity(dir / "cut.png"), InputError);
}

}  // namespace
}  // namespace mesoscan
