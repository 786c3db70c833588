// The parallel sweep: nodes of one colour share no cell, and the colours are visited in the same
// order whatever the thread count, so 1, 2 and 3 threads must give bit-identical nodes and
// history; with a model that cannot be cloned the curve and surface stages run serially and the
// result is still the same. The smoother caps its thread count at the cores, so on a small machine
// "3 threads" may run on 2: the colouring itself is therefore also tested in an explicit arena of
// 3 threads (with TBB allowed 3), where the visits of a colour really run at the same time.
#include "TestHierarchicalSmootherGeometry.h"

#include "hcsHierarchicalSmoother.h"
#include "hcsNodeColouring.h"
#include "hcsParallel.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <memory>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

namespace
{

hcs::SmootherResult RunWith(const hcs_test::AnalyticModel& model,
  hcs::SmoothingMesh& mesh,
  int threads)
{
  hcs::SmootherOptions options;
  options.Threads = threads;
  options.ActiveSetFraction = 1.0; // the active set's marks are written by concurrent visits
  options.MaximumSweeps = 15;
  return hcs::HierarchicalSmoother(&model, options).Run(mesh);
}

void ExpectIdentical(const hcs::SmoothingMesh& a,
  const hcs::SmootherResult& ra,
  const hcs::SmoothingMesh& b,
  const hcs::SmootherResult& rb)
{
  ASSERT_EQ(a.Points.size(), b.Points.size());
  EXPECT_EQ(std::memcmp(a.Points.data(), b.Points.data(), a.Points.size() * sizeof(double)), 0);
  EXPECT_EQ(
    std::memcmp(
      a.NodeParameters.data(), b.NodeParameters.data(), a.NodeParameters.size() * sizeof(double)),
    0);
  ASSERT_EQ(ra.History.size(), rb.History.size());
  for (std::size_t s = 0; s < ra.History.size(); ++s)
  {
    EXPECT_EQ(ra.History[s].Objective, rb.History[s].Objective) << "sweep " << s;
    EXPECT_EQ(ra.History[s].MovedNodes, rb.History[s].MovedNodes) << "sweep " << s;
    EXPECT_EQ(ra.History[s].NodeVisits, rb.History[s].NodeVisits) << "sweep " << s;
  }
}

} // namespace

TEST(HierarchicalSmootherThreads, ResultDoesNotDependOnTheThreadCount)
{
  for (const bool tetrahedra : { false, true })
  {
    SCOPED_TRACE(tetrahedra ? "tetrahedra" : "hexahedra");
    hcs_test::AnalyticModel model = hcs_test::MakeUnitCubeModel();
    const int n = 8; // colours of a few dozen nodes: the parallel loops really split
    hcs::SmoothingMesh input = hcs_test::MakeCubeMesh(n, tetrahedra);
    hcs_test::RandomizeOnEntities(input, model, 1.0 / n, 0.45, 0.45, 0.9, 17);

    hcs::SmoothingMesh serial = input;
    const hcs::SmootherResult serialResult = RunWith(model, serial, 1);
    ASSERT_FALSE(serialResult.History.empty()) << serialResult.Message;
    // The active set must have skipped nodes, so its marks are compared too.
    bool skipped = false;
    for (const hcs::SweepRecord& r : serialResult.History)
    {
      skipped = skipped || !r.FullSweep;
    }
    EXPECT_TRUE(skipped);
    EXPECT_EQ(serialResult.History.back().InvertedCount, 0);

    model.ThreadSafeClones = true; // curve and surface stages in parallel too
    for (const int threads : { 2, 3 })
    {
      SCOPED_TRACE(threads);
      hcs::SmoothingMesh parallel = input;
      const hcs::SmootherResult result = RunWith(model, parallel, threads);
      ExpectIdentical(serial, serialResult, parallel, result);
    }
    model.ThreadSafeClones = false; // no clones: geometry stages fall back to serial
    hcs::SmoothingMesh fallback = input;
    const hcs::SmootherResult fallbackResult = RunWith(model, fallback, 2);
    ExpectIdentical(serial, serialResult, fallback, fallbackResult);
  }
}

TEST(HierarchicalSmootherThreads, ColoursAreIndependentUnderRealConcurrency)
{
  // Every node of the cube mesh, coloured; then each colour is "visited" in an arena of three
  // threads. A visit takes every cell around its node (an atomic flag per cell) for a while: if
  // two visits of one colour shared a cell, one would find it taken. Visits wait (a bounded
  // spin) until three threads are inside the colour, so the overlap really happens.
  const tbb::global_control allow(tbb::global_control::max_allowed_parallelism, 4);
  const hcs::SmoothingMesh mesh = hcs_test::MakeCubeMesh(6, true);
  const hcs::SmoothingTopology topology = hcs::SmoothingTopology::Build(mesh);
  std::vector<long long> nodes(static_cast<std::size_t>(mesh.NumberOfNodes()));
  for (std::size_t n = 0; n < nodes.size(); ++n)
  {
    nodes[n] = static_cast<long long>(n);
  }
  const std::vector<std::vector<long long>> colours =
    hcs::ColourIndependentNodes(mesh, topology, nodes);
  std::size_t coloured = 0;
  for (const auto& colour : colours)
  {
    coloured += colour.size();
  }
  ASSERT_EQ(coloured, nodes.size());

  const auto cells = static_cast<std::size_t>(mesh.NumberOfCells());
  std::unique_ptr<std::atomic<int>[]> taken(new std::atomic<int>[cells]);
  for (std::size_t c = 0; c < cells; ++c)
  {
    taken[c] = 0;
  }
  std::atomic<int> conflicts{ 0 };
  std::atomic<int> inside{ 0 };
  std::atomic<int> mostInside{ 0 };
  std::set<std::thread::id> threadsSeen;
  std::mutex seenMutex;
  hcs::ThreadArena arena(3);
  ASSERT_EQ(arena.Threads(), 3);
  for (const auto& colour : colours)
  {
    arena.ParallelFor(static_cast<std::ptrdiff_t>(colour.size()),
      1,
      [&](std::ptrdiff_t begin, std::ptrdiff_t end, int)
      {
        const int now = ++inside;
        int most = mostInside.load();
        while (now > most && !mostInside.compare_exchange_weak(most, now))
        {
        }
        {
          const std::lock_guard<std::mutex> lock(seenMutex);
          threadsSeen.insert(std::this_thread::get_id());
        }
        const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(20);
        while (inside.load() < 3 && std::chrono::steady_clock::now() < until)
        {
          std::this_thread::yield();
        }
        for (std::ptrdiff_t v = begin; v < end; ++v)
        {
          const auto n = static_cast<std::size_t>(colour[static_cast<std::size_t>(v)]);
          for (long long k = topology.NodeCellOffsets[n]; k < topology.NodeCellOffsets[n + 1]; ++k)
          {
            const auto c =
              static_cast<std::size_t>(topology.NodeCells[static_cast<std::size_t>(k)]);
            conflicts += taken[c].exchange(1) != 0 ? 1 : 0;
          }
          std::this_thread::sleep_for(std::chrono::microseconds(50));
          for (long long k = topology.NodeCellOffsets[n]; k < topology.NodeCellOffsets[n + 1]; ++k)
          {
            taken[static_cast<std::size_t>(topology.NodeCells[static_cast<std::size_t>(k)])] = 0;
          }
        }
        --inside;
      });
  }
  EXPECT_EQ(conflicts.load(), 0) << "two visits of one colour shared a cell";
  EXPECT_EQ(threadsSeen.size(), 3u) << "the arena did not run three threads";
  EXPECT_GE(mostInside.load(), 3) << "no three visits ever ran at the same time";
}
