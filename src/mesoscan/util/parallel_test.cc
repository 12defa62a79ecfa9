#include "mesoscan/util/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

namespace mesoscan {
namespace {

TEST(ParallelForTest, CoversEveryIndexExactlyOnce) {
  for (int threads : {1, 2, 5}) {
    SetNumThreads(threads);
    std::vector<std::atomic<int>> hits(1013);
    ParallelFor(0, 1013, [&](long b, long e) {
      for (long i = b; i < e; ++i) hits[i]++;
    });
    for (auto& h : hits) EXPECT_EQ(h.load(), 1);
  }
  SetNumThreads(0);
}

TEST(ParallelForTest, EmptyRangeCallsNothing) {
  bool called = false;
  ParallelFor(5, 5, [&](long, long) { called = true; });
  EXPECT_FALSE(called);
}

TEST(ParallelForTest, RethrowsWorkerException) {
  SetNumThreads(2);
  EXPECT_THROW(ParallelFor(0, 100,
                           [](long b, long) {
                             if (b > 10) throw std::runtime_error("boom");
                           }),
               std::runtime_error);
  SetNumThreads(0);
}

}  // namespace
}  // namespace mesoscan
