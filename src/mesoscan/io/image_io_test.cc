#include "mesoscan/io/image_io.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <random>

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

// A frame large enough that its file's bytes are a large buffer, decoded
// straight into its plane: every seeded random value back, from the file and
// from the same bytes in memory; 8-bit grey goes the general way (x 257).
TEST(ImageIoTest, LargeGray16AndGray8RoundTrip) {
  const auto dir = FreshTempDir("img16large");
  Plane<uint16_t> image(1600, 1500);
  std::mt19937 rng(5);
  for (std::size_t i = 0; i < image.size(); ++i)
    image.data()[i] = static_cast<uint16_t>(rng());
  WriteGray16(dir / "big.png", image);
  const Plane<uint16_t> back = ReadIntensity(dir / "big.png");
  const std::string text = ReadTextFile(dir / "big.png");
  ASSERT_GT(text.size(), std::size_t{4} << 20);
  const Plane<uint16_t> decoded = DecodeIntensity(
      std::vector<uint8_t>(text.begin(), text.end()), "big.png");
  ASSERT_EQ(back.width(), 1600);
  ASSERT_EQ(back.height(), 1500);
  ASSERT_EQ(decoded.width(), 1600);
  for (std::size_t i = 0; i < image.size(); ++i) {
    ASSERT_EQ(back.data()[i], image.data()[i]) << i;
    ASSERT_EQ(decoded.data()[i], image.data()[i]) << i;
  }
  Plane<uint8_t> grey(5, 2);
  for (std::size_t i = 0; i < grey.size(); ++i)
    grey.data()[i] = static_cast<uint8_t>(i * 25);
  WriteGray8(dir / "g8.png", grey);
  const Plane<uint16_t> wide = ReadIntensity(dir / "g8.png");
  for (std::size_t i = 0; i < grey.size(); ++i)
    EXPECT_EQ(wide.data()[i], grey.data()[i] * 257);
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
  WriteTextFile(dir / "empty.png", "");
  EXPECT_THROW(ReadIntensity(dir / "empty.png"), InputError);
  EXPECT_THROW(DecodeIntensity({}, "nothing"), InputError);
  try {
    ReadIntensity(dir / "cut.png");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cut.png"), std::string::npos);
  }
}

// A 78-byte PNG whose header claims 201427201 x 4 16-bit grey pixels (1.6
// GB) and that holds no image data: refused from its header by every reader,
// before anything is allocated for it.
TEST(ImageIoTest, AHeaderClaimingMorePixelsThanTheFileHoldsIsAnError) {
  const auto dir = FreshTempDir("imgforged");
  // The signature, an IHDR chunk (width 0x0c018901, height 4, depth 16,
  // grey), no IDAT (the fuzzer's find, as in fuzz/corpus/fuzz_image).
  const uint8_t forged[] = {
      0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d,
      0x49, 0x48, 0x44, 0x52, 0x0c, 0x01, 0x89, 0x01, 0x00, 0x00, 0x00, 0x04,
      0x10, 0x00, 0x00, 0xb0, 0x80, 0x7f, 0x00, 0x00, 0x00, 0x00, 0x49, 0x45,
      0x4e, 0x34, 0x34, 0x34, 0x34, 0x34, 0x34, 0x34, 0x34, 0x34, 0x34, 0x34,
      0x34, 0x34, 0x34, 0x34, 0x34, 0x34, 0x34, 0x34, 0x34, 0x34, 0x34, 0x34,
      0x34, 0x34, 0x34, 0x34, 0x34, 0x34, 0x34, 0x34, 0x34, 0x34, 0x34, 0x34,
      0x34, 0x44, 0xae, 0x42, 0x60, 0x82};
  const std::string bytes(reinterpret_cast<const char*>(forged),
                          sizeof(forged));
  const std::filesystem::path path = dir / "forged.png";
  WriteTextFile(path, bytes);
  try {
    ReadIntensity(path);
    ADD_FAILURE() << "read a forged header";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("forged.png"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("truncated or corrupt"),
              std::string::npos);
  }
  EXPECT_THROW(ReadMask(path), InputError);
  int w = 0, h = 0;
  EXPECT_THROW(ReadImageSize(path, &w, &h), InputError);
  std::vector<uint16_t> rgb;
  EXPECT_THROW(ReadRgb16(path, &w, &h, &rgb), InputError);
  EXPECT_THROW(DecodeIntensity(std::vector<uint8_t>(bytes.begin(), bytes.end()),
                               "forged"),
               InputError);
  // A real frame of the same kind is read (its data fits its header).
  Plane<uint16_t> image(300, 4, 7);
  WriteGray16(dir / "ok.png", image);
  EXPECT_EQ(ReadIntensity(dir / "ok.png")(299, 3), 7);
}

}  // namespace
}  // namespace mesoscan
