#include "mesoscan/util/image.h"

#include <gtest/gtest.h>

#include <random>

#include "mesoscan/util/parallel.h"

namespace mesoscan {
namespace {

TEST(PlaneTest, ViewAliasesAndCloneCopies) {
  Plane<int> a(3, 2, 7);
  a(2, 1) = 9;
  PlaneView<int> v = a.View();
  EXPECT_EQ(v(2, 1), 9);
  v(0, 0) = 1;
  EXPECT_EQ(a(0, 0), 1);
  Plane<int> b = a.Clone();
  b(0, 0) = 5;
  EXPECT_EQ(a(0, 0), 1);
  EXPECT_EQ(b(2, 1), 9);
  EXPECT_EQ(b.Row(1)[2], 9);
}

// Planes of a large allocation are filled and cloned in chunks over the
// threads: every element, at its own place (seeded random contents).
TEST(PlaneTest, LargePlanesFillAndCloneEveryElement) {
  SetNumThreads(4);
  const int w = 1500, h = 1000;  // 6 MB of floats: above kLargeAllocation
  ASSERT_GE(sizeof(float) * w * h, kLargeAllocation);
  const Plane<float> filled(w, h, 2.5f);
  for (std::size_t i = 0; i < filled.size(); ++i)
    ASSERT_EQ(filled.data()[i], 2.5f) << i;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> value(-1, 1);
  Plane<float> a(w, h);
  for (std::size_t i = 0; i < a.size(); ++i) a.data()[i] = value(rng);
  const Plane<float> b = a.Clone();
  ASSERT_EQ(b.width(), w);
  ASSERT_EQ(b.height(), h);
  for (std::size_t i = 0; i < a.size(); ++i)
    ASSERT_EQ(b.data()[i], a.data()[i]) << i;
  SetNumThreads(0);
}

}  // namespace
}  // namespace mesoscan

namespace mesoscan {
namespace {

TEST(PlaneTest, SubsampleKeepsEveryStepthPixelFromTheCorner) {
  Plane<int> p(7, 5);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x) p(x, y) = 100 * y + x;
  for (int step : {1, 2, 3, 7}) {
    const Plane<int> s = Subsample(p, step);
    EXPECT_EQ(s.width(), (7 + step - 1) / step);
    EXPECT_EQ(s.height(), (5 + step - 1) / step);
    for (int y = 0; y < s.height(); ++y)
      for (int x = 0; x < s.width(); ++x)
        EXPECT_EQ(s(x, y), 100 * y * step + x * step);
  }
}

}  // namespace
}  // namespace mesoscan
