#include "mesoscan/io/npy.h"

#include <gtest/gtest.h>

#include <random>

#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"
#include "mesoscan/util/test_util.h"

namespace mesoscan {
namespace {

TEST(NpyTest, RoundTripSeededRandom) {
  const auto dir = FreshTempDir("npy");
  std::mt19937 rng(42);
  std::normal_distribution<float> dist;
  std::vector<float> values(5 * 7 * 3);
  for (float& v : values) v = dist(rng);
  WriteNpy(dir / "a.npy", {5, 7, 3}, values.data());
  const NpyArray back = ReadNpy(dir / "a.npy");
  ASSERT_EQ(back.shape, (std::vector<std::size_t>{5, 7, 3}));
  EXPECT_EQ(back.values, values);
}

TEST(NpyTest, TruncatedFileIsAnError) {
  const auto dir = FreshTempDir("npy_trunc");
  std::vector<float> values(100, 1.f);
  WriteNpy(dir / "a.npy", {10, 10}, values.data());
  std::string bytes = ReadTextFile(dir / "a.npy");
  WriteTextFile(dir / "b.npy", bytes.substr(0, bytes.size() - 8));
  EXPECT_THROW(ReadNpy(dir / "b.npy"), InputError);
}

TEST(NpyTest, NotNpyIsAnError) {
  const auto dir = FreshTempDir("npy_bad");
  WriteTextFile(dir / "c.npy", "hello world, not numpy");
  EXPECT_THROW(ReadNpy(dir / "c.npy"), InputError);
}

}  // namespace
}  // namespace mesoscan
