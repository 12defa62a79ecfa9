#include "mesoscan/util/parallel.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace mesoscan {
namespace {
std::atomic<int> g_num_threads{0};
// Set in the workers of a ParallelFor that uses every thread: a nested call
// there runs inline rather than start threads for cores that are busy.
thread_local bool t_in_parallel = false;
}  // namespace

int NumThreads() {
  const int n = g_num_threads.load();
  if (n > 0) return n;
  return std::max(1u, std::thread::hardware_concurrency());
}

void SetNumThreads(int n) { g_num_threads.store(n > 0 ? n : 0); }

void ParallelFor(long begin, long end,
                 const std::function<void(long, long)>& fn, long grain) {
  const long count = end - begin;
  if (count <= 0) return;
  grain = std::max(1L, grain);
  const long max_chunks = std::max(1L, count / grain);
  const int threads =
      static_cast<int>(std::min<long>(NumThreads(), max_chunks));
  if (threads <= 1 || t_in_parallel) {
    fn(begin, end);
    return;
  }
  // Several chunks per thread balance uneven rows; threads pull them in order.
  const long chunks = std::min<long>(max_chunks, threads * 8L);
  std::atomic<long> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  const bool all_threads = threads >= NumThreads();
  auto worker = [&] {
    if (all_threads) t_in_parallel = true;
    for (long c = next++; c < chunks; c = next++) {
      const long b = begin + count * c / chunks;
      const long e = begin + count * (c + 1) / chunks;
      try {
        fn(b, e);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  t_in_parallel = false;
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace mesoscan
