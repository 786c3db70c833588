// The std::thread backend of hcsParallel.h, for ThreadSanitizer builds (HCS_SANITIZE=thread
// defines HCS_PARALLEL_STD_THREADS). Why: Debian's libtbb.so is not instrumented, so TSan does not
// see the hand-offs inside TBB and reports every parallel loop as a race; threads, atomics and
// joins of the standard library are intercepted by TSan, so a race it reports here is the
// project's. Slower (threads are started per loop), never used in release builds.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace hcs
{

/// The cores available to the process.
inline int DefaultThreadCount()
{
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

class ThreadArena
{
public:
  /// threads >= 1; 1 runs every loop on the calling thread.
  explicit ThreadArena(int threads)
    : Threads_(threads > 0 ? threads : 1)
  {
  }
  int Threads() const { return Threads_; }

  /// As the TBB backend: body(begin, end, thread) on disjoint sub-ranges of at least `grain`
  /// indices covering [0, n); the calling thread is thread 0, Threads() - 1 others are started
  /// for the loop and joined before it returns. Sub-ranges are taken in turn from a shared
  /// counter, so which thread runs which range varies from run to run, as with TBB.
  template<class Body>
  void ParallelFor(std::ptrdiff_t n, std::ptrdiff_t grain, const Body& body)
  {
    if (Threads_ <= 1 || n <= grain)
    {
      body(std::ptrdiff_t(0), n, 0);
      return;
    }
    const std::ptrdiff_t step = std::max<std::ptrdiff_t>(grain, 1);
    std::atomic<std::ptrdiff_t> next{ 0 };
    auto work = [&](int thread)
    {
      for (std::ptrdiff_t begin = next.fetch_add(step); begin < n; begin = next.fetch_add(step))
      {
        body(begin, std::min(n, begin + step), thread);
      }
    };
    std::vector<std::thread> others;
    for (int t = 1; t < Threads_; ++t)
    {
      others.emplace_back(work, t);
    }
    work(0);
    for (std::thread& t : others)
    {
      t.join();
    }
  }

private:
  int Threads_;
};

} // namespace hcs
