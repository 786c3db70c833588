// Wall time of Algorithm 1 on generated meshes of the unit cube with every non-vertex node
// randomised on its CAD entity (the paper's "randomized" experiment on a closed-form model):
// structured hexahedra and Kuhn tetrahedra. Reports sweeps, node visits per second and the
// quality before and after.
//
//   BenchHierarchicalSmoother --benchmark_filter=Hex
#include "../Core/TestHierarchicalSmootherGeometry.h"

#include "hcsHierarchicalSmoother.h"

#include <benchmark/benchmark.h>

namespace
{

void SmoothRandomizedCube(benchmark::State& state, bool tetrahedra)
{
  const int n = static_cast<int>(state.range(0));
  const hcs_test::AnalyticModel model = hcs_test::MakeUnitCubeModel();
  hcs::SmoothingMesh input = hcs_test::MakeCubeMesh(n, tetrahedra);
  hcs_test::RandomizeOnEntities(input, model, 1.0 / n, 0.45, 0.45, 0.9, 1);
  const hcs::HierarchicalSmoother smoother(&model, hcs::SmootherOptions{});
  hcs::SmootherResult result;
  long long visits = 0;
  double seconds = 0.0;
  for (auto _ : state)
  {
    state.PauseTiming();
    hcs::SmoothingMesh mesh = input;
    state.ResumeTiming();
    result = smoother.Run(mesh);
    benchmark::DoNotOptimize(mesh.Points.data());
    for (const hcs::SweepRecord& record : result.History)
    {
      visits += record.NodeVisits;
    }
    seconds += result.History.back().Seconds;
  }
  state.counters["cells"] = static_cast<double>(input.NumberOfCells());
  state.counters["nodes"] = static_cast<double>(input.NumberOfNodes());
  state.counters["sweeps"] = static_cast<double>(result.History.size() - 1);
  state.counters["visits_per_s"] = seconds > 0.0 ? static_cast<double>(visits) / seconds : 0.0;
  state.counters["inverted_in"] = static_cast<double>(result.History.front().InvertedCount);
  state.counters["inverted_out"] = static_cast<double>(result.History.back().InvertedCount);
  state.counters["q_mean_in"] = result.History.front().MeanQuality;
  state.counters["q_min_out"] = result.History.back().MinimumQuality;
  state.counters["q_mean_out"] = result.History.back().MeanQuality;
  state.counters["converged"] = result.Converged ? 1.0 : 0.0;
}

void BM_SmoothRandomizedHexCube(benchmark::State& state)
{
  SmoothRandomizedCube(state, false);
}
void BM_SmoothRandomizedTetCube(benchmark::State& state)
{
  SmoothRandomizedCube(state, true);
}

// One sweep over an already optimal mesh: the cost of a visit when nothing needs to move
// (derivatives plus the line-search trial that fails to improve).
void BM_SweepOfOptimalHexCube(benchmark::State& state)
{
  const int n = static_cast<int>(state.range(0));
  const hcs_test::AnalyticModel model = hcs_test::MakeUnitCubeModel();
  hcs::SmoothingMesh mesh = hcs_test::MakeCubeMesh(n);
  hcs::SmootherOptions options;
  options.MaximumSweeps = 1;
  const hcs::HierarchicalSmoother smoother(&model, options);
  long long visits = 0;
  for (auto _ : state)
  {
    const hcs::SmootherResult result = smoother.Run(mesh);
    visits += result.History.back().NodeVisits;
  }
  state.counters["visits_per_s"] =
    benchmark::Counter(static_cast<double>(visits), benchmark::Counter::kIsRate);
}

} // namespace

BENCHMARK(BM_SmoothRandomizedHexCube)
  ->Arg(10)
  ->Arg(20)
  ->Unit(benchmark::kMillisecond)
  ->Iterations(1);
BENCHMARK(BM_SmoothRandomizedTetCube)->Arg(12)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_SweepOfOptimalHexCube)->Arg(20)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
