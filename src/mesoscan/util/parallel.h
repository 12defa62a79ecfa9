// The one parallel-for primitive of mesoscan.
#pragma once

#include <functional>

namespace mesoscan {

// Number of worker threads used by ParallelFor (default: hardware threads).
int NumThreads();
// Sets it; n <= 0 restores the default.
void SetNumThreads(int n);

// Calls fn(begin_i, end_i) on disjoint chunks that cover [begin, end), from up
// to NumThreads() threads; returns when all chunks are done. `grain` is the
// smallest chunk worth a thread. Exceptions from fn are rethrown here. A
// call from inside one that uses every thread runs on the calling thread.
void ParallelFor(long begin, long end,
                 const std::function<void(long, long)>& fn, long grain = 1);

}  // namespace mesoscan
