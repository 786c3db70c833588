// The fixed cost of one parallel loop of the smoother's thread arena (hcsParallel.h): what a
// colour pays for its barrier, whatever its work. Each call shares `items` equal pieces of
// arithmetic among the arena's threads; with T1 the time of a call on one thread, a call on two
// costs T1 / 2 plus the loop's fixed cost (the hand-off to the other thread, the wait for the
// slower one). A colour of the smoother is one such call: about 5 ms of work on the bracket, 8
// on the propeller and 20 to 40 on the gear (Documentation/performance.md).
//
//   BenchThreadArena --benchmark_filter=ColourLoop
//
// A benchmark that prints figures: run it on a quiet machine (under the benchmark lock), and
// compare the 1- and 2-thread rows of one run.
#include "hcsParallel.h"

#include <benchmark/benchmark.h>

#include <cstddef>
#include <vector>

namespace
{

// `units` iterations of a dependent chain of 4 flops: a stand-in for the visits of a colour's nodes
// that touches no shared memory (the loop's own cost is what is measured, not the caches').
double Work(std::ptrdiff_t item, int units)
{
  double x = 1.0 + 1e-9 * static_cast<double>(item);
  for (int k = 0; k < units; ++k)
  {
    x = x * 0.999999 + 1e-7;
    x = x * 1.000001 - 1e-7;
  }
  return x;
}

// Args: threads, work per call in thousands of Work units (the 1-thread row gives its time).
void BM_ColourLoop(benchmark::State& state)
{
  const int threads = static_cast<int>(state.range(0));
  const int units = static_cast<int>(state.range(1)) * 1000;
  const std::ptrdiff_t items = 512; // nodes of a colour
  hcs::ThreadArena arena(threads);
  std::vector<double> out(static_cast<std::size_t>(items), 0.0);
  for (auto _ : state)
  {
    arena.ParallelFor(items,
      4, // the grain of SmootherRun::SmoothColour
      [&](std::ptrdiff_t begin, std::ptrdiff_t end, int)
      {
        for (std::ptrdiff_t i = begin; i < end; ++i)
        {
          out[static_cast<std::size_t>(i)] = Work(i, units / static_cast<int>(items));
        }
      });
    benchmark::DoNotOptimize(out.data());
  }
}

} // namespace

// 0: the bare loop; then colours of growing work (their 1-thread rows give the milliseconds).
BENCHMARK(BM_ColourLoop)
  ->ArgsProduct({ { 1, 2 }, { 0, 300, 1500, 6000 } })
  ->UseRealTime()
  ->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
