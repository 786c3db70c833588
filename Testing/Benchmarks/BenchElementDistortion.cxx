// Element evaluations per second of the distortion objective: value + gradient + Hessian with
// respect to one node (what the node-by-node smoother calls), and the value alone, for
// tetrahedra and hexahedra. Reported as items_per_second (one item = one element evaluation).
//
// The Stencil* and Visit* benchmarks time what one node visit does, on an interior node of a
// jittered structured mesh (Kuhn tetrahedra: 24 cells per node; hexahedra: 8 cells of 16
// quadrature points): setting up its NodeStencil, a value and a derivative evaluation through
// the stencil and through LocalObjective, and a whole SolveVolumeNode. The counter "terms" is
// the number of (cell, quadrature point) terms of the node; VisitVolumeNodeGuarded adds the
// default validity guard's checks. Documentation/performance.md turns
// these times into flops per cycle against the derived bound.
#include "../Core/TestHierarchicalSmootherGeometry.h"

#include "hcsDistortion.h"
#include "hcsLocalObjective.h"
#include "hcsMeshState.h"
#include "hcsNodeSolver.h"
#include "hcsNodeStencil.h"
#include "hcsParallel.h"
#include "hcsReferenceElement.h"
#include "hcsStepGuard.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <memory>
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

// An interior node of a 6 x 6 x 6 cube mesh with every node jittered by 15 % of the spacing.
struct VisitSetup
{
  hcs::SmoothingMesh Mesh;
  hcs::SmoothingTopology Topology;
  std::unique_ptr<hcs::LocalObjective> Objective;
  long long Node = 0;

  explicit VisitSetup(bool tetrahedra)
  {
    const int n = 6;
    Mesh = hcs_test::MakeCubeMesh(n, tetrahedra);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> noise(-0.15 / n, 0.15 / n);
    for (double& x : Mesh.Points)
    {
      x += noise(rng);
    }
    Topology = hcs::SmoothingTopology::Build(Mesh);
    Objective = std::make_unique<hcs::LocalObjective>(Mesh, Topology, Mesh.Points.data(), nullptr);
    Objective->SetDelta(1e-9 / (n * n * n));
    Node = (3LL * (n + 1) + 3) * (n + 1) + 3; // the centre node (3, 3, 3)
  }
  const double* Point() const { return Mesh.Points.data() + 3 * Node; }
  double Terms() const { return hcs::NodeStencil(*Objective, Node, Point()).NumberOfTerms(); }
};

void StencilBuild(benchmark::State& state, bool tetrahedra)
{
  const VisitSetup setup(tetrahedra);
  for (auto _ : state)
  {
    const hcs::NodeStencil stencil(*setup.Objective, setup.Node, setup.Point());
    benchmark::DoNotOptimize(&stencil);
  }
  state.counters["terms"] = setup.Terms();
}

void StencilValue(benchmark::State& state, bool tetrahedra)
{
  const VisitSetup setup(tetrahedra);
  const hcs::NodeStencil stencil(*setup.Objective, setup.Node, setup.Point());
  double x[3] = { setup.Point()[0] + 1e-3, setup.Point()[1], setup.Point()[2] - 1e-3 };
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(stencil.Value(x));
    benchmark::ClobberMemory();
  }
  state.counters["terms"] = setup.Terms();
}

void StencilDerivatives(benchmark::State& state, bool tetrahedra)
{
  const VisitSetup setup(tetrahedra);
  const hcs::NodeStencil stencil(*setup.Objective, setup.Node, setup.Point());
  double x[3] = { setup.Point()[0] + 1e-3, setup.Point()[1], setup.Point()[2] - 1e-3 };
  double g[3], H[9];
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(stencil.Derivatives(x, g, H));
    benchmark::ClobberMemory();
  }
  state.counters["terms"] = setup.Terms();
}

void LocalObjectiveValue(benchmark::State& state, bool tetrahedra)
{
  const VisitSetup setup(tetrahedra);
  double x[3] = { setup.Point()[0] + 1e-3, setup.Point()[1], setup.Point()[2] - 1e-3 };
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(setup.Objective->Value(setup.Node, x));
    benchmark::ClobberMemory();
  }
  state.counters["terms"] = setup.Terms();
}

void LocalObjectiveDerivatives(benchmark::State& state, bool tetrahedra)
{
  const VisitSetup setup(tetrahedra);
  double x[3] = { setup.Point()[0] + 1e-3, setup.Point()[1], setup.Point()[2] - 1e-3 };
  double g[3], H[9];
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(setup.Objective->Derivatives(setup.Node, x, g, H));
    benchmark::ClobberMemory();
  }
  state.counters["terms"] = setup.Terms();
}

// A whole visit from a point 5 % of the spacing away from the node's optimum (found first by
// repeated visits): the Newton iterations of a visit in the middle of a run.
void VisitVolumeNode(benchmark::State& state, bool tetrahedra)
{
  VisitSetup setup(tetrahedra);
  hcs::NewtonOptions options;
  options.StepTolerance = 1e-4;
  double* p = setup.Mesh.Points.data() + 3 * setup.Node;
  for (int k = 0; k < 20; ++k)
  {
    const hcs::NodeSolveResult r =
      hcs::SolveVolumeNode(*setup.Objective, setup.Node, p, 1.0 / 6, options);
    std::copy(r.Position, r.Position + 3, p);
  }
  const double start[3] = { p[0] + 0.05 / 6, p[1] - 0.03 / 6, p[2] + 0.02 / 6 };
  long long evaluations = 0;
  for (auto _ : state)
  {
    const hcs::NodeSolveResult r =
      hcs::SolveVolumeNode(*setup.Objective, setup.Node, start, 1.0 / 6, options);
    evaluations += r.Statistics.Evaluations;
    benchmark::DoNotOptimize(r.Position);
  }
  state.counters["terms"] = setup.Terms();
  state.counters["evaluations_per_visit"] =
    static_cast<double>(evaluations) / static_cast<double>(state.iterations());
}

// The same visit with the smoother's default validity guard (hcsStepGuard.h): every trial that
// passes Armijo is checked by the proved quality of the cells around the node. The counter
// "guard_checks_per_visit" is how many.
void VisitVolumeNodeGuarded(benchmark::State& state, bool tetrahedra)
{
  VisitSetup setup(tetrahedra);
  hcs::NewtonOptions options;
  options.StepTolerance = 1e-4;
  double* p = setup.Mesh.Points.data() + 3 * setup.Node;
  for (int k = 0; k < 20; ++k)
  {
    const hcs::NodeSolveResult r =
      hcs::SolveVolumeNode(*setup.Objective, setup.Node, p, 1.0 / 6, options);
    std::copy(r.Position, r.Position + 3, p);
  }
  hcs::ThreadArena arena(1);
  hcs::CellStates cells;
  hcs::EvaluateMeshState(setup.Mesh, setup.Topology, *setup.Objective, false, arena, &cells);
  const hcs::GuardRules rules;
  const double start[3] = { p[0] + 0.05 / 6, p[1] - 0.03 / 6, p[2] + 0.02 / 6 };
  long long evaluations = 0;
  long long checks = 0;
  for (auto _ : state)
  {
    const hcs::StepGuard guard(*setup.Objective, setup.Topology, cells, rules, setup.Node);
    const hcs::NodeSolveResult r =
      hcs::SolveVolumeNode(*setup.Objective, setup.Node, start, 1.0 / 6, options, &guard);
    evaluations += r.Statistics.Evaluations;
    checks += r.Statistics.Iterations + guard.Rejections();
    benchmark::DoNotOptimize(r.Position);
  }
  const auto iterations = static_cast<double>(state.iterations());
  state.counters["terms"] = setup.Terms();
  state.counters["evaluations_per_visit"] = static_cast<double>(evaluations) / iterations;
  state.counters["guard_checks_per_visit"] = static_cast<double>(checks) / iterations;
}

} // namespace

BENCHMARK_CAPTURE(StencilBuild, Tetrahedra, true);
BENCHMARK_CAPTURE(StencilBuild, Hexahedra, false);
BENCHMARK_CAPTURE(StencilValue, Tetrahedra, true);
BENCHMARK_CAPTURE(StencilValue, Hexahedra, false);
BENCHMARK_CAPTURE(StencilDerivatives, Tetrahedra, true);
BENCHMARK_CAPTURE(StencilDerivatives, Hexahedra, false);
BENCHMARK_CAPTURE(LocalObjectiveValue, Tetrahedra, true);
BENCHMARK_CAPTURE(LocalObjectiveValue, Hexahedra, false);
BENCHMARK_CAPTURE(LocalObjectiveDerivatives, Tetrahedra, true);
BENCHMARK_CAPTURE(LocalObjectiveDerivatives, Hexahedra, false);
BENCHMARK_CAPTURE(VisitVolumeNode, Tetrahedra, true);
BENCHMARK_CAPTURE(VisitVolumeNode, Hexahedra, false);
BENCHMARK_CAPTURE(VisitVolumeNodeGuarded, Tetrahedra, true);
BENCHMARK_CAPTURE(VisitVolumeNodeGuarded, Hexahedra, false);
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
