#include "mesoscan/util/image.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <random>
#include <thread>

#include "mesoscan/util/parallel.h"
#include "mesoscan/util/sanitizer.h"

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

namespace mesoscan {
namespace {

// Large buffers come back with their pages: whole, split, or gathered from
// several freed ones, every byte writable and the retained total accounted.
TEST(LargeAllocationTest, FreedPagesAreReusedWholeSplitOrGathered) {
  ReleaseRetainedLarge();
  constexpr std::size_t kMiB = std::size_t{1} << 20;
  std::vector<char*> blocks;
  for (int i = 0; i < 3; ++i) {
    char* p = static_cast<char*>(AllocateLarge(6 * kMiB));
    std::fill(p, p + 6 * kMiB, static_cast<char>('a' + i));
    blocks.push_back(p);
  }
  for (char* p : blocks) FreeLarge(p, 6 * kMiB);
#ifdef MESOSCAN_LSAN
  EXPECT_EQ(RetainedLargeBytes(), 0u);  // sanitizers: plain aligned_alloc
#else
  ASSERT_EQ(RetainedLargeBytes(), 18 * kMiB);
  // Whole: the smallest piece that holds it, with its contents.
  char* whole = static_cast<char*>(AllocateLarge(5 * kMiB));
  EXPECT_EQ(RetainedLargeBytes(), 13 * kMiB);  // 1 MiB of it kept
  EXPECT_TRUE(whole[0] >= 'a' && whole[0] <= 'c');
  FreeLarge(whole, 5 * kMiB);
  EXPECT_EQ(RetainedLargeBytes(), 18 * kMiB);
  // Gathered: 16 MiB from the three pieces and the remainder.
  char* big = static_cast<char*>(AllocateLarge(16 * kMiB));
  EXPECT_EQ(RetainedLargeBytes(), 2 * kMiB);
  std::fill(big, big + 16 * kMiB, 'z');
  EXPECT_EQ(std::count(big, big + 16 * kMiB, 'z'), long(16 * kMiB));
  FreeLarge(big, 16 * kMiB);
  EXPECT_EQ(RetainedLargeBytes(), 18 * kMiB);
  // More than is retained: fresh pages (zero).
  char* fresh = static_cast<char*>(AllocateLarge(64 * kMiB));
  EXPECT_EQ(RetainedLargeBytes(), 18 * kMiB);
  EXPECT_EQ(std::count(fresh, fresh + 64 * kMiB, 0), long(64 * kMiB));
  FreeLarge(fresh, 64 * kMiB);
  ReleaseRetainedLarge();
  EXPECT_EQ(RetainedLargeBytes(), 0u);
#endif
}

// Threads allocating and freeing seeded random sizes never see each other's
// bytes change under them.
TEST(LargeAllocationTest, ConcurrentUseKeepsEveryBufferItsOwn) {
  std::vector<std::thread> threads;
  std::atomic<int> corrupted{0};
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([t, &corrupted] {
      std::mt19937 rng(t);
      std::uniform_int_distribution<std::size_t> mib(4, 24);
      for (int i = 0; i < 20; ++i) {
        const std::size_t bytes = mib(rng) << 20;
        char* p = static_cast<char*>(AllocateLarge(bytes));
        const char mark = static_cast<char>(t * 31 + i);
        std::fill(p, p + bytes, mark);
        std::this_thread::yield();
        if (std::count(p, p + bytes, mark) != long(bytes)) ++corrupted;
        FreeLarge(p, bytes);
      }
    });
  for (auto& thread : threads) thread.join();
  EXPECT_EQ(corrupted.load(), 0);
  ReleaseRetainedLarge();
}

}  // namespace
}  // namespace mesoscan
