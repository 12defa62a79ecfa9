#include "mesoscan/io/normal_map_io.h"

#include <gtest/gtest.h>

#include <random>

#include "mesoscan/io/npy.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/test_util.h"

namespace mesoscan {
namespace {

NormalMap RandomNormals(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> dist;
  NormalMap n(w, h);
  for (std::size_t i = 0; i < n.size(); ++i)
    n.data()[i] =
        (i % 5 == 3)
            ? NoNormal()
            : Eigen::Vector3f(dist(rng), dist(rng), dist(rng)).normalized();
  return n;
}

TEST(NormalMapIoTest, NpyRoundTripKeepsNaN) {
  const auto dir = FreshTempDir("nmnpy");
  const NormalMap n = RandomNormals(6, 5, 1);
  WriteNormalsNpy(dir / "n.npy", n);
  const NormalMap back = ReadNormalsNpy(dir / "n.npy");
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!HasNormal(n.data()[i])) {
      EXPECT_FALSE(HasNormal(back.data()[i]));
    } else {
      EXPECT_EQ(back.data()[i], n.data()[i]);
    }
  }
}

TEST(NormalMapIoTest, PngRoundTripWithinQuantisation) {
  const auto dir = FreshTempDir("nmpng");
  const NormalMap n = RandomNormals(8, 3, 2);
  WriteNormalsPng(dir / "n.png", n, Eigen::Matrix3f::Identity());
  const NormalMap back = ReadNormalsPng(dir / "n.png");
  for (std::size_t i = 0; i < n.size(); ++i) {
    ASSERT_EQ(HasNormal(back.data()[i]), HasNormal(n.data()[i]));
    if (HasNormal(n.data()[i])) {  // 16-bit steps are 3e-5 per component
      EXPECT_LT((back.data()[i] - n.data()[i]).norm(), 1e-4f);
    }
  }
}

TEST(NormalMapIoTest, WrongShapeIsAnError) {
  const auto dir = FreshTempDir("nmbad");
  std::vector<float> values(12, 0.f);
  WriteNpy(dir / "flat.npy", {3, 4}, values.data());
  EXPECT_THROW(ReadNormalsNpy(dir / "flat.npy"), InputError);
}

}  // namespace
}  // namespace mesoscan
