// Element evaluations per second of the distortion objective: value + gradient + Hessian with
// respect to one node (what the node-by-node smoother calls), and the value alone, for
// tetrahedra and hexahedra. Reported as items_per_second (one item = one element evaluation).
#include "hcsDistortion.h"
#include "hcsReferenceElement.h"

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

namespace
{

// A pool of perturbed ideal elements so that the branch predictor and the cache see varied
// data, as in a real mesh sweep.
std::vector<double> ElementPool(const hcs::ReferenceElement& ref, int count)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-0.2, 0.2);
  const int size = ref.NumberOfNodes() * ref.Dimension();
  std::vector<double> pool(static_cast<std::size_t>(count) * size);
  for (int e = 0; e < count; ++e)
  {
    for (int k = 0; k < size; ++k)
    {
      pool[e * size + k] = ref.IdealNodes()[k] + noise(rng);
    }
  }
  return pool;
}

void NodeDerivatives(benchmark::State& state, hcs::ElementType type)
{
  const hcs::ReferenceElement& ref = hcs::ReferenceElement::Get(type);
  const int count = 1024;
  const std::vector<double> pool = ElementPool(ref, count);
  const int size = ref.NumberOfNodes() * ref.Dimension();
  double gradient[3], hessian[9];
  int e = 0;
  for (auto _ : state)
  {
    const double f = hcs::ElementObjectiveNodeDerivatives(
      ref, &pool[e * size], e % ref.NumberOfNodes(), 1e-3, gradient, hessian);
    benchmark::DoNotOptimize(f);
    benchmark::DoNotOptimize(gradient);
    benchmark::DoNotOptimize(hessian);
    e = (e + 1) % count;
  }
  state.SetItemsProcessed(state.iterations());
}

void Objective(benchmark::State& state, hcs::ElementType type)
{
  const hcs::ReferenceElement& ref = hcs::ReferenceElement::Get(type);
  const int count = 1024;
  const std::vector<double> pool = ElementPool(ref, count);
  const int size = ref.NumberOfNodes() * ref.Dimension();
  int e = 0;
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(hcs::ElementObjective(ref, &pool[e * size], 1e-3));
    e = (e + 1) % count;
  }
  state.SetItemsProcessed(state.iterations());
}

void Quality(benchmark::State& state, hcs::ElementType type)
{
  const hcs::ReferenceElement& ref = hcs::ReferenceElement::Get(type);
  const int count = 1024;
  const std::vector<double> pool = ElementPool(ref, count);
  const int size = ref.NumberOfNodes() * ref.Dimension();
  int e = 0;
  for (auto _ : state)
  {
    const hcs::ElementQuality q = hcs::EvaluateElementQuality(ref, &pool[e * size]);
    benchmark::DoNotOptimize(q.Quality);
    e = (e + 1) % count;
  }
  state.SetItemsProcessed(state.iterations());
}

} // namespace

BENCHMARK_CAPTURE(NodeDerivatives, Tetrahedron, hcs::ElementType::Tetrahedron);
BENCHMARK_CAPTURE(NodeDerivatives, Hexahedron, hcs::ElementType::Hexahedron);
BENCHMARK_CAPTURE(NodeDerivatives, Wedge, hcs::ElementType::Wedge);
BENCHMARK_CAPTURE(NodeDerivatives, Pyramid, hcs::ElementType::Pyramid);
BENCHMARK_CAPTURE(NodeDerivatives, Triangle, hcs::ElementType::Triangle);
BENCHMARK_CAPTURE(NodeDerivatives, Quadrilateral, hcs::ElementType::Quadrilateral);
BENCHMARK_CAPTURE(Objective, Tetrahedron, hcs::ElementType::Tetrahedron);
BENCHMARK_CAPTURE(Objective, Hexahedron, hcs::ElementType::Hexahedron);
BENCHMARK_CAPTURE(Quality, Tetrahedron, hcs::ElementType::Tetrahedron);
BENCHMARK_CAPTURE(Quality, Hexahedron, hcs::ElementType::Hexahedron);

BENCHMARK_MAIN();
