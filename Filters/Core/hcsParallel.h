// The core's only use of threads: a parallel loop over an index range on a bounded number of
// threads (oneTBB). Kept behind this header so the algorithms read as plain loops and a build
// can swap the backend: ThreadSanitizer builds use std::thread (hcsParallelThreads.h).
//
// Why a task arena per run: the caller chooses the thread count (a pvserver rank that shares
// its node with other ranks wants one or two threads, a workstation all of them), and an arena
// caps TBB's pool for this run without touching the process-wide default.
#pragma once

#ifdef HCS_PARALLEL_STD_THREADS
#include "hcsParallelThreads.h"
#else

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cassert>
#include <cstddef>

namespace hcs
{

/// Number of threads TBB would use by default (the cores available to the process).
inline int DefaultThreadCount()
{
  return tbb::this_task_arena::max_concurrency();
}

class ThreadArena
{
public:
  /// threads >= 1; 1 runs every loop on the calling thread.
  explicit ThreadArena(int threads)
    : Threads_(threads > 0 ? threads : 1)
    , Arena_(Threads_)
  {
  }
  int Threads() const { return Threads_; }

  /// Calls body(begin, end, thread) on disjoint sub-ranges covering [0, n), possibly
  /// concurrently; `thread` in [0, Threads()) identifies the calling thread within this arena,
  /// so per-thread resources can be indexed by it. Sub-ranges have at least `grain` indices, so
  /// tiny loops stay on the calling thread.
  template<class Body>
  void ParallelFor(std::ptrdiff_t n, std::ptrdiff_t grain, const Body& body)
  {
    if (Threads_ <= 1 || n <= grain)
    {
      body(std::ptrdiff_t(0), n, 0);
      return;
    }
    Arena_.execute(
      [&]()
      {
        tbb::parallel_for(tbb::blocked_range<std::ptrdiff_t>(0, n, grain),
          [&](const tbb::blocked_range<std::ptrdiff_t>& r)
          {
            // Inside this arena TBB numbers its threads 0 .. max_concurrency - 1; callers index
            // per-thread resources with it, so anything else would be a data race.
            const int slot = tbb::this_task_arena::current_thread_index();
            assert(slot >= 0 && slot < Threads_);
            body(r.begin(), r.end(), slot);
          });
      });
  }

private:
  int Threads_;
  tbb::task_arena Arena_;
};

} // namespace hcs

#endif // HCS_PARALLEL_STD_THREADS
