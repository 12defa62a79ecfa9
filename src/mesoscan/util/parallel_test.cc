#include "mesoscan/util/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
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

// Inside a call that uses every thread, a nested call covers its range on
// the calling thread; inside one that leaves threads idle it may use them.
TEST(ParallelForTest, NestedCallsInsideAFullCallRunInline) {
  SetNumThreads(4);
  std::vector<std::atomic<int>> hits(64 * 97);
  std::atomic<int> other_thread{0};
  ParallelFor(0, 64, [&](long b, long e) {
    for (long i = b; i < e; ++i) {
      const std::thread::id outer = std::this_thread::get_id();
      ParallelFor(0, 97, [&](long ib, long ie) {
        other_thread += std::this_thread::get_id() != outer;
        for (long j = ib; j < ie; ++j) hits[i * 97 + j]++;
      });
    }
  });
  for (auto& h : hits) EXPECT_EQ(h.load(), 1);
  EXPECT_EQ(other_thread.load(), 0);
  // Two chunks of a 4-thread pool: the nested calls still spread.
  std::atomic<int> spread{0};
  ParallelFor(0, 2, [&](long, long) {
    const std::thread::id outer = std::this_thread::get_id();
    ParallelFor(0, 400, [&](long, long) {
      spread += std::this_thread::get_id() != outer;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    });
  });
  EXPECT_GT(spread.load(), 0);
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
